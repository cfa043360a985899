"""Numerical kernel of the rigid rotor on two ball bearings (TwoBearingRotor): 4 degrees of freedom, RK4.

Each bearing is the paper's (``contact.bearing_force``, or ``contact.fault_force`` with its faults) at its
own axial station z, with its own cage angle; the rotor is rigid, so a station moves by

    x_s = x + z*tilt_y,   y_s = y - z*tilt_x

and a force (fx, fy) at z has the moments My = z*fx, Mx = -z*fy.  The equations (the paper's eqs. 11
for the centre, and the tilts with the gyroscopic terms of the polar inertia at speed omega):

    m ax = F_fixed + F_rotor - sum_s (F_s + c_s v_s)
    I_t d(tilt_rate_x)/dt = Mx - I_p omega tilt_rate_y
    I_t d(tilt_rate_y)/dt = My + I_p omega tilt_rate_x

State ``s`` (float64[11]): x, y [m], vx, vy [m/s], tilt_x, tilt_y [rad], tilt_rate_x, tilt_rate_y [rad/s],
rotor angle, cage angle of bearing a, of bearing b [rad].  Over one call the speed is omega + alpha*t and
the external loads are constant, as in ``kernel.advance``; within a step at constant speed the angles at
t+h/2 and t+h come from those at t by fixed rotations, and a faulty bearing's fault angles are computed
at every stage (``contact.fault_angles``).  The native kernel (fmu_src/native/physics/two_bearing_kernel.c)
computes the same, operation for operation.
"""
import math

import numpy as np

from .._jit import njit
from ..bearing.contact import (accumulate, ball_loads, bearing_force_life, fault_angles, fault_force,
                              fault_force_life)
from ..loads import unbalance_force
from ..stepping import BEYOND_LIMIT, NOT_FINITE, OK

STATE_SIZE = 11
(S_X, S_Y, S_VX, S_VY, S_TILT_X, S_TILT_Y, S_RATE_X, S_RATE_Y, S_ROTOR, S_CAGE_A, S_CAGE_B) = range(STATE_SIZE)
STATE_NAMES = ("x", "y", "vx", "vy", "tilt_x", "tilt_y", "tilt_rate_x", "tilt_rate_y", "rotor_angle",
               "bearing_a.cage_angle", "bearing_b.cage_angle")

#: the rotor array's layout (``rotor_array``)
(R_MASS, R_TRANSVERSE, R_POLAR, R_LOAD_AT, R_UNBALANCE_AT, R_STATIC_UNBALANCE, R_COUPLE_UNBALANCE, R_COUPLE_COS,
 R_COUPLE_SIN, R_LIMIT) = range(10)
R_SIZE = 10
#: a bearing array's layout (``bearing_array``): its constants, then the ball tables (cos, sin)
(B_POSITION, B_DAMPING, B_CLEARANCE, B_STIFFNESS, B_CAGE_RATIO, B_N_BALLS) = range(6)
B_BALLS = 6

#: a record row: the rotor's columns, then each bearing's, prefixed
ROTOR_COLUMNS = ("x", "y", "vx", "vy", "tilt_x", "tilt_y", "tilt_rate_x", "tilt_rate_y", "rotor_angle", "ax", "ay")
BEARING_COLUMNS = ("x", "y", "bearing_force_x", "bearing_force_y", "n_loaded_balls", "max_ball_load", "cage_angle",
                   "ax", "ay")
BEARINGS = ("bearing_a", "bearing_b")
RECORD_COLUMNS = ROTOR_COLUMNS + tuple(f"{b}.{c}" for b in BEARINGS for c in BEARING_COLUMNS)
_BEARING_AT = (len(ROTOR_COLUMNS), len(ROTOR_COLUMNS) + len(BEARING_COLUMNS))


@njit(inline="always")
def _rotor_loads(speed, alpha, rc, loads):
    """The force and the moment fixed in the rotor, in rotor axes, at this speed and acceleration: the
    inputs' and the unbalances' reactions (loads.unbalance_force; the couple's turned by its phase)."""
    _, _, rot_a, rot_b, mom_a, mom_b = loads
    ua, ub = unbalance_force(rc[5], speed, alpha)
    ca, cb = unbalance_force(rc[6], speed, alpha)
    cc, sc = rc[7], rc[8]
    return rot_a + ua, rot_b + ub, mom_a + (ca * cc - cb * sc), mom_b + (ca * sc + cb * cc)


