"""Numerical kernel of the rotor on one bearing with the contact in three dimensions
(RotorBearing's ``contact_model`` 1): the radial motion of kernel.py plus the axial one, RK4.

State vector ``s`` (float64[8]): x, y [m], vx, vy [m/s], rotor angle phi, cage angle psi [rad]
(kernel.py's six, in its order), then z [m], vz [m/s]. The balls' contact is
rotorbearing/bearing/contact_3d.py's, the tilt held at 0 (its moment is a reaction, an output).
Axially the rotor carries the force fixed in space ``fix_z`` (the axial load, the external axial
force and the wave spring's preload) less ``spring_stiffness * z`` (the spring relaxes as the
rotor moves along +z towards it), the balls' axial force and the damping ``damping * vz``.

The angles and the unbalance are kernel.advance's (``kernel.stage_angles``); surface faults are not part of
this contact (the parameters refuse them together).  Pure functions of numbers and arrays,
compiled by numba (see ``_jit``).
"""
import math

from .._jit import njit
from ..bearing.contact import accumulate
from ..bearing.contact_3d import ball_loads_3d, bearing_force_3d, bearing_force_3d_life, contact_angle_range
from ..loads import unbalance_force
from ..stepping import BEYOND_LIMIT, NOT_FINITE, OK
from .kernel import RECORD_COLUMNS, stage_angles

STATE_SIZE = 8
#: kernel.RECORD_COLUMNS, then the axial motion and the three-dimensional contact's outputs
AXIAL_COLUMNS = ("z", "vz", "bearing_force_z", "bearing_moment_x", "bearing_moment_y", "contact_angle_min",
                 "contact_angle_max", "az")
RECORD_COLUMNS_3D = RECORD_COLUMNS + AXIAL_COLUMNS


@njit(inline="always")
def _acceleration_3d(x, y, z, vx, vy, vz, cpsi, spsi, cphi, sphi, inv_mass, damping, clearance, stiffness,
                     groove_distance, lever, spring_stiffness, fix_x, fix_y, fix_z, rot_a, rot_b, ball_cos, ball_sin,
                     weights, life):
    """The rotor's acceleration (ax, ay, az) and the bearing's force and largest ball load it contains
    (Fx, Fy, Fz, largest): eqs. 11 with the axial equation beside them; with ``life`` the reference
    life's sums of bearing_force_3d_life too (else 0)."""
    fbx, fby, fbz, _, _, _, max_load, cubes, thirds = bearing_force_3d_life(
        x, y, z, cpsi, spsi, clearance, stiffness, groove_distance, lever, ball_cos, ball_sin, weights, life)
    fx = fix_x + rot_a * cphi - rot_b * sphi - damping * vx - fbx
    fy = fix_y + rot_a * sphi + rot_b * cphi - damping * vy - fby
    fz = fix_z - spring_stiffness * z - damping * vz - fbz
    return fx * inv_mass, fy * inv_mass, fz * inv_mass, fbx, fby, fbz, max_load, cubes, thirds


