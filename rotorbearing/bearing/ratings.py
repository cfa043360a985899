"""Load ratings of a single-row deep-groove ball bearing from its geometry
(contact angle 0, one row):

    C  = b_m f_c Z^(2/3) D^1.8             [N, D in mm]   ISO 281:2007, 6.1.1 (D <= 25.4 mm)
    C  = 3.647 b_m f_c Z^(2/3) D^1.4       [N]            ISO 281:2007, 6.1.1 (D > 25.4 mm)
    C0 = f_0 Z D^2                          [N]            ISO 76:2006, 6.1.1
    C_u = C0 / 22                           [N]            ISO 281:2007, Annex B (ball bearings, d_m <= 100 mm)
    C_u = C0 / 22 (100 / d_m)^0.5                                         (d_m > 100 mm, d_m in mm)

with b_m = 1.3 (radial ball bearings), and f_c and f_0 from the standards'
tables by gamma = D cos(alpha) / d_m, linearly interpolated (as the
standards prescribe between their rows).  The tables hold for raceway groove
radii of at most 0.52 D (inner) and 0.53 D (outer), those of standard
bearings.

The native kernel (fmu_src/native/physics/envelope.c) computes the same, operation
for operation.
"""
from __future__ import annotations

from .._jit import njit

#: ISO 281:2007 Table 2, single-row radial contact groove ball bearings: (D cos(alpha)/d_m, f_c)
FC_TABLE = ((0.01, 29.1), (0.02, 35.8), (0.03, 40.3), (0.04, 43.8), (0.05, 46.7), (0.06, 49.1), (0.07, 51.1),
            (0.08, 52.8), (0.09, 54.3), (0.10, 55.5), (0.11, 56.6), (0.12, 57.5), (0.13, 58.2), (0.14, 58.8),
            (0.15, 59.3), (0.16, 59.6), (0.17, 59.8), (0.18, 59.9), (0.19, 60.0), (0.20, 59.9), (0.21, 59.8),
            (0.22, 59.6), (0.23, 59.3), (0.24, 59.0), (0.25, 58.6), (0.26, 58.2), (0.27, 57.7), (0.28, 57.1),
            (0.29, 56.6), (0.30, 56.0), (0.31, 55.3), (0.32, 54.6), (0.33, 53.9), (0.34, 53.2), (0.35, 52.4),
            (0.36, 51.7), (0.37, 50.9), (0.38, 50.0), (0.39, 49.2), (0.40, 48.4))
#: ISO 76:2006 Table 1, radial contact groove ball bearings: (D cos(alpha)/d_m, f_0)
F0_TABLE = ((0.00, 14.7), (0.01, 14.9), (0.02, 15.1), (0.03, 15.3), (0.04, 15.5), (0.05, 15.7), (0.06, 15.9),
            (0.07, 16.1), (0.08, 16.3), (0.09, 16.5), (0.10, 16.4), (0.11, 16.1), (0.12, 15.9), (0.13, 15.6),
            (0.14, 15.4), (0.15, 15.2), (0.16, 14.9), (0.17, 14.7), (0.18, 14.4), (0.19, 14.2), (0.20, 14.0),
            (0.21, 13.7), (0.22, 13.5), (0.23, 13.2), (0.24, 13.0), (0.25, 12.8), (0.26, 12.5), (0.27, 12.3),
            (0.28, 12.1), (0.29, 11.8), (0.30, 11.6), (0.31, 11.4), (0.32, 11.2), (0.33, 10.9), (0.34, 10.7),
            (0.35, 10.5), (0.36, 10.3), (0.37, 10.0), (0.38, 9.8), (0.39, 9.6), (0.40, 9.4))
#: ISO 281's b_m of radial ball bearings
RATING_FACTOR = 1.3
#: ISO 281 Annex B: C_u = C0 / 22 for ball bearings
FATIGUE_LIMIT_DIVISOR = 22.0
#: the ratio D/d_m that both tables cover
GAMMA_RANGE = (FC_TABLE[0][0], FC_TABLE[-1][0])


def table_value(table, x: float) -> float:
    """The table's value at x by linear interpolation (x within the table)."""
    for i in range(len(table) - 1):
        x0, y0 = table[i]
        x1, y1 = table[i + 1]
        if x <= x1 or i == len(table) - 2:
            return y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    raise ValueError("a table needs two rows")


def dynamic_load_rating(n_balls: int, ball_diameter: float, pitch_diameter: float) -> float:
    """C [N] by ISO 281 (D and d_m in m)."""
    d_mm = ball_diameter * 1e3
    fc = table_value(FC_TABLE, ball_diameter / pitch_diameter)
    if d_mm <= 25.4:
        return RATING_FACTOR * fc * n_balls ** (2.0 / 3.0) * d_mm ** 1.8
    return 3.647 * RATING_FACTOR * fc * n_balls ** (2.0 / 3.0) * d_mm ** 1.4


def static_load_rating(n_balls: int, ball_diameter: float, pitch_diameter: float) -> float:
    """C0 [N] by ISO 76 (D and d_m in m)."""
    d_mm = ball_diameter * 1e3
    return table_value(F0_TABLE, ball_diameter / pitch_diameter) * n_balls * d_mm * d_mm


def fatigue_load_limit(static_rating: float, pitch_diameter: float) -> float:
    """C_u [N] from C0 by ISO 281's Annex B (ball bearings)."""
    dm_mm = pitch_diameter * 1e3
    if dm_mm <= 100.0:
        return static_rating / FATIGUE_LIMIT_DIVISOR
    return static_rating / FATIGUE_LIMIT_DIVISOR * (100.0 / dm_mm) ** 0.5


def ratings_used(p) -> tuple[float, float, float]:
    """(C, C0, C_u) [N] of parameters ``p``: each given value where positive, else from the geometry."""
    dm = p.inner_race_radius + p.outer_race_radius
    c = p.dynamic_load_rating if p.dynamic_load_rating > 0.0 else dynamic_load_rating(p.n_balls, p.ball_diameter, dm)
    c0 = p.static_load_rating if p.static_load_rating > 0.0 else static_load_rating(p.n_balls, p.ball_diameter, dm)
    cu = p.fatigue_load_limit if p.fatigue_load_limit > 0.0 else fatigue_load_limit(c0, dm)
    return c, c0, cu


#: SKF's minimum-load factor k_r of a 60-series deep-groove ball bearing
MINIMUM_LOAD_FACTOR = 0.025


@njit
def minimum_load(viscosity: float, speed_rpm: float, pitch_diameter: float) -> float:
    """F_rm [N], the radial load below which the balls skid (SKF, *Rolling bearings* catalogue,
    deep-groove ball bearings: F_rm = k_r (nu n / 1000)^(2/3) (d_m / 100)^2 kN, nu in mm^2/s,
    n in r/min, d_m in mm)."""
    nu_n = viscosity * 1e6 * abs(speed_rpm)
    dm = pitch_diameter * 1e3 / 100.0
    return 1e3 * MINIMUM_LOAD_FACTOR * (nu_n / 1000.0) ** (2.0 / 3.0) * dm * dm
