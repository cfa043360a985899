"""Basic rating life, ISO 281:2007, of a radial ball bearing:

    L10 = (C/P)^3  [millions of revolutions],   L10h = 1e6 L10 / (60 n)  [h]

For a load that varies, P is the equivalent load of the same life: the cube
mean of the radial load, each moment weighted by the revolutions it lasts,
P = (sum Fr^3 dN / sum dN)^(1/3), and n the mean speed (ISO 281, 7.3;
Harris & Kotzalas, *Essential Concepts*, ch. 11).  The NSK 6002's catalogue
ratings (NSK *Rolling Bearings* catalogue, single-row deep-groove ball
bearings, bore 15 mm: 15 x 32 x 9 mm) are Cr = 5.60 kN and C0r = 2.83 kN.
"""
from __future__ import annotations

import math

from .._jit import njit

#: L10 [h] reported before any load or rotation (an unloaded bearing does not wear)
UNLOADED_LIFE_H = 1e12


@njit
def rating_life_hours(dynamic_load_rating: float, equivalent_load: float, speed_rpm: float) -> float:
    """L10h [h] at a constant equivalent load [N] and speed [rpm]."""
    if not (equivalent_load > 0.0 and abs(speed_rpm) > 0.0):
        return UNLOADED_LIFE_H
    return min((dynamic_load_rating / equivalent_load) ** 3.0 * 1e6 / (60.0 * abs(speed_rpm)), UNLOADED_LIFE_H)


@njit
def life_from_history(dynamic_load_rating: float, cube_load_revolutions: float, revolutions: float,
                      duration: float) -> float:
    """L10h [h] from sums over the run: sum Fr^3 dphi [N^3 rad], sum dphi [rad], and its duration [s]."""
    if not (revolutions > 0.0 and duration > 0.0):
        return UNLOADED_LIFE_H
    equivalent = (cube_load_revolutions / revolutions) ** (1.0 / 3.0)
    mean_rpm = revolutions / duration * 60.0 / (2.0 * math.pi)
    return rating_life_hours(dynamic_load_rating, equivalent, mean_rpm)


# -- the equivalent dynamic load P = X F_r + Y F_a, ISO 281:2007 section 6.2 ----------------
#: ISO 281:2007 Table 3, single-row radial deep-groove ball bearings, normal clearance: f_0 F_a / C_0, and
#: e and Y there; X = 0.56 where F_a / F_r > e
XY_RATIOS = (0.172, 0.345, 0.689, 1.03, 1.38, 2.07, 3.45, 5.17, 6.89)
XY_E = (0.19, 0.22, 0.26, 0.28, 0.30, 0.34, 0.38, 0.42, 0.44)
XY_Y = (2.30, 1.99, 1.71, 1.55, 1.45, 1.31, 1.15, 1.04, 1.00)
X_AXIAL = 0.56


@njit
def _xy_value(values, ratio):
    """Table 3's column ``values`` at f_0 F_a / C_0 = ``ratio`` (within the table), linearly interpolated."""
    last = len(XY_RATIOS) - 2
    for i in range(last + 1):
        if ratio <= XY_RATIOS[i + 1] or i == last:
            x0, x1 = XY_RATIOS[i], XY_RATIOS[i + 1]
            return values[i] + (values[i + 1] - values[i]) * (ratio - x0) / (x1 - x0)
    return values[last + 1]


@njit
def equivalent_factors(radial: float, axial: float, axial_factor: float) -> tuple[float, float]:
    """ISO 281's (X, Y) of a radial and an axial load [N]: (1, 0) while F_a / F_r <= e; e and Y interpolated in
    f_0 F_a / C_0 = ``axial_factor`` F_a (``axial_factor`` = f_0 / C_0 [1/N]), held at the table's ends."""
    radial, axial = abs(radial), abs(axial)
    if axial == 0.0:
        return 1.0, 0.0
    ratio = axial_factor * axial
    ratio = XY_RATIOS[0] if ratio < XY_RATIOS[0] else (XY_RATIOS[-1] if ratio > XY_RATIOS[-1] else ratio)
    if radial > 0.0 and axial / radial <= _xy_value(XY_E, ratio):
        return 1.0, 0.0
    return X_AXIAL, _xy_value(XY_Y, ratio)


@njit
def equivalent_dynamic_load(radial: float, axial: float, axial_factor: float) -> float:
    """ISO 281's P = X F_r + Y F_a [N] (``equivalent_factors``); F_r itself without an axial load."""
    x, y = equivalent_factors(radial, axial, axial_factor)
    if y == 0.0:
        return abs(radial)
    return x * abs(radial) + y * abs(axial)