@njit(inline="always")
def _rotor_constants(rotor):
    """The rotor array's numbers as a tuple (what the stages read: no array passes through them):
    1/m, 1/I_t, I_p, load and unbalance positions, static and couple unbalance, the couple's cos, sin."""
    return (1.0 / rotor[R_MASS], 1.0 / rotor[R_TRANSVERSE], rotor[R_POLAR], rotor[R_LOAD_AT], rotor[R_UNBALANCE_AT],
            rotor[R_STATIC_UNBALANCE], rotor[R_COUPLE_UNBALANCE], rotor[R_COUPLE_COS], rotor[R_COUPLE_SIN])


@njit(inline="always")
def _bearing_constants(b):
    """A bearing array's numbers as a tuple: position, damping, clearance, stiffness, cage ratio."""
    return b[B_POSITION], b[B_DAMPING], b[B_CLEARANCE], b[B_STIFFNESS], b[B_CAGE_RATIO]


@njit(inline="always")
def ball_tables(b):
    """The cos and sin of bearing b's balls' angles in its cage's frame (views into b)."""
    n = int(b[B_N_BALLS])
    return b[B_BALLS:B_BALLS + n], b[B_BALLS + n:B_BALLS + 2 * n]


@njit(inline="always")
def _bearing(x, y, vx, vy, tx, ty, wx, wy, c, sn, phi, psi, bc, ball_cos, ball_sin, fault, no_loads):
    """A bearing (its ``_bearing_constants`` and ``ball_tables``) at the rotor's state: the force it puts on the
    rotor (gx, gy) (restoring force and damping at its station), its restoring force (Fx, Fy), loaded
    balls, largest ball load and the reference life's sums (contact.bearing_force_life)."""
    z, damping, clearance, stiffness, ratio = bc
    xs = x + z * ty
    ys = y - z * tx
    if fault.size > 0:
        cd, sd, co, so, ci, si = fault_angles(phi, psi, ratio, fault)
        fx, fy, n_loaded, max_load, cubes, thirds = fault_force_life(xs, ys, c, sn, clearance, stiffness, ball_cos,
                                                                     ball_sin, fault, cd, sd, co, so, ci, si, no_loads)
    else:
        fx, fy, n_loaded, max_load, cubes, thirds = bearing_force_life(xs, ys, c, sn, clearance, stiffness, ball_cos,
                                                                       ball_sin)
    gx = -(fx + damping * (vx + z * wy))
    gy = -(fy + damping * (vy - z * wx))
    return gx, gy, fx, fy, n_loaded, max_load, cubes, thirds


@njit(inline="always")
def _accelerations(x, y, vx, vy, tx, ty, wx, wy, cphi, sphi, cpa, spa, cpb, spb, phi, psi_a, psi_b, speed, alpha,
                   rc, bca, bcb, cos_a, sin_a, cos_b, sin_b, fault_a, fault_b, loads,
                   no_loads):
    """(ax, ay, d tilt_rate_x/dt, d tilt_rate_y/dt) and both bearings' (Fx, Fy, largest ball load);
    ``loads``: the external loads (fix_x, fix_y, rot_a, rot_b, mom_a, mom_b) of ``advance``; ``cos_*``, ``sin_*``:
    each bearing's ball tables (``ball_tables``)."""
    fix_x, fix_y = loads[0], loads[1]
    fa, fb, ma, mb = _rotor_loads(speed, alpha, rc, loads)
    frx = fa * cphi - fb * sphi
    fry = fa * sphi + fb * cphi
    mrx = ma * cphi - mb * sphi
    mry = ma * sphi + mb * cphi
    gax, gay, fax, fay, _, la, cubes_a, thirds_a = _bearing(x, y, vx, vy, tx, ty, wx, wy, cpa, spa, phi, psi_a, bca,
                                                            cos_a, sin_a, fault_a, no_loads)
    gbx, gby, fbx, fby, _, lb, cubes_b, thirds_b = _bearing(x, y, vx, vy, tx, ty, wx, wy, cpb, spb, phi, psi_b, bcb,
                                                            cos_b, sin_b, fault_b, no_loads)
    zl, zu, za, zb = rc[3], rc[4], bca[0], bcb[0]
    fx = fix_x + frx + gax + gbx
    fy = fix_y + fry + gay + gby
    my = zl * fix_x + zu * frx + za * gax + zb * gbx + mrx
    mx = -(zl * fix_y + zu * fry + za * gay + zb * gby + mry)
    inv_mass, inv_it = rc[0], rc[1]
    gyro = rc[2] * speed
    return (fx * inv_mass, fy * inv_mass, (mx - gyro * wy) * inv_it, (my + gyro * wx) * inv_it,
            fax, fay, la, fbx, fby, lb, cubes_a, thirds_a, cubes_b, thirds_b)


