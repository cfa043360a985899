"""Surface faults of the bearing: a localized defect and race waviness, as the
kernel's ``fault`` array (see kernel.py) derived from the parameters.

Localized defect (outer race, inner race or ball 1): while a ball passes
over it, the ball's contact deflection drops by a half-sine of the angle
over the defect's angular width, as in Patil et al. (2010), "A theoretical
model to predict the effect of localized defect on vibrations associated
with ball bearing", Int. J. Mech. Sci. 52, 1193-1201.  The angular width is
w over the radius of the surface that carries the defect (R_out, R_in or
D/2).  The finite sizes of the ball and the race limit the drop, as in
Sawalhi & Randall (2008), "Simulating gear and bearing interactions in the
presence of faults, Part I", Mech. Syst. Signal Process. 22, 1924-1951: the
defect's edges, at +-w/2 along that surface, lie a chord of half-length
h = rho sin(w / 2 rho) apart, and the two bodies, bridging the gap on those
edges, come closer by at most

    s(D/2, h) - s(R_out, h)    at the outer race (concave: it follows the ball)
    s(D/2, h) + s(R_in, h)     at the inner race (convex: it falls away)

with s(rho, h) = rho - sqrt(rho^2 - h^2) the sagitta of a circle of radius
rho over that chord (the exact geometry of the two circles in the plane of
the race, not only its first order (w/2)^2/2 (2/D -+ 1/R)).  The depth of
the profile is min(defect_depth, that).  A ball defect meets the outer race
when the ball's spin turns it to the outer contact and the inner race half
a turn later, twice per ball revolution; the same gap on the ball is bridged
by the concave outer race at one and by the convex inner race at the other,
so the ball defect has a depth at each contact (deeper at the inner one).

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

from .frequencies import BearingFrequencies
from .kinematics import cage_ratio

NONE, OUTER, INNER, BALL = 0, 1, 2, 3
#: defect_location values by name (the dataset's and the studies' labels)
LOCATIONS = {"none": NONE, "outer": OUTER, "inner": INNER, "ball": BALL}

#: the scalar part of the kernel's fault array (the tables follow)
#: (F_DEPTH: a race defect's depth at its race, a ball defect's at the outer race's contact;
#: F_BALL_INNER_DEPTH: a ball defect's at the inner race's contact)
(F_KIND, F_DEPTH, F_HALF_WIDTH, F_COS_HALF, F_ANGLE, F_SPIN, F_OUTER_AMP, F_OUTER_ORDER, F_INNER_AMP,
 F_INNER_ORDER, F_COS_ANGLE, F_SIN_ANGLE, F_BALL_INNER_DEPTH) = range(13)
F_TABLES = 13


def sagitta(radius: float, half_chord: float) -> float:
    """How far a circle of ``radius`` lies beyond a chord of half-length ``half_chord``:
    radius - sqrt(radius^2 - h^2), written h^2 / (radius + sqrt(...)) (no cancellation)."""
    return half_chord * half_chord / (radius + math.sqrt(radius * radius - half_chord * half_chord))


def drop_limit(half_chord: float, ball_radius: float, race_radius: float, concave: bool) -> float:
    """How far a ball and a race come together where a gap whose edges lie a chord of
    half-length ``half_chord`` apart is bridged: the ball's sagitta over the chord less
    the race's for the concave outer race, plus it for the convex inner race."""
    ball, race = sagitta(ball_radius, half_chord), sagitta(race_radius, half_chord)
    return ball - race if concave else ball + race


def defect_surface_radius(location: int, inner_race_radius: float, outer_race_radius: float,
                          ball_diameter: float) -> float:
    """The radius of the surface the defect is on [m]: R_out, R_in or D/2."""
    return {OUTER: outer_race_radius, INNER: inner_race_radius, BALL: 0.5 * ball_diameter}[location]


def effective_depths(location: int, depth: float, width: float, inner_race_radius: float, outer_race_radius: float,
                     ball_diameter: float) -> tuple[float, float]:
    """The depth the ball drops into the defect at the outer race's contact and at the
    inner race's [m] (0 where the defect never passes): ``depth``, at most drop_limit of
    the edges' half chord rho sin(width / 2 rho), rho the radius of the surface the defect is
    on.  A gap wider than a body can bridge does not limit the drop."""
    r = 0.5 * ball_diameter
    rho = defect_surface_radius(location, inner_race_radius, outer_race_radius, ball_diameter)
    h = rho * math.sin(0.5 * width / rho)

    def at(race_radius, concave):
        if h >= r or h >= race_radius:
            return depth
        return min(depth, drop_limit(h, r, race_radius, concave))
    outer = at(outer_race_radius, True) if location != INNER else 0.0
    inner = at(inner_race_radius, False) if location != OUTER else 0.0
    return outer, inner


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
        half = 0.5 * p.defect_width / defect_surface_radius(p.defect_location, p.inner_race_radius,
                                                            p.outer_race_radius, p.ball_diameter)
        fault[F_KIND] = p.defect_location
        outer, inner = effective_depths(p.defect_location, p.defect_depth, p.defect_width, p.inner_race_radius,
                                        p.outer_race_radius, p.ball_diameter)
        fault[F_DEPTH] = inner if p.defect_location == INNER else outer
        fault[F_BALL_INNER_DEPTH] = inner if p.defect_location == BALL else 0.0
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
