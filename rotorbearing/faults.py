"""Surface faults of the bearing: a localized defect and race waviness, as the
kernel's ``fault`` array (see kernel.py) derived from the parameters.

Localized defect (outer race, inner race or ball 1): while a ball passes
over it, the ball's contact deflection drops by a half-sine of the angle
over the defect's angular width, as in Patil et al. (2010), "A theoretical
model to predict the effect of localized defect on vibrations associated
with ball bearing", Int. J. Mech. Sci. 52, 1193-1201.  The ball's finite
size limits the drop: a ball of diameter D spans a defect of width w and
sinks into it by at most the chord depth D/2 - sqrt((D/2)^2 - (w/2)^2), so
the depth of the profile is min(defect_depth, that), as in Sawalhi & Randall
(2008), "Simulating gear and bearing interactions in the presence of faults,
Part I", Mech. Syst. Signal Process. 22, 1924-1951.  The angular width is w
over the race's radius (R_out, R_in) or the ball's (D/2).  A ball defect
meets the outer race when the ball's spin turns it to the outer contact and
the inner race half a turn later, twice per ball revolution.

Race waviness: the race radius at a contact varies by A cos(N theta), theta
the contact's angle on that race (fixed for the outer race, relative to the
rotor for the inner one), and the ball's deflection by the same amount, as
in Harsha, Sandeep & Prakash (2004), "Non-linear dynamic behaviors of
rolling element bearings due to surface waviness", J. Sound Vib. 272,
557-580, after Wardle (1988), Proc. IMechE C 202, 305-312.
"""
from __future__ import annotations

import math

import numpy as np

from .bearing_frequencies import BearingFrequencies
from .kinematics import cage_ratio

NONE, OUTER, INNER, BALL = 0, 1, 2, 3
#: defect_location values by name (the dataset's and the studies' labels)
LOCATIONS = {"none": NONE, "outer": OUTER, "inner": INNER, "ball": BALL}

#: the scalar part of the kernel's fault array (the tables follow)
(F_KIND, F_DEPTH, F_HALF_WIDTH, F_COS_HALF, F_ANGLE, F_SPIN, F_OUTER_AMP, F_OUTER_ORDER, F_INNER_AMP,
 F_INNER_ORDER, F_COS_ANGLE, F_SIN_ANGLE) = range(12)
F_TABLES = 12


def effective_depth(depth: float, width: float, ball_diameter: float) -> float:
    """The depth the ball drops into the defect: its depth, at most the chord depth of its width."""
    r = 0.5 * ball_diameter
    half = 0.5 * width
    return min(depth, r - math.sqrt(r * r - half * half)) if half < r else depth


def spin_ratio(inner_race_radius: float, outer_race_radius: float, ball_diameter: float) -> float:
    """The ball's spin relative to the cage over the rotor's speed, rolling without slip
    on the outer race at the model's cage speed: cage_ratio * R_out / (D/2)."""
    return cage_ratio(inner_race_radius, outer_race_radius) * outer_race_radius / (0.5 * ball_diameter)


def model_frequencies(f_rot: float, n_balls: int, inner_race_radius: float, outer_race_radius: float,
                      ball_diameter: float) -> BearingFrequencies:
    """FTF, BPFO, BPFI, BSF [Hz] as the model's kinematics give them (its cage ratio
    R_in/(R_in+R_out), eq. 4, and the ball rolling without slip)."""
    rho = cage_ratio(inner_race_radius, outer_race_radius)
    return BearingFrequencies(ftf=rho * f_rot, bpfo=n_balls * rho * f_rot, bpfi=n_balls * (1.0 - rho) * f_rot,
                              bsf=spin_ratio(inner_race_radius, outer_race_radius, ball_diameter) * f_rot)


def has_faults(p) -> bool:
    """Whether the parameters describe a defect or a waviness that acts."""
    defect = p.defect_location != NONE and p.defect_width > 0.0 and p.defect_depth > 0.0
    outer = p.outer_waviness_order > 0 and p.outer_waviness_amplitude > 0.0
    inner = p.inner_waviness_order > 0 and p.inner_waviness_amplitude > 0.0
    return defect or outer or inner


def _wave_tables(order: int, n_balls: int):
    """cos and sin of order*beta_j, beta_j = 2*pi*j/n (as ball_tables), with the C library's cos/sin."""
    c, s = np.empty(n_balls), np.empty(n_balls)
    for j in range(n_balls):
        beta = 2.0 * math.pi * j / n_balls
        c[j] = math.cos(order * beta)
        s[j] = math.sin(order * beta)
    return c, s


def fault_array(p) -> np.ndarray:
    """The kernel's ``fault`` argument: empty without faults (the kernel then runs the
    defect-free path), else the scalars F_* and the waviness tables (outer cos, outer
    sin, inner cos, inner sin, n_balls each)."""
    if not has_faults(p):
        return np.zeros(0)
    n = p.n_balls
    fault = np.zeros(F_TABLES + 4 * n)
    defect = p.defect_location != NONE and p.defect_width > 0.0 and p.defect_depth > 0.0
    if defect:
        radius = {OUTER: p.outer_race_radius, INNER: p.inner_race_radius, BALL: 0.5 * p.ball_diameter}
        half = 0.5 * p.defect_width / radius[p.defect_location]
        fault[F_KIND] = p.defect_location
        fault[F_DEPTH] = effective_depth(p.defect_depth, p.defect_width, p.ball_diameter)
        fault[F_HALF_WIDTH] = half
        fault[F_COS_HALF] = math.cos(half)
        fault[F_ANGLE] = p.defect_angle
        fault[F_COS_ANGLE] = math.cos(p.defect_angle)
        fault[F_SIN_ANGLE] = math.sin(p.defect_angle)
        fault[F_SPIN] = spin_ratio(p.inner_race_radius, p.outer_race_radius, p.ball_diameter)
    for amp, order, at, table in ((p.outer_waviness_amplitude, p.outer_waviness_order, F_OUTER_AMP, 0),
                                  (p.inner_waviness_amplitude, p.inner_waviness_order, F_INNER_AMP, 2)):
        if order > 0 and amp > 0.0:
            fault[at] = amp
            fault[at + 1] = order
            c, s = _wave_tables(order, n)
            fault[F_TABLES + table * n:F_TABLES + (table + 1) * n] = c
            fault[F_TABLES + (table + 1) * n:F_TABLES + (table + 2) * n] = s
    return fault