@njit(inline="always")
def _turn(c, s, ch, sh):
    """cos and sin of an angle turned by the rotation (ch, sh)."""
    return c * ch - s * sh, s * ch + c * sh


@njit
def advance(s, n_steps, h, h_last, omega, alpha, rotor, ba, bb, fault_a, fault_b, fix_x, fix_y, rot_a, rot_b,
            mom_a, mom_b, stats_a, stats_b):
    """Advance ``s`` in place by n_steps RK4 steps of h, then one of h_last (if > 0).

    Over the call the speed is omega + alpha*tau, the force fixed in space (fix_*, at the load's
    position) and the force and moment fixed in the rotor (rot_*, at the unbalance's position, and
    mom_*; in rotor axes) are constant; the unbalances add their reactions at the current speed.
    ``stats_a``, ``stats_b`` (contact.STATS_SIZE, or empty) accumulate each bearing's interval
    statistics of its station (displacement about the call's first sample, acceleration, forces).
    Returns (status, steps done) as kernel.advance; on a fault ``s`` holds the last good state.
    """
    x, y, vx, vy, tx, ty, wx, wy = s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7]
    phi0, psi_a0, psi_b0 = s[8], s[9], s[10]
    za, zb = ba[B_POSITION], bb[B_POSITION]
    ratio_a, ratio_b = ba[B_CAGE_RATIO], bb[B_CAGE_RATIO]
    limit = rotor[R_LIMIT]
    collect = stats_a.size > 0
    xa_ref, ya_ref = x + za * ty, y - za * tx
    xb_ref, yb_ref = x + zb * ty, y - zb * tx
    n_total = n_steps + (1 if h_last > 0.0 else 0)
    accelerating = alpha != 0.0
    no_loads = np.empty(0)
    loads = (fix_x, fix_y, rot_a, rot_b, mom_a, mom_b)
    cos_a, sin_a = ball_tables(ba)
    cos_b, sin_b = ball_tables(bb)
    rc, bca, bcb = _rotor_constants(rotor), _bearing_constants(ba), _bearing_constants(bb)
    # K^(1/3) of each bearing: bearing_force_life's sums
    cbrt_a = bca[3] ** (1.0 / 3.0) if collect else 0.0
    cbrt_b = bcb[3] ** (1.0 / 3.0) if collect else 0.0
    # without a load turning with the rotor its angle's cos and sin multiply zeros: not computed
    turning = (rot_a != 0.0 or rot_b != 0.0 or mom_a != 0.0 or mom_b != 0.0 or rotor[R_STATIC_UNBALANCE] != 0.0
               or rotor[R_COUPLE_UNBALANCE] != 0.0)
    cphi = cphi_m = cphi_e = 1.0
    sphi = sphi_m = sphi_e = 0.0
    step = h
    ch, sh, cha, sha, chb, shb = _half_turns(0.5 * h * omega, ratio_a, ratio_b)
    for k in range(n_total):
        if k == n_steps:
            step = h_last
            ch, sh, cha, sha, chb, shb = _half_turns(0.5 * h_last * omega, ratio_a, ratio_b)
        hh = 0.5 * step
        tau = k * h
        a0 = omega * tau + 0.5 * alpha * tau * tau
        am = omega * (tau + hh) + 0.5 * alpha * (tau + hh) * (tau + hh)
        ae = omega * (tau + step) + 0.5 * alpha * (tau + step) * (tau + step)
        if turning:
            cphi, sphi = math.cos(phi0 + a0), math.sin(phi0 + a0)
        cpa, spa = math.cos(psi_a0 + ratio_a * a0), math.sin(psi_a0 + ratio_a * a0)
        cpb, spb = math.cos(psi_b0 + ratio_b * a0), math.sin(psi_b0 + ratio_b * a0)
        if accelerating:
            if turning:
                cphi_m, sphi_m = math.cos(phi0 + am), math.sin(phi0 + am)
                cphi_e, sphi_e = math.cos(phi0 + ae), math.sin(phi0 + ae)
            cpa_m, spa_m = math.cos(psi_a0 + ratio_a * am), math.sin(psi_a0 + ratio_a * am)
            cpa_e, spa_e = math.cos(psi_a0 + ratio_a * ae), math.sin(psi_a0 + ratio_a * ae)
            cpb_m, spb_m = math.cos(psi_b0 + ratio_b * am), math.sin(psi_b0 + ratio_b * am)
            cpb_e, spb_e = math.cos(psi_b0 + ratio_b * ae), math.sin(psi_b0 + ratio_b * ae)
        else:
            if turning:
                cphi_m, sphi_m = _turn(cphi, sphi, ch, sh)
                cphi_e, sphi_e = _turn(cphi_m, sphi_m, ch, sh)
            cpa_m, spa_m = _turn(cpa, spa, cha, sha)
            cpa_e, spa_e = _turn(cpa_m, spa_m, cha, sha)
            cpb_m, spb_m = _turn(cpb, spb, chb, shb)
            cpb_e, spb_e = _turn(cpb_m, spb_m, chb, shb)
        speed0 = omega + alpha * tau
        speed_m = omega + alpha * (tau + hh)
        speed_e = omega + alpha * (tau + step)
        ax1, ay1, bx1, by1, fax, fay, la, fbx, fby, lb, cubes_a, thirds_a, cubes_b, thirds_b = _accelerations(
            x, y, vx, vy, tx, ty, wx, wy, cphi, sphi, cpa, spa, cpb, spb, phi0 + a0, psi_a0 + ratio_a * a0,
            psi_b0 + ratio_b * a0, speed0, alpha, rc, bca, bcb, cos_a, sin_a, cos_b, sin_b, fault_a, fault_b, loads,
            no_loads)
        if collect:
            accumulate(stats_a, step, x + za * ty - xa_ref, y - za * tx - ya_ref, ax1 + za * by1, ay1 - za * bx1,
                        fax, fay, la, speed0, cubes_a, thirds_a * cbrt_a, 0.0, 0.0)
            accumulate(stats_b, step, x + zb * ty - xb_ref, y - zb * tx - yb_ref, ax1 + zb * by1, ay1 - zb * bx1,
                        fbx, fby, lb, speed0, cubes_b, thirds_b * cbrt_b, 0.0, 0.0)
        # stage 2 (t + h/2, after half a step of stage 1's rates)
        x2, y2, tx2, ty2 = x + hh * vx, y + hh * vy, tx + hh * wx, ty + hh * wy
        vx2, vy2, wx2, wy2 = vx + hh * ax1, vy + hh * ay1, wx + hh * bx1, wy + hh * by1
        ax2, ay2, bx2, by2, _, _, _, _, _, _, _, _, _, _ = _accelerations(
            x2, y2, vx2, vy2, tx2, ty2, wx2, wy2, cphi_m, sphi_m, cpa_m, spa_m, cpb_m, spb_m, phi0 + am,
            psi_a0 + ratio_a * am, psi_b0 + ratio_b * am, speed_m, alpha, rc, bca, bcb, cos_a, sin_a, cos_b,
            sin_b, fault_a, fault_b, loads, no_loads)
        # stage 3 (t + h/2, after half a step of stage 2's rates)
        x3, y3, tx3, ty3 = x + hh * vx2, y + hh * vy2, tx + hh * wx2, ty + hh * wy2
        vx3, vy3, wx3, wy3 = vx + hh * ax2, vy + hh * ay2, wx + hh * bx2, wy + hh * by2
        ax3, ay3, bx3, by3, _, _, _, _, _, _, _, _, _, _ = _accelerations(
            x3, y3, vx3, vy3, tx3, ty3, wx3, wy3, cphi_m, sphi_m, cpa_m, spa_m, cpb_m, spb_m, phi0 + am,
            psi_a0 + ratio_a * am, psi_b0 + ratio_b * am, speed_m, alpha, rc, bca, bcb, cos_a, sin_a, cos_b,
            sin_b, fault_a, fault_b, loads, no_loads)
        # stage 4 (t + h, after a whole step of stage 3's rates)
        x4, y4, tx4, ty4 = x + step * vx3, y + step * vy3, tx + step * wx3, ty + step * wy3
        vx4, vy4, wx4, wy4 = vx + step * ax3, vy + step * ay3, wx + step * bx3, wy + step * by3
        ax4, ay4, bx4, by4, _, _, _, _, _, _, _, _, _, _ = _accelerations(
            x4, y4, vx4, vy4, tx4, ty4, wx4, wy4, cphi_e, sphi_e, cpa_e, spa_e, cpb_e, spb_e, phi0 + ae,
            psi_a0 + ratio_a * ae, psi_b0 + ratio_b * ae, speed_e, alpha, rc, bca, bcb, cos_a, sin_a, cos_b,
            sin_b, fault_a, fault_b, loads, no_loads)
        sixth = step / 6.0
        x_new = x + sixth * (vx + 2.0 * (vx2 + vx3) + vx4)
        y_new = y + sixth * (vy + 2.0 * (vy2 + vy3) + vy4)
        tx_new = tx + sixth * (wx + 2.0 * (wx2 + wx3) + wx4)
        ty_new = ty + sixth * (wy + 2.0 * (wy2 + wy3) + wy4)
        vx_new = vx + sixth * (ax1 + 2.0 * (ax2 + ax3) + ax4)
        vy_new = vy + sixth * (ay1 + 2.0 * (ay2 + ay3) + ay4)
        wx_new = wx + sixth * (bx1 + 2.0 * (bx2 + bx3) + bx4)
        wy_new = wy + sixth * (by1 + 2.0 * (by2 + by3) + by4)
        # NaN fails every comparison, so this also catches non-finite values
        if not (abs(x_new) < limit and abs(y_new) < limit
                and abs(x_new + za * ty_new) < limit and abs(y_new - za * tx_new) < limit
                and abs(x_new + zb * ty_new) < limit and abs(y_new - zb * tx_new) < limit
                and abs(vx_new) < math.inf and abs(vy_new) < math.inf
                and abs(wx_new) < math.inf and abs(wy_new) < math.inf):
            finite = (math.isfinite(x_new) and math.isfinite(y_new) and math.isfinite(tx_new)
                      and math.isfinite(ty_new) and math.isfinite(vx_new) and math.isfinite(vy_new)
                      and math.isfinite(wx_new) and math.isfinite(wy_new))
            _store(s, x, y, vx, vy, tx, ty, wx, wy, phi0, psi_a0, psi_b0, ratio_a, ratio_b, a0)
            return (BEYOND_LIMIT if finite else NOT_FINITE), k
        x, y, vx, vy, tx, ty, wx, wy = x_new, y_new, vx_new, vy_new, tx_new, ty_new, wx_new, wy_new
    duration = n_steps * h + (h_last if h_last > 0.0 else 0.0)
    _store(s, x, y, vx, vy, tx, ty, wx, wy, phi0, psi_a0, psi_b0, ratio_a, ratio_b,
           omega * duration + 0.5 * alpha * duration * duration)
    return OK, n_total


