"""Numerical kernel of the rotor on one bearing (RotorBearing): equations of motion, RK4.

The force and acceleration helpers that ``advance`` calls at every RK4 stage
are inlined by numba itself (``inline="always"``): behind a chain of calls
LLVM no longer inlines them, and the kernel ran at half its speed.

Pure functions of numbers and arrays, compiled by numba (see ``_jit``).  The
FMU, the reference runs, the sweeps and the benchmarks all call these.

State vector ``s`` (float64[6]): x, y [m], vx, vy [m/s], rotor angle phi,
cage angle psi [rad].  Over one call the external forces are held constant
and the speed is ``omega + alpha*t`` (a ramp is exact; alpha = 0 holds it).

Speed-ups that keep the paper's equations exact:
- ball j sits at theta_j = beta_j + psi with fixed beta_j = 2*pi*(j-1)/N, so
  the projection x*cos(theta_j) + y*sin(theta_j) equals u*cos(beta_j) +
  v*sin(beta_j) with (u, v) the displacement in the cage frame: the ball
  tables are computed once, and each force evaluation needs one rotation;
- within a step the angles at t+h/2 and t+h come from those at t by fixed
  rotations, so each RK4 step costs two sin/cos pairs, not six; the fault
  channels go on from the last step's end (exact trigonometry every
  CHANNEL_RESYNC steps), so a fault adds no sin/cos pair a step;
- angles inside a call are phi0 + omega*t + alpha*t^2/2 with t = k*h
  (integer step counts), never an accumulated sum.
"""
import math

import numpy as np

from .._jit import njit
from ..bearing.contact import (F_ANGLE, F_COS_ANGLE, F_INNER_AMP, F_INNER_ORDER, F_KIND, F_OUTER_AMP, F_OUTER_ORDER,
                               F_SIN_ANGLE, F_SPIN, accumulate, bearing_force, bearing_force_life, fault_angles,
                               fault_force, fault_force_life, outer_defect_angle)
from ..loads import unbalance_force
from ..stepping import BEYOND_LIMIT, NOT_FINITE, OK

STATE_SIZE = 6
#: columns of a record row written by ``integrate``
RECORD_COLUMNS = ("x", "y", "vx", "vy", "rotor_angle", "cage_angle",
                  "bearing_force_x", "bearing_force_y", "n_loaded_balls", "max_ball_load", "ax", "ay")


@njit(inline="always")
def _acceleration_and_force_faulty(x, y, vx, vy, cpsi, spsi, cphi, sphi, inv_mass, damping, clearance, stiffness,
                                   fix_x, fix_y, rot_a, rot_b, ball_cos, ball_sin, fault, cd, sd, co, so, ci, si,
                                   no_loads):
    """_acceleration_and_force with the faults (see fault_force_life)."""
    fbx, fby, _, max_load, cubes, thirds = fault_force_life(x, y, cpsi, spsi, clearance, stiffness, ball_cos,
                                                            ball_sin, fault, cd, sd, co, so, ci, si, no_loads)
    fx = fix_x + rot_a * cphi - rot_b * sphi - damping * vx - fbx
    fy = fix_y + rot_a * sphi + rot_b * cphi - damping * vy - fby
    return fx * inv_mass, fy * inv_mass, fbx, fby, max_load, cubes, thirds


@njit(inline="always")
def _acceleration_and_force(x, y, vx, vy, cpsi, spsi, cphi, sphi, inv_mass, damping, clearance, stiffness,
                            fix_x, fix_y, rot_a, rot_b, ball_cos, ball_sin):
    """Eqs. 11a/11b divided by m, and the bearing force they contain:
    (ax, ay, Fx, Fy, largest ball load, and the life's sums of bearing_force_life).  fix_* is the force
    fixed in space (load and external force); (rot_a, rot_b) the force fixed in the rotor, in rotor axes."""
    fbx, fby, _, max_load, cubes, thirds = bearing_force_life(x, y, cpsi, spsi, clearance, stiffness, ball_cos,
                                                              ball_sin)
    fx = fix_x + rot_a * cphi - rot_b * sphi - damping * vx - fbx
    fy = fix_y + rot_a * sphi + rot_b * cphi - damping * vy - fby
    return fx * inv_mass, fy * inv_mass, fbx, fby, max_load, cubes, thirds