@njit
def advance_3d(s, n_steps, h, h_last, omega, alpha, cage_ratio, mass, damping, clearance, stiffness, groove_distance,
               lever, spring_stiffness, fix_x, fix_y, fix_z, rot_a, rot_b, unbalance, ball_cos, ball_sin, limit,
               stats, weights, axial_factor):
    """kernel.advance for the state of eight: advance ``s`` in place by n_steps RK4 steps of h, then
    one of h_last (if > 0), the forces held, the speed omega + alpha*tau; ``stats`` as there (the
    radial samples, the reference life's at each ball's contact angle with ``weights``
    (contact_3d.life_weights), the basic life's load with the axial force, ``axial_factor`` f_0 / C_0 [1/N]),
    empty to collect nothing.  Returns (status, steps done); on a fault (non-finite
    state, or |x|, |y| or |z| beyond ``limit``) ``s`` holds the last good state."""
    x, y, vx, vy, phi0, psi0, z, vz = s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7]
    collect = stats.size > 0
    x_ref, y_ref = x, y
    stiffness_cbrt = stiffness ** (1.0 / 3.0) if collect else 0.0     # K^(1/3): bearing_force_3d_life's sums
    inv_mass = 1.0 / mass
    n_total = n_steps + (1 if h_last > 0.0 else 0)
    accelerating = alpha != 0.0
    ua, ub = unbalance_force(unbalance, omega, alpha)
    ra0 = rot_a + ua
    rb = rot_b + ub
    rotor_force = ra0 != 0.0 or rb != 0.0 or (accelerating and unbalance != 0.0)
    step = h
    c_half_psi, s_half_psi = math.cos(0.5 * step * omega * cage_ratio), math.sin(0.5 * step * omega * cage_ratio)
    c_half_phi, s_half_phi = math.cos(0.5 * step * omega), math.sin(0.5 * step * omega)
    for k in range(n_total):
        if k == n_steps:
            step = h_last
            c_half_psi, s_half_psi = (math.cos(0.5 * step * omega * cage_ratio),
                                      math.sin(0.5 * step * omega * cage_ratio))
            c_half_phi, s_half_phi = math.cos(0.5 * step * omega), math.sin(0.5 * step * omega)
        hh = 0.5 * step
        tau = k * h
        (cpsi, spsi, cpsi_m, spsi_m, cpsi_e, spsi_e, cphi, sphi, cphi_m, sphi_m, cphi_e, sphi_e, ra, ra_m,
         ra_e) = stage_angles(tau, hh, step, omega, alpha, phi0, psi0, cage_ratio, accelerating, rotor_force,
                              unbalance, rot_a, ra0, c_half_psi, s_half_psi, c_half_phi, s_half_phi)
        ax1, ay1, az1, fbx1, fby1, fbz1, load1, cubes1, thirds1 = _acceleration_3d(
            x, y, z, vx, vy, vz, cpsi, spsi, cphi, sphi, inv_mass, damping, clearance, stiffness, groove_distance,
            lever, spring_stiffness, fix_x, fix_y, fix_z, ra, rb, ball_cos, ball_sin, weights, collect)
        if collect:
            accumulate(stats, step, x - x_ref, y - y_ref, ax1, ay1, fbx1, fby1, load1, omega + alpha * tau, cubes1,
                       thirds1 * stiffness_cbrt, fbz1, axial_factor)
        vx2 = vx + hh * ax1
        vy2 = vy + hh * ay1
        vz2 = vz + hh * az1
        ax2, ay2, az2, _, _, _, _, _, _ = _acceleration_3d(
            x + hh * vx, y + hh * vy, z + hh * vz, vx2, vy2, vz2, cpsi_m, spsi_m, cphi_m, sphi_m, inv_mass, damping,
            clearance, stiffness, groove_distance, lever, spring_stiffness, fix_x, fix_y, fix_z, ra_m, rb, ball_cos,
            ball_sin, weights, False)
        vx3 = vx + hh * ax2
        vy3 = vy + hh * ay2
        vz3 = vz + hh * az2
        ax3, ay3, az3, _, _, _, _, _, _ = _acceleration_3d(
            x + hh * vx2, y + hh * vy2, z + hh * vz2, vx3, vy3, vz3, cpsi_m, spsi_m, cphi_m, sphi_m, inv_mass,
            damping, clearance, stiffness, groove_distance, lever, spring_stiffness, fix_x, fix_y, fix_z, ra_m, rb,
            ball_cos, ball_sin, weights, False)
        vx4 = vx + step * ax3
        vy4 = vy + step * ay3
        vz4 = vz + step * az3
        ax4, ay4, az4, _, _, _, _, _, _ = _acceleration_3d(
            x + step * vx3, y + step * vy3, z + step * vz3, vx4, vy4, vz4, cpsi_e, spsi_e, cphi_e, sphi_e, inv_mass,
            damping, clearance, stiffness, groove_distance, lever, spring_stiffness, fix_x, fix_y, fix_z, ra_e, rb,
            ball_cos, ball_sin, weights, False)
        sixth = step / 6.0
        x_new = x + sixth * (vx + 2.0 * (vx2 + vx3) + vx4)
        y_new = y + sixth * (vy + 2.0 * (vy2 + vy3) + vy4)
        z_new = z + sixth * (vz + 2.0 * (vz2 + vz3) + vz4)
        vx_new = vx + sixth * (ax1 + 2.0 * (ax2 + ax3) + ax4)
        vy_new = vy + sixth * (ay1 + 2.0 * (ay2 + ay3) + ay4)
        vz_new = vz + sixth * (az1 + 2.0 * (az2 + az3) + az4)
        # NaN fails every comparison, so this also catches non-finite values
        if not (abs(x_new) < limit and abs(y_new) < limit and abs(z_new) < limit
                and abs(vx_new) < math.inf and abs(vy_new) < math.inf and abs(vz_new) < math.inf):
            finite = (math.isfinite(x_new) and math.isfinite(y_new) and math.isfinite(z_new)
                      and math.isfinite(vx_new) and math.isfinite(vy_new) and math.isfinite(vz_new))
            s[0], s[1], s[2], s[3], s[6], s[7] = x, y, vx, vy, z, vz
            turned = omega * tau + 0.5 * alpha * tau * tau
            s[4] = phi0 + turned
            s[5] = psi0 + cage_ratio * turned
            return (BEYOND_LIMIT if finite else NOT_FINITE), k
        x, y, z, vx, vy, vz = x_new, y_new, z_new, vx_new, vy_new, vz_new
    duration = n_steps * h + (h_last if h_last > 0.0 else 0.0)
    turned = omega * duration + 0.5 * alpha * duration * duration
    s[0], s[1], s[2], s[3], s[6], s[7] = x, y, vx, vy, z, vz
    s[4] = phi0 + turned
    s[5] = psi0 + cage_ratio * turned
    return OK, n_total