@njit(inline="always")
def _half_turns(turn, ratio_a, ratio_b):
    """The half-step rotations at constant speed: of the rotor (turn) and of each cage."""
    return (math.cos(turn), math.sin(turn), math.cos(ratio_a * turn), math.sin(ratio_a * turn),
            math.cos(ratio_b * turn), math.sin(ratio_b * turn))


@njit(inline="always")
def _store(s, x, y, vx, vy, tx, ty, wx, wy, phi0, psi_a0, psi_b0, ratio_a, ratio_b, turned):
    s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7] = x, y, vx, vy, tx, ty, wx, wy
    s[8] = phi0 + turned
    s[9] = psi_a0 + ratio_a * turned
    s[10] = psi_b0 + ratio_b * turned


@njit
def write_record(s, speed, alpha, rotor, ba, bb, fault_a, fault_b, fix_x, fix_y, rot_a, rot_b, mom_a, mom_b, row):
    """One row of RECORD_COLUMNS at state ``s``, the loads at ``speed`` and ``alpha``."""
    no_loads = np.empty(0)
    loads = (fix_x, fix_y, rot_a, rot_b, mom_a, mom_b)
    cos_a, sin_a = ball_tables(ba)
    cos_b, sin_b = ball_tables(bb)
    rc, bca, bcb = _rotor_constants(rotor), _bearing_constants(ba), _bearing_constants(bb)
    phi, psi_a, psi_b = s[8], s[9], s[10]
    ax, ay, bx, by, _, _, _, _, _, _, _, _, _, _ = _accelerations(
        s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7], math.cos(phi), math.sin(phi), math.cos(psi_a),
        math.sin(psi_a), math.cos(psi_b), math.sin(psi_b), phi, psi_a, psi_b, speed, alpha, rc, bca, bcb,
        cos_a, sin_a, cos_b, sin_b, fault_a, fault_b, loads, no_loads)
    for j in range(9):
        row[j] = s[j]
    row[9] = ax
    row[10] = ay
    for i in range(2):
        b = ba if i == 0 else bb
        fault = fault_a if i == 0 else fault_b
        psi = psi_a if i == 0 else psi_b
        at = _BEARING_AT[i]
        z = b[B_POSITION]
        ball_cos, ball_sin = ball_tables(b)
        _, _, fx, fy, n_loaded, max_load, _, _ = _bearing(s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7], math.cos(psi),
                                                          math.sin(psi), phi, psi, _bearing_constants(b), ball_cos,
                                                          ball_sin, fault, no_loads)
        row[at] = s[0] + z * s[5]
        row[at + 1] = s[1] - z * s[4]
        row[at + 2] = fx
        row[at + 3] = fy
        row[at + 4] = n_loaded
        row[at + 5] = max_load
        row[at + 6] = psi
        row[at + 7] = ax + z * by
        row[at + 8] = ay - z * bx