@njit
def _acceleration(x, y, vx, vy, cpsi, spsi, cphi, sphi, inv_mass, damping, clearance, stiffness,
                  fix_x, fix_y, rot_a, rot_b, ball_cos, ball_sin):
    """Eqs. 11a/11b divided by m (see _acceleration_and_force)."""
    ax, ay, _, _, _, _, _ = _acceleration_and_force(x, y, vx, vy, cpsi, spsi, cphi, sphi, inv_mass, damping, clearance,
                                                    stiffness, fix_x, fix_y, rot_a, rot_b, ball_cos, ball_sin)
    return ax, ay


@njit(inline="always")
def stage_angles(tau, hh, step, omega, alpha, phi0, psi0, cage_ratio, accelerating, rotor_force, unbalance, rot_a,
                 ra0, c_half_psi, s_half_psi, c_half_phi, s_half_phi):
    """cos and sin of the cage's and the rotor's angles at a step's three stage times (tau, tau + h/2,
    tau + h from the call's start), and the rotor-fixed force along the rotor there: (cpsi, spsi,
    cpsi_m, spsi_m, cpsi_e, spsi_e, cphi, sphi, cphi_m, sphi_m, cphi_e, sphi_e, ra, ra_m, ra_e).  At
    constant speed by the half-step rotations from the step's start; accelerating, directly
    (phi0 + omega*t + alpha*t^2/2).  The rotor's angle only where a force turns with it (else
    (1, 0)), the force ``ra0`` unless the unbalance's changes with the speed."""
    cphi = cphi_m = cphi_e = 1.0
    sphi = sphi_m = sphi_e = 0.0
    ra = ra_m = ra_e = ra0
    if accelerating:
        a0 = omega * tau + 0.5 * alpha * tau * tau
        am = omega * (tau + hh) + 0.5 * alpha * (tau + hh) * (tau + hh)
        ae = omega * (tau + step) + 0.5 * alpha * (tau + step) * (tau + step)
        cpsi, spsi = math.cos(psi0 + cage_ratio * a0), math.sin(psi0 + cage_ratio * a0)
        cpsi_m, spsi_m = math.cos(psi0 + cage_ratio * am), math.sin(psi0 + cage_ratio * am)
        cpsi_e, spsi_e = math.cos(psi0 + cage_ratio * ae), math.sin(psi0 + cage_ratio * ae)
        if rotor_force:
            cphi, sphi = math.cos(phi0 + a0), math.sin(phi0 + a0)
            cphi_m, sphi_m = math.cos(phi0 + am), math.sin(phi0 + am)
            cphi_e, sphi_e = math.cos(phi0 + ae), math.sin(phi0 + ae)
            ra = rot_a + unbalance_force(unbalance, omega + alpha * tau, alpha)[0]
            ra_m = rot_a + unbalance_force(unbalance, omega + alpha * (tau + hh), alpha)[0]
            ra_e = rot_a + unbalance_force(unbalance, omega + alpha * (tau + step), alpha)[0]
    else:
        psi = psi0 + omega * cage_ratio * tau
        cpsi, spsi = math.cos(psi), math.sin(psi)
        cpsi_m = cpsi * c_half_psi - spsi * s_half_psi
        spsi_m = spsi * c_half_psi + cpsi * s_half_psi
        cpsi_e = cpsi_m * c_half_psi - spsi_m * s_half_psi
        spsi_e = spsi_m * c_half_psi + cpsi_m * s_half_psi
        if rotor_force:
            phi = phi0 + omega * tau
            cphi, sphi = math.cos(phi), math.sin(phi)
            cphi_m = cphi * c_half_phi - sphi * s_half_phi
            sphi_m = sphi * c_half_phi + cphi * s_half_phi
            cphi_e = cphi_m * c_half_phi - sphi_m * s_half_phi
            sphi_e = sphi_m * c_half_phi + cphi_m * s_half_phi
    return cpsi, spsi, cpsi_m, spsi_m, cpsi_e, spsi_e, cphi, sphi, cphi_m, sphi_m, cphi_e, sphi_e, ra, ra_m, ra_e


