"""One ball bearing's contact, as every rotor model's kernel calls it: the Hertzian force of the balls
on the inner race (the paper's eqs. 8-9), each ball's load, the surface faults and waviness
(rotorbearing/bearing/faults.py builds their array), and the interval statistics a kernel accumulates
of each bearing (the interval outputs, rotorbearing/bearing/interval_outputs.py, read them).

Pure functions of numbers and arrays, compiled by numba (see ``_jit``); ``fault_force`` and
``outer_defect_angle`` are inlined into the kernels' RK4 stages by numba itself (``inline="always"``).
"""
import math

import numpy as np

from .._jit import njit
from .life import equivalent_dynamic_load

#: the fault array's layout (built by rotorbearing.bearing.faults.fault_array; empty: no fault)
(F_KIND, F_DEPTH, F_HALF_WIDTH, F_COS_HALF, F_ANGLE, F_SPIN, F_OUTER_AMP, F_OUTER_ORDER, F_INNER_AMP,
 F_INNER_ORDER, F_COS_ANGLE, F_SIN_ANGLE, F_BALL_INNER_DEPTH) = range(13)
F_TABLES = 13
HALF_PI = 0.5 * math.pi


def ball_tables(n_balls: int):
    """cos and sin of the balls' angles in the cage frame, ball 1 at 0."""
    beta = 2.0 * np.pi * np.arange(n_balls) / n_balls
    return np.cos(beta), np.sin(beta)


@njit(inline="always")
def bearing_force_life(x, y, cpsi, spsi, clearance, stiffness, ball_cos, ball_sin):
    """``bearing_force`` and the sums the reference life takes of the balls' loads (see
    ``accumulate``): (Fx, Fy, loaded balls, largest ball load, sum Q^3 [N^3], sum Q^3 delta^0.5
    [N^3 m^0.5]); K^(1/3) sum Q^3 delta^0.5 is sum Q^(10/3), with no cube root per ball."""
    u = x * cpsi + y * spsi
    v = y * cpsi - x * spsi
    fu = 0.0
    fv = 0.0
    n_loaded = 0
    max_load = 0.0
    cubes = 0.0
    thirds = 0.0
    for j in range(ball_cos.size):
        deflection = u * ball_cos[j] + v * ball_sin[j] - clearance
        if deflection > 0.0:
            root = math.sqrt(deflection)
            load = stiffness * deflection * root
            fu += load * ball_cos[j]
            fv += load * ball_sin[j]
            n_loaded += 1
            if load > max_load:
                max_load = load
            cube = load * load * load
            cubes += cube
            thirds += cube * root
    return fu * cpsi - fv * spsi, fu * spsi + fv * cpsi, n_loaded, max_load, cubes, thirds


@njit
def bearing_force(x, y, cpsi, spsi, clearance, stiffness, ball_cos, ball_sin):
    """Total Hertzian force of the balls on the inner race (eqs. 8-9).

    Returns (Fx, Fy, number of loaded balls, largest ball load) [N, N, 1, N];
    the force is the restoring force, i.e. it acts on the rotor as -F.
    """
    fx, fy, n_loaded, max_load, _, _ = bearing_force_life(x, y, cpsi, spsi, clearance, stiffness, ball_cos,
                                                          ball_sin)
    return fx, fy, n_loaded, max_load


@njit
def ball_loads(x, y, cpsi, spsi, clearance, stiffness, ball_cos, ball_sin, loads):
    """The contact load of each ball [N] into ``loads`` (0 out of contact)."""
    u = x * cpsi + y * spsi
    v = y * cpsi - x * spsi
    for j in range(ball_cos.size):
        deflection = u * ball_cos[j] + v * ball_sin[j] - clearance
        loads[j] = stiffness * deflection * math.sqrt(deflection) if deflection > 0.0 else 0.0