@njit
def station_ball_loads(s, psi, b, fault, loads):
    """The contact load of each ball of bearing b [N] into ``loads`` (0 out of contact), at state ``s`` and
    the bearing's cage angle ``psi``."""
    z = b[B_POSITION]
    n = int(b[B_N_BALLS])
    xs = s[0] + z * s[5]
    ys = s[1] - z * s[4]
    c, sn = math.cos(psi), math.sin(psi)
    if fault.size > 0:
        cd, sd, co, so, ci, si = fault_angles(s[8], psi, b[B_CAGE_RATIO], fault)
        fault_force(xs, ys, c, sn, b[B_CLEARANCE], b[B_STIFFNESS], b[B_BALLS:B_BALLS + n],
                    b[B_BALLS + n:B_BALLS + 2 * n], fault, cd, sd, co, so, ci, si, loads)
    else:
        ball_loads(xs, ys, c, sn, b[B_CLEARANCE], b[B_STIFFNESS], b[B_BALLS:B_BALLS + n],
                   b[B_BALLS + n:B_BALLS + 2 * n], loads)


@njit
def integrate(s, n_records, steps_per_record, h, omega, rotor, ba, bb, fault_a, fault_b, fix_x, fix_y, rot_a, rot_b,
              mom_a, mom_b, record):
    """Run ``n_records`` output intervals at constant speed and loads, writing a row of RECORD_COLUMNS after
    each into ``record``.  Returns (status, rows written)."""
    no_stats = np.empty(0)
    for i in range(n_records):
        status, _ = advance(s, steps_per_record, h, 0.0, omega, 0.0, rotor, ba, bb, fault_a, fault_b, fix_x, fix_y,
                            rot_a, rot_b, mom_a, mom_b, no_stats, no_stats)
        if status != OK:
            return status, i
        write_record(s, omega, 0.0, rotor, ba, bb, fault_a, fault_b, fix_x, fix_y, rot_a, rot_b, mom_a, mom_b,
                     record[i])
    return OK, n_records