#: at constant speed a fault channel turns by the same rotation every step, so each step
#: starts from the last one's end (angle addition, no trigonometry); rounding would pile up
#: over a long call, so every CHANNEL_RESYNC steps of a call (and at its start) the angle is
#: taken from exact trigonometry again (tests/core/test_faults.py bounds the drift)
CHANNEL_RESYNC = 64


@njit(inline="always")
def _channel(on, off, m, accelerating, a0, am, ae, ch, sh, k, c_end, s_end):
    """cos and sin of a fault channel's angle off + m*a at step k's three stage times
    (a: the rotor angle turned since the call's start); at constant speed by the
    half-step rotation (ch, sh) of angle m*omega*h/2 from the last step's end
    (c_end, s_end), or from exact trigonometry where k % CHANNEL_RESYNC == 0.
    (1, 0) when it is off."""
    if not on:
        return 1.0, 0.0, 1.0, 0.0, 1.0, 0.0
    if accelerating:
        return (math.cos(off + m * a0), math.sin(off + m * a0), math.cos(off + m * am), math.sin(off + m * am),
                math.cos(off + m * ae), math.sin(off + m * ae))
    if k % CHANNEL_RESYNC == 0:
        c, s = math.cos(off + m * a0), math.sin(off + m * a0)
    else:
        c, s = c_end, s_end
    c_m = c * ch - s * sh
    s_m = s * ch + c * sh
    return c, s, c_m, s_m, c_m * ch - s_m * sh, s_m * ch + c_m * sh