@njit(inline="always")
def fault_force_life(x, y, cpsi, spsi, clearance, stiffness, ball_cos, ball_sin, fault, cd, sd, co, so, ci, si,
                     loads):
    """bearing_force_life with the surface faults of ``fault`` (see rotorbearing/bearing/faults.py).

    (cd, sd): cos and sin of the defect channel's angle: for a race defect, ball 1's
    angle from the defect (outer race: theta_1 - defect; inner race: theta_1 - phi -
    defect), for a ball defect the defect's angle on ball 1 from its outer contact;
    (co, so), (ci, si): of N_o*psi and N_i*(psi - phi), the waviness phases.  Ball j's
    angles follow from ball 1's by the ball tables.  The race surface rises towards
    the balls by A*cos(N*theta) (waviness) and a ball over the defect loses the
    half-sine depth*cos(pi/2 * angle/half width) (a ball defect at the inner race's
    contact its depth there, F_BALL_INNER_DEPTH).  Fills ``loads`` when it has a size.
    """
    u = x * cpsi + y * spsi
    v = y * cpsi - x * spsi
    n = ball_cos.size
    kind = fault[F_KIND]
    race_defect = kind == 1.0 or kind == 2.0
    depth = fault[F_DEPTH]
    ball_inner_depth = fault[F_BALL_INNER_DEPTH]
    half = fault[F_HALF_WIDTH]
    cos_half = fault[F_COS_HALF]
    a_o = fault[F_OUTER_AMP]
    a_i = fault[F_INNER_AMP]
    fill = loads.size > 0
    fu = 0.0
    fv = 0.0
    n_loaded = 0
    max_load = 0.0
    cubes = 0.0
    thirds = 0.0
    for j in range(n):
        deflection = u * ball_cos[j] + v * ball_sin[j] - clearance
        if a_o != 0.0:
            deflection += a_o * (fault[F_TABLES + j] * co - fault[F_TABLES + n + j] * so)
        if a_i != 0.0:
            deflection += a_i * (fault[F_TABLES + 2 * n + j] * ci - fault[F_TABLES + 3 * n + j] * si)
        # a defect only takes deflection away: a ball out of contact stays out
        if deflection > 0.0 and race_defect:
            c = ball_cos[j] * cd - ball_sin[j] * sd
            if c > cos_half:
                sn = ball_sin[j] * cd + ball_cos[j] * sd
                deflection -= depth * math.cos(HALF_PI * math.atan2(sn, c) / half)
        elif deflection > 0.0 and kind == 3.0 and j == 0:
            if cd > cos_half:          # at the outer race's contact
                deflection -= depth * math.cos(HALF_PI * math.atan2(sd, cd) / half)
            elif -cd > cos_half:       # at the inner race's
                deflection -= ball_inner_depth * math.cos(HALF_PI * math.atan2(-sd, -cd) / half)
        load = 0.0
        if deflection > 0.0:
            root = math.sqrt(deflection)
            load = stiffness * deflection * root
            fu += load * ball_cos[j]
            fv += load * ball_sin[j]
            n_loaded += 1
            if load > max_load:
                max_load = load
            cube = load * load * load
            cubes += cube
            thirds += cube * root
        if fill:
            loads[j] = load
    return fu * cpsi - fv * spsi, fu * spsi + fv * cpsi, n_loaded, max_load, cubes, thirds


@njit(inline="always")
def fault_force(x, y, cpsi, spsi, clearance, stiffness, ball_cos, ball_sin, fault, cd, sd, co, so, ci, si, loads):
    """bearing_force with the surface faults of ``fault`` (see fault_force_life)."""
    fx, fy, n_loaded, max_load, _, _ = fault_force_life(x, y, cpsi, spsi, clearance, stiffness, ball_cos, ball_sin,
                                                        fault, cd, sd, co, so, ci, si, loads)
    return fx, fy, n_loaded, max_load


@njit
def fault_angles(phi, psi, cage_ratio, fault):
    """(cd, sd, co, so, ci, si) of fault_force at rotor angle phi and cage angle psi."""
    kind = fault[F_KIND]
    if kind == 3.0:
        d = fault[F_ANGLE] + fault[F_SPIN] * phi
    else:
        d = psi - phi - fault[F_ANGLE]
    cd, sd = math.cos(d), math.sin(d)
    if kind == 1.0:                   # as advance does it: the cage's angle turned back by the defect's
        cpsi, spsi = math.cos(psi), math.sin(psi)
        cd, sd = outer_defect_angle(cpsi, spsi, fault[F_COS_ANGLE], fault[F_SIN_ANGLE])
    o = fault[F_OUTER_ORDER] * psi
    i = fault[F_INNER_ORDER] * (psi - phi)
    return cd, sd, math.cos(o), math.sin(o), math.cos(i), math.sin(i)