# -- the modified rating life, ISO 281:2007 section 9.3 -----------------------------
#: kappa is limited to [KAPPA_MIN, KAPPA_MAX]: above 4 the film gains no life; below 0.1 the
#: standard's method does not apply, and the life is that of kappa = 0.1 (the most pessimistic)
KAPPA_MIN = 0.1
KAPPA_MAX = 4.0
#: ISO 281 limits a_ISO to 50
A_ISO_MAX = 50.0


@njit
def life_modification_factor(kappa: float, contamination: float, fatigue_load_limit: float,
                             equivalent_load: float) -> float:
    """a_ISO of radial ball bearings (ISO 281:2007, eq. for ball bearings in 9.3.3.2), kappa limited
    to [0.1, 4] and a_ISO to 50; ``contamination`` e_C, C_u and P in N."""
    kappa = KAPPA_MAX if kappa > KAPPA_MAX else (KAPPA_MIN if kappa < KAPPA_MIN else kappa)
    if kappa < 0.4:
        film = 2.5671 - 2.2649 / kappa ** 0.054381
    elif kappa < 1.0:
        film = 2.5671 - 1.9987 / kappa ** 0.19087
    else:
        film = 2.5671 - 1.9987 / kappa ** 0.071739
    film = film if film > 0.0 else 0.0
    if not equivalent_load > 0.0:
        return A_ISO_MAX
    stress = contamination * fatigue_load_limit / equivalent_load
    base = 1.0 - film ** 0.83 * stress ** (1.0 / 3.0)
    if not base > 0.0:
        return A_ISO_MAX
    a = 0.1 * base ** -9.3
    return a if a < A_ISO_MAX else A_ISO_MAX


@njit
def modified_life_from_history(dynamic_load_rating: float, modified_damage: float, duration: float) -> float:
    """L10m [h] by Palmgren–Miner from sum over intervals of (sum Fr^3 dphi) / a_ISO [N^3 rad] and
    the run's duration [s]: with constant conditions, a_ISO (C/P)^3 1e6 / (60 n)."""
    if not (modified_damage > 0.0 and duration > 0.0):
        return UNLOADED_LIFE_H
    fraction_per_second = modified_damage / (2.0 * math.pi * 1e6 * dynamic_load_rating ** 3.0) / duration
    hours = 1.0 / (3600.0 * fraction_per_second)
    return hours if hours < UNLOADED_LIFE_H else UNLOADED_LIFE_H


# -- the reference rating life from the balls' loads, ISO/TS 16281 (reference_life.py) --------
#: Lundberg and Palmgren's combination of the two races' lives, L = (L_i^-e + L_e^-e)^(-1/e), e = 10/9
RACES_EXPONENT = 10.0 / 9.0


@njit
def reference_life_from_history(inner_damage: float, outer_damage: float, revolutions: float, duration: float,
                                inner_capacity: float, outer_capacity: float) -> float:
    """L10r [h] from sums over the run: each race's damage, sum dphi sum_j (Q_j w_j)^e [N^e rad] (e = 3 for
    the rotating inner race, 10/3 for the stationary outer race, w_j the ball's capacity at its contact
    angle relative to the angle 0), sum dphi [rad] and the duration [s], over the races' Z Q_c^e at the
    contact angle 0.

    Each race's damage per revolution is averaged over the run (Palmgren-Miner, by revolutions): its
    life is then [mean (Q/Q_ci)^3]^-1 and [mean (Q/Q_ce)^(10/3)]^-0.9 millions of revolutions, as
    reference_life.reference_life computes them of one set of ball loads, combined in the same way;
    at constant loads the two agree."""
    if not (revolutions > 0.0 and duration > 0.0):
        return UNLOADED_LIFE_H
    inner = inner_damage / (revolutions * inner_capacity)      # 1 / L_i [1 / 10^6 revolutions]
    outer = outer_damage / (revolutions * outer_capacity)      # L_e^(-1/0.9)
    if inner > 0.0 and outer > 0.0:
        rate = (inner ** RACES_EXPONENT + outer) ** 0.9
    elif inner > 0.0:
        rate = inner
    elif outer > 0.0:
        rate = outer ** 0.9
    else:
        return UNLOADED_LIFE_H
    hours = 1e6 * 2.0 * math.pi * duration / (3600.0 * rate * revolutions)
    return hours if hours < UNLOADED_LIFE_H else UNLOADED_LIFE_H