@njit
def advance(s, n_steps, h, h_last, omega, alpha, cage_ratio, mass, damping, clearance, stiffness,
            fix_x, fix_y, rot_a, rot_b, unbalance, ball_cos, ball_sin, limit, stats, fault):
    """Advance ``s`` in place by n_steps RK4 steps of h, then one of h_last (if > 0).

    Over the call the speed is omega + alpha*tau (tau from the call's start),
    the forces fixed in space (fix_*) and in the rotor (rot_*) are constant,
    and the unbalance adds its own force at the current speed.  A ``stats``
    array of STATS_SIZE accumulates the interval statistics of the samples at
    the start of every step (x, y about stats' reference, s at the call's
    start: see ``accumulate``); an empty one collects nothing.  ``fault`` (see
    rotorbearing/bearing/faults.py) adds a defect or waviness; an empty one runs the
    defect-free arithmetic, untouched.

    Returns (status, steps done).  On a fault (non-finite state, or |x| or |y|
    beyond ``limit``) ``s`` holds the last good state and the count says
    after how many steps it happened.
    """
    x, y, vx, vy, phi0, psi0 = s[0], s[1], s[2], s[3], s[4], s[5]
    collect = stats.size > 0
    x_ref, y_ref = x, y
    stiffness_cbrt = stiffness ** (1.0 / 3.0) if collect else 0.0     # K^(1/3): bearing_force_life's sums
    inv_mass = 1.0 / mass
    n_total = n_steps + (1 if h_last > 0.0 else 0)
    accelerating = alpha != 0.0
    ua, ub = unbalance_force(unbalance, omega, alpha)
    ra0 = rot_a + ua   # constant unless accelerating
    rb = rot_b + ub
    rotor_force = ra0 != 0.0 or rb != 0.0 or (accelerating and unbalance != 0.0)
    # half-step rotations (constant speed only), recomputed for the short last step
    step = h
    c_half_psi, s_half_psi = math.cos(0.5 * step * omega * cage_ratio), math.sin(0.5 * step * omega * cage_ratio)
    c_half_phi, s_half_phi = math.cos(0.5 * step * omega), math.sin(0.5 * step * omega)
    # the faults' angle channels: off + m*turned (defect, outer and inner waviness)
    faulty = fault.size > 0
    d_on = o_on = i_on = outer_defect = False
    off_d = m_d = off_o = m_o = off_i = m_i = 0.0
    no_loads = np.empty(0)
    if faulty:
        kind = fault[F_KIND]
        d_on = kind == 2.0 or kind == 3.0     # the outer race's defect angle comes from the cage's
        outer_defect = kind == 1.0
        if kind == 3.0:
            off_d, m_d = fault[F_ANGLE] + fault[F_SPIN] * phi0, fault[F_SPIN]
        elif kind == 2.0:
            off_d, m_d = psi0 - phi0 - fault[F_ANGLE], cage_ratio - 1.0
        else:
            off_d, m_d = psi0 - fault[F_ANGLE], cage_ratio
        o_on = fault[F_OUTER_AMP] != 0.0
        off_o, m_o = fault[F_OUTER_ORDER] * psi0, fault[F_OUTER_ORDER] * cage_ratio
        i_on = fault[F_INNER_AMP] != 0.0
        off_i, m_i = fault[F_INNER_ORDER] * (psi0 - phi0), fault[F_INNER_ORDER] * (cage_ratio - 1.0)
    ch_d, sh_d = math.cos(0.5 * step * omega * m_d), math.sin(0.5 * step * omega * m_d)
    ch_o, sh_o = math.cos(0.5 * step * omega * m_o), math.sin(0.5 * step * omega * m_o)
    ch_i, sh_i = math.cos(0.5 * step * omega * m_i), math.sin(0.5 * step * omega * m_i)
    cd_e = sd_e = co_e = so_e = ci_e = si_e = 0.0      # the channels at the last step's end
    for k in range(n_total):
        if k == n_steps:
            step = h_last
            c_half_psi, s_half_psi = (math.cos(0.5 * step * omega * cage_ratio),
                                      math.sin(0.5 * step * omega * cage_ratio))
            c_half_phi, s_half_phi = math.cos(0.5 * step * omega), math.sin(0.5 * step * omega)
            if faulty:
                ch_d, sh_d = math.cos(0.5 * step * omega * m_d), math.sin(0.5 * step * omega * m_d)
                ch_o, sh_o = math.cos(0.5 * step * omega * m_o), math.sin(0.5 * step * omega * m_o)
                ch_i, sh_i = math.cos(0.5 * step * omega * m_i), math.sin(0.5 * step * omega * m_i)
        hh = 0.5 * step
        tau = k * h
        (cpsi, spsi, cpsi_m, spsi_m, cpsi_e, spsi_e, cphi, sphi, cphi_m, sphi_m, cphi_e, sphi_e, ra, ra_m,
         ra_e) = stage_angles(tau, hh, step, omega, alpha, phi0, psi0, cage_ratio, accelerating, rotor_force,
                              unbalance, rot_a, ra0, c_half_psi, s_half_psi, c_half_phi, s_half_phi)
        if faulty:
            if accelerating:
                a0 = omega * tau + 0.5 * alpha * tau * tau
                am = omega * (tau + hh) + 0.5 * alpha * (tau + hh) * (tau + hh)
                ae = omega * (tau + step) + 0.5 * alpha * (tau + step) * (tau + step)
            else:
                a0 = am = ae = omega * tau
            cd, sd, cd_m, sd_m, cd_e, sd_e = _channel(d_on, off_d, m_d, accelerating, a0, am, ae, ch_d, sh_d, k,
                                                      cd_e, sd_e)
            if outer_defect:
                ca, sa = fault[F_COS_ANGLE], fault[F_SIN_ANGLE]
                cd, sd = outer_defect_angle(cpsi, spsi, ca, sa)
                cd_m, sd_m = outer_defect_angle(cpsi_m, spsi_m, ca, sa)
                cd_e, sd_e = outer_defect_angle(cpsi_e, spsi_e, ca, sa)
            co, so, co_m, so_m, co_e, so_e = _channel(o_on, off_o, m_o, accelerating, a0, am, ae, ch_o, sh_o, k,
                                                      co_e, so_e)
            ci, si, ci_m, si_m, ci_e, si_e = _channel(i_on, off_i, m_i, accelerating, a0, am, ae, ch_i, sh_i, k,
                                                      ci_e, si_e)
            ax1, ay1, fbx1, fby1, load1, cubes1, thirds1 = _acceleration_and_force_faulty(
                x, y, vx, vy, cpsi, spsi, cphi, sphi, inv_mass, damping, clearance, stiffness, fix_x, fix_y, ra, rb,
                ball_cos, ball_sin, fault, cd, sd, co, so, ci, si, no_loads)
            if collect:
                accumulate(stats, step, x - x_ref, y - y_ref, ax1, ay1, fbx1, fby1, load1, omega + alpha * tau,
                           cubes1, thirds1 * stiffness_cbrt, 0.0, 0.0)
            vx2 = vx + hh * ax1
            vy2 = vy + hh * ay1
            ax2, ay2, _, _, _, _, _ = _acceleration_and_force_faulty(
                x + hh * vx, y + hh * vy, vx2, vy2, cpsi_m, spsi_m, cphi_m, sphi_m, inv_mass, damping, clearance,
                stiffness, fix_x, fix_y, ra_m, rb, ball_cos, ball_sin, fault, cd_m, sd_m, co_m, so_m, ci_m, si_m,
                no_loads)
            vx3 = vx + hh * ax2
            vy3 = vy + hh * ay2
            ax3, ay3, _, _, _, _, _ = _acceleration_and_force_faulty(
                x + hh * vx2, y + hh * vy2, vx3, vy3, cpsi_m, spsi_m, cphi_m, sphi_m, inv_mass, damping, clearance,
                stiffness, fix_x, fix_y, ra_m, rb, ball_cos, ball_sin, fault, cd_m, sd_m, co_m, so_m, ci_m, si_m,
                no_loads)
            vx4 = vx + step * ax3
            vy4 = vy + step * ay3
            ax4, ay4, _, _, _, _, _ = _acceleration_and_force_faulty(
                x + step * vx3, y + step * vy3, vx4, vy4, cpsi_e, spsi_e, cphi_e, sphi_e, inv_mass, damping,
                clearance, stiffness, fix_x, fix_y, ra_e, rb, ball_cos, ball_sin, fault, cd_e, sd_e, co_e, so_e,
                ci_e, si_e, no_loads)
        else:
            ax1, ay1, fbx1, fby1, load1, cubes1, thirds1 = _acceleration_and_force(
                x, y, vx, vy, cpsi, spsi, cphi, sphi, inv_mass, damping, clearance, stiffness, fix_x, fix_y, ra, rb,
                ball_cos, ball_sin)
            if collect:
                accumulate(stats, step, x - x_ref, y - y_ref, ax1, ay1, fbx1, fby1, load1, omega + alpha * tau,
                           cubes1, thirds1 * stiffness_cbrt, 0.0, 0.0)
            vx2 = vx + hh * ax1
            vy2 = vy + hh * ay1
            ax2, ay2 = _acceleration(x + hh * vx, y + hh * vy, vx2, vy2, cpsi_m, spsi_m, cphi_m, sphi_m,
                                     inv_mass, damping, clearance, stiffness, fix_x, fix_y, ra_m, rb,
                                     ball_cos, ball_sin)
            vx3 = vx + hh * ax2
            vy3 = vy + hh * ay2
            ax3, ay3 = _acceleration(x + hh * vx2, y + hh * vy2, vx3, vy3, cpsi_m, spsi_m, cphi_m, sphi_m,
                                     inv_mass, damping, clearance, stiffness, fix_x, fix_y, ra_m, rb,
                                     ball_cos, ball_sin)
            vx4 = vx + step * ax3
            vy4 = vy + step * ay3
            ax4, ay4 = _acceleration(x + step * vx3, y + step * vy3, vx4, vy4, cpsi_e, spsi_e, cphi_e, sphi_e,
                                     inv_mass, damping, clearance, stiffness, fix_x, fix_y, ra_e, rb,
                                     ball_cos, ball_sin)
        sixth = step / 6.0
        x_new = x + sixth * (vx + 2.0 * (vx2 + vx3) + vx4)
        y_new = y + sixth * (vy + 2.0 * (vy2 + vy3) + vy4)
        vx_new = vx + sixth * (ax1 + 2.0 * (ax2 + ax3) + ax4)
        vy_new = vy + sixth * (ay1 + 2.0 * (ay2 + ay3) + ay4)
        # NaN fails every comparison, so this also catches non-finite values
        if not (abs(x_new) < limit and abs(y_new) < limit
                and abs(vx_new) < math.inf and abs(vy_new) < math.inf):
            finite = (math.isfinite(x_new) and math.isfinite(y_new)
                      and math.isfinite(vx_new) and math.isfinite(vy_new))
            s[0], s[1], s[2], s[3] = x, y, vx, vy
            turned = omega * tau + 0.5 * alpha * tau * tau
            s[4] = phi0 + turned
            s[5] = psi0 + cage_ratio * turned
            return (BEYOND_LIMIT if finite else NOT_FINITE), k
        x, y, vx, vy = x_new, y_new, vx_new, vy_new
    duration = n_steps * h + (h_last if h_last > 0.0 else 0.0)
    turned = omega * duration + 0.5 * alpha * duration * duration
    s[0], s[1], s[2], s[3] = x, y, vx, vy
    s[4] = phi0 + turned
    s[5] = psi0 + cage_ratio * turned
    return OK, n_total