@njit
def write_record_3d(s, omega, alpha, mass, damping, clearance, stiffness, groove_distance, lever, spring_stiffness,
                    fix_x, fix_y, fix_z, rot_a, rot_b, unbalance, ball_cos, ball_sin, loads, angles, row):
    """One row of RECORD_COLUMNS_3D for state ``s``, the forces at speed omega and acceleration alpha;
    ``loads`` and ``angles`` (one per ball) get each ball's load and contact angle."""
    cpsi, spsi = math.cos(s[5]), math.sin(s[5])
    cphi, sphi = math.cos(s[4]), math.sin(s[4])
    ua, ub = unbalance_force(unbalance, omega, alpha)
    fbx, fby, fbz, mx, my, n_loaded, max_load = bearing_force_3d(s[0], s[1], s[6], cpsi, spsi, clearance, stiffness,
                                                                 groove_distance, lever, ball_cos, ball_sin)
    ax, ay, az, _, _, _, _, _, _ = _acceleration_3d(s[0], s[1], s[6], s[2], s[3], s[7], cpsi, spsi, cphi, sphi,
                                                 1.0 / mass, damping, clearance, stiffness, groove_distance, lever,
                                                 spring_stiffness, fix_x, fix_y, fix_z, rot_a + ua, rot_b + ub,
                                                 ball_cos, ball_sin, ball_cos[:0], False)
    ball_loads_3d(s[0], s[1], s[6], cpsi, spsi, clearance, stiffness, groove_distance, ball_cos, ball_sin, loads,
                  angles)
    low, high = contact_angle_range(loads, angles)
    for j in range(6):
        row[j] = s[j]
    row[6] = fbx
    row[7] = fby
    row[8] = n_loaded
    row[9] = max_load
    row[10] = ax
    row[11] = ay
    row[12] = s[6]
    row[13] = s[7]
    row[14] = fbz
    row[15] = mx
    row[16] = my
    row[17] = low
    row[18] = high
    row[19] = az


@njit
def integrate_3d(s, n_records, steps_per_record, h, omega, cage_ratio, mass, damping, clearance, stiffness,
                 groove_distance, lever, spring_stiffness, fix_x, fix_y, fix_z, rot_a, rot_b, unbalance, ball_cos,
                 ball_sin, limit, loads, angles, record):
    """kernel.integrate for the state of eight: ``n_records`` intervals at constant speed and forces,
    a row of RECORD_COLUMNS_3D after each.  Returns (status, rows written)."""
    no_stats = loads[:0]
    for i in range(n_records):
        status, _ = advance_3d(s, steps_per_record, h, 0.0, omega, 0.0, cage_ratio, mass, damping, clearance,
                               stiffness, groove_distance, lever, spring_stiffness, fix_x, fix_y, fix_z, rot_a,
                               rot_b, unbalance, ball_cos, ball_sin, limit, no_stats, no_stats, 0.0)
        if status != OK:
            return status, i
        write_record_3d(s, omega, 0.0, mass, damping, clearance, stiffness, groove_distance, lever,
                        spring_stiffness, fix_x, fix_y, fix_z, rot_a, rot_b, unbalance, ball_cos, ball_sin, loads,
                        angles, record[i])
    return OK, n_records