@njit(inline="always")
def outer_defect_angle(cpsi, spsi, ca, sa):
    """cos and sin of psi - defect_angle from those of psi (no trigonometry)."""
    return cpsi * ca + spsi * sa, spsi * ca - cpsi * sa


#: interval statistics accumulated by ``advance`` (indices into its ``stats``
#: array): sums weighted by the solver step, of the samples at the start of
#: every solver step; x and y about the interval's first sample
(ST_WEIGHT, ST_X, ST_Y, ST_XX, ST_YY, ST_AX, ST_AY, ST_AXX, ST_AYY, ST_X_MIN, ST_X_MAX, ST_Y_MIN, ST_Y_MAX,
 ST_LOAD_PEAK, ST_FR15, ST_FR15_SPEED, ST_FR3_SPEED, ST_SPEED, ST_FR, ST_INNER_DAMAGE, ST_OUTER_DAMAGE) = range(21)
STATS_SIZE = 21


def new_stats():
    """A ``stats`` array for ``advance``, empty."""
    stats = np.zeros(STATS_SIZE)
    reset_stats(stats)
    return stats


@njit
def reset_stats(stats):
    for i in range(STATS_SIZE):
        stats[i] = 0.0
    stats[ST_X_MIN] = stats[ST_Y_MIN] = math.inf
    stats[ST_X_MAX] = stats[ST_Y_MAX] = -math.inf


@njit
def accumulate(stats, w, dx, dy, ax, ay, fbx, fby, max_load, speed, inner_damage, outer_damage, axial, axial_factor):
    """One sample (weight w: its solver step) into the interval statistics; ``inner_damage`` and
    ``outer_damage`` are the balls' sum Q^3 and sum Q^(10/3) [N^3, N^(10/3)], each ball's term scaled by its
    contact's capacity relative to the contact angle 0 (1 in the radial contact): the reference life's
    damage of the rotating and the stationary race per revolution (interval_outputs.py). ``axial``: the
    balls' axial force [N] (0 in the radial contact), which enters the basic life's load by ISO 281's
    P = X F_r + Y F_a (life.equivalent_dynamic_load, ``axial_factor`` f_0 / C_0 [1/N])."""
    stats[ST_WEIGHT] += w
    stats[ST_X] += w * dx
    stats[ST_Y] += w * dy
    stats[ST_XX] += w * dx * dx
    stats[ST_YY] += w * dy * dy
    stats[ST_AX] += w * ax
    stats[ST_AY] += w * ay
    stats[ST_AXX] += w * ax * ax
    stats[ST_AYY] += w * ay * ay
    if dx < stats[ST_X_MIN]:
        stats[ST_X_MIN] = dx
    if dx > stats[ST_X_MAX]:
        stats[ST_X_MAX] = dx
    if dy < stats[ST_Y_MIN]:
        stats[ST_Y_MIN] = dy
    if dy > stats[ST_Y_MAX]:
        stats[ST_Y_MAX] = dy
    if max_load > stats[ST_LOAD_PEAK]:
        stats[ST_LOAD_PEAK] = max_load
    # the radial load carried (friction's load term goes as Fr^1.5, life as P^3 per revolution,
    # the minimum-load check takes its mean)
    fr2 = fbx * fbx + fby * fby
    fr = math.sqrt(fr2)
    fr15 = fr * math.sqrt(fr)
    revs = w * abs(speed)
    stats[ST_FR15] += w * fr15
    stats[ST_FR15_SPEED] += revs * fr15
    if axial == 0.0:
        stats[ST_FR3_SPEED] += revs * fr2 * fr
    else:
        p = equivalent_dynamic_load(fr, axial, axial_factor)
        stats[ST_FR3_SPEED] += revs * p * p * p
    stats[ST_SPEED] += revs
    stats[ST_FR] += w * fr
    stats[ST_INNER_DAMAGE] += revs * inner_damage
    stats[ST_OUTER_DAMAGE] += revs * outer_damage


#: ``advance``'s stats argument to collect nothing, and its fault argument for no fault
NO_STATS = np.zeros(0)
NO_FAULT = np.zeros(0)