@njit
def integrate(s, n_records, steps_per_record, h, omega, cage_ratio, mass, damping, clearance,
              stiffness, fix_x, fix_y, rot_a, rot_b, unbalance, ball_cos, ball_sin, limit, fault, record):
    """Run ``n_records`` output intervals at constant speed and forces,
    writing the state and bearing outputs after each into ``record``
    (shape (n_records, len(RECORD_COLUMNS))).  Returns (status, rows written)."""
    no_stats = np.empty(0)          # a global array would be read-only inside numba
    for i in range(n_records):
        status, _ = advance(s, steps_per_record, h, 0.0, omega, 0.0, cage_ratio, mass, damping,
                            clearance, stiffness, fix_x, fix_y, rot_a, rot_b, unbalance, ball_cos,
                            ball_sin, limit, no_stats, fault)
        if status != OK:
            return status, i
        write_record(s, omega, 0.0, cage_ratio, mass, damping, clearance, stiffness, fix_x, fix_y, rot_a, rot_b,
                     unbalance, ball_cos, ball_sin, fault, record[i])
    return OK, n_records


@njit
def state_outputs(s, omega, alpha, cage_ratio, mass, damping, clearance, stiffness, fix_x, fix_y, rot_a, rot_b,
                  unbalance, ball_cos, ball_sin, fault):
    """The bearing's outputs at state ``s`` and the rotor's acceleration there (eqs. 11 with
    the forces at speed omega and acceleration alpha): (Fx, Fy, loaded balls, largest
    ball load, ax, ay)."""
    cpsi, spsi = math.cos(s[5]), math.sin(s[5])
    cphi, sphi = math.cos(s[4]), math.sin(s[4])
    ua, ub = unbalance_force(unbalance, omega, alpha)
    inv_mass = 1.0 / mass
    if fault.size == 0:
        fbx, fby, n_loaded, max_load = bearing_force(s[0], s[1], cpsi, spsi, clearance, stiffness, ball_cos, ball_sin)
        ax, ay = _acceleration(s[0], s[1], s[2], s[3], cpsi, spsi, cphi, sphi, inv_mass, damping, clearance,
                               stiffness, fix_x, fix_y, rot_a + ua, rot_b + ub, ball_cos, ball_sin)
    else:
        cd, sd, co, so, ci, si = fault_angles(s[4], s[5], cage_ratio, fault)
        no_loads = np.empty(0)
        fbx, fby, n_loaded, max_load = fault_force(s[0], s[1], cpsi, spsi, clearance, stiffness, ball_cos, ball_sin,
                                                   fault, cd, sd, co, so, ci, si, no_loads)
        ax, ay, _, _, _, _, _ = _acceleration_and_force_faulty(
            s[0], s[1], s[2], s[3], cpsi, spsi, cphi, sphi, inv_mass, damping, clearance, stiffness, fix_x, fix_y,
            rot_a + ua, rot_b + ub, ball_cos, ball_sin, fault, cd, sd, co, so, ci, si, no_loads)
    return fbx, fby, n_loaded, max_load, ax, ay


@njit
def write_record(s, omega, alpha, cage_ratio, mass, damping, clearance, stiffness, fix_x, fix_y, rot_a, rot_b,
                 unbalance, ball_cos, ball_sin, fault, row):
    """One row of RECORD_COLUMNS for state ``s``."""
    fbx, fby, n_loaded, max_load, ax, ay = state_outputs(s, omega, alpha, cage_ratio, mass, damping, clearance,
                                                         stiffness, fix_x, fix_y, rot_a, rot_b, unbalance,
                                                         ball_cos, ball_sin, fault)
    for j in range(STATE_SIZE):
        row[j] = s[j]
    row[6] = fbx
    row[7] = fby
    row[8] = n_loaded
    row[9] = max_load
    row[10] = ax
    row[11] = ay
