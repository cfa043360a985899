"""Monolithic reference of the coupled system: drive, unbalance and rotor on
its bearing integrated together as one ODE by RK4 at one fixed step.

It shares the physics (``contact.bearing_force``, ``kernel._acceleration``,
``loads.unbalance_force``, ``motor.drive``) with the FMUs but none of the
coupling: no communication step, no held inputs.  The co-simulation is
verified against it.
"""
from __future__ import annotations

import math

import numpy as np

from .. import loads
from .._jit import njit
from ..bearing import contact, friction as friction_model   # as a name apart: ``friction`` is an argument below
from ..bearing.kinematics import cage_ratio
from ..bearing.ratings import ratings_used
from ..drive.motor import MotorLoadModel, MotorParameters, drive
from ..drive.unbalance import UnbalanceParameters
from ..errors import ParameterError
from ..one_bearing import kernel
from ..one_bearing.parameters import RotorBearingParameters
from ..stepping import DivergenceError, split_duration

#: columns of ``simulate_coupled``'s result after ``time``
COLUMNS = ("x", "y", "vx", "vy", "rotor_angle", "cage_angle", "omega", "alpha", "torque",
           "bearing_force_x", "bearing_force_y", "friction_torque")


@njit
def _friction(omega, fbx, fby, fc):
    """The bearing's friction torque [N.m] at this instant (friction.py's model);
    fc = (viscosity, pitch diameter, f0, load coefficient, on)."""
    if fc[4] == 0.0:
        return 0.0
    fr = math.sqrt(fbx * fbx + fby * fby)
    return friction_model.viscous_torque(omega, fc[0], fc[1], fc[2]) + fc[3] * fr * math.sqrt(fr)


@njit
def _derivatives(t, s, mp, ratio, inv_mass, damping, clearance, stiffness, load, unbalance, phase,
                 ball_cos, ball_sin, fc, out):
    omega = s[6]
    fbx, fby, _, _ = contact.bearing_force(s[0], s[1], math.cos(s[5]), math.sin(s[5]), clearance, stiffness,
                                          ball_cos, ball_sin)
    alpha, d_integral, _ = drive(t, omega, s[7], mp, False, 0.0, _friction(omega, fbx, fby, fc))
    along, ahead = loads.unbalance_force(unbalance, omega, alpha)
    rot_a = along * math.cos(phase) - ahead * math.sin(phase)
    rot_b = along * math.sin(phase) + ahead * math.cos(phase)
    ax, ay = kernel._acceleration(s[0], s[1], s[2], s[3], math.cos(s[5]), math.sin(s[5]), math.cos(s[4]),
                                  math.sin(s[4]), inv_mass, damping, clearance, stiffness, load, 0.0,
                                  rot_a, rot_b, ball_cos, ball_sin)
    out[0], out[1], out[2], out[3] = s[2], s[3], ax, ay
    out[4], out[5], out[6], out[7] = omega, ratio * omega, alpha, d_integral


@njit
def _integrate(s, t0, h, n_records, steps_per_record, mp, ratio, inv_mass, damping, clearance, stiffness,
               load, unbalance, phase, ball_cos, ball_sin, limit, fc, record):
    k1 = np.empty(8)
    k2 = np.empty(8)
    k3 = np.empty(8)
    k4 = np.empty(8)
    tmp = np.empty(8)
    n = 0
    for i in range(n_records):
        for _ in range(steps_per_record):
            t = t0 + n * h
            _derivatives(t, s, mp, ratio, inv_mass, damping, clearance, stiffness, load, unbalance, phase,
                         ball_cos, ball_sin, fc, k1)
            for j in range(8):
                tmp[j] = s[j] + 0.5 * h * k1[j]
            _derivatives(t + 0.5 * h, tmp, mp, ratio, inv_mass, damping, clearance, stiffness, load,
                         unbalance, phase, ball_cos, ball_sin, fc, k2)
            for j in range(8):
                tmp[j] = s[j] + 0.5 * h * k2[j]
            _derivatives(t + 0.5 * h, tmp, mp, ratio, inv_mass, damping, clearance, stiffness, load,
                         unbalance, phase, ball_cos, ball_sin, fc, k3)
            for j in range(8):
                tmp[j] = s[j] + h * k3[j]
            _derivatives(t + h, tmp, mp, ratio, inv_mass, damping, clearance, stiffness, load, unbalance,
                         phase, ball_cos, ball_sin, fc, k4)
            for j in range(8):
                s[j] += h / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j])
            n += 1
            if not (abs(s[0]) < limit and abs(s[1]) < limit):
                return i
        t = t0 + n * h
        fbx, fby, _, _ = contact.bearing_force(s[0], s[1], math.cos(s[5]), math.sin(s[5]), clearance,
                                              stiffness, ball_cos, ball_sin)
        friction_torque = _friction(s[6], fbx, fby, fc)
        alpha, _, torque = drive(t, s[6], s[7], mp, False, 0.0, friction_torque)
        row = record[i]
        for j in range(6):
            row[j] = s[j]
        row[6], row[7], row[8], row[9], row[10], row[11] = s[6], alpha, torque, fbx, fby, friction_torque
    return n_records


def simulate_coupled(bearing: RotorBearingParameters | None = None, motor: MotorParameters | None = None,
                     unbalance: UnbalanceParameters | None = None, stop_time: float = 0.5,
                     output_interval: float = 1e-4, start_time: float = 0.0, friction: bool = True) -> np.ndarray:
    """The coupled system as one ODE; a structured array, ``time`` then COLUMNS.
    With ``friction`` the bearing's friction torque loads the drive (as the
    built-in system's RotorBearing.friction_torque -> MotorLoad.bearing_torque).

    The bearing's own ``unbalance`` must be 0: here the unbalance comes from
    ``unbalance`` (as in the coupled FMU system).  The step is the bearing's
    ``solver_step``.
    """
    bearing = bearing if bearing is not None else RotorBearingParameters()
    motor = motor if motor is not None else MotorParameters()
    unbalance = unbalance if unbalance is not None else UnbalanceParameters()
    if bearing.unbalance != 0.0:
        raise ParameterError("bearing.unbalance must be 0 here: the unbalance comes from `unbalance`")
    if motor.use_speed_command:
        raise ParameterError("use_speed_command must be 0: the reference follows the motor's profile")
    h = bearing.solver_step
    steps_per_record, rest = split_duration(output_interval, h)
    n_records = int(round(stop_time / output_interval))
    if rest or steps_per_record < 1 or n_records < 1:
        raise ParameterError(f"output_interval = {output_interval!r} and stop_time = {stop_time!r} must be "
                             f"positive whole multiples of solver_step = {h!r} [s]")
    mp = motor.as_array()
    omega0, _, integral0 = MotorLoadModel(motor, start_time).state     # starts in equilibrium, as the FMU
    s = np.array([bearing.x_start, bearing.y_start, bearing.vx_start, bearing.vy_start, 0.0, 0.0,
                  omega0, integral0])
    ball_cos, ball_sin = contact.ball_tables(bearing.n_balls)
    record = np.empty((n_records + 1, len(COLUMNS)))
    dm = bearing.inner_race_radius + bearing.outer_race_radius
    fc = np.array([bearing.lubricant_viscosity, dm, bearing.viscous_friction_factor,
                   friction_model.load_torque_coefficient(dm, ratings_used(bearing)[1]), float(friction)])
    fbx, fby, _, _ = contact.bearing_force(s[0], s[1], 1.0, 0.0, bearing.radial_clearance,
                                          bearing.contact_stiffness, ball_cos, ball_sin)
    # the FMUs start with no friction known yet: the first interval's mean arrives one step later
    alpha0, _, torque0 = drive(start_time, omega0, integral0, mp, False, 0.0, 0.0)
    record[0] = [*s[:6], omega0, alpha0, torque0, fbx, fby, _friction(omega0, fbx, fby, fc)]
    done = _integrate(s, start_time, h, n_records, steps_per_record, mp,
                      cage_ratio(bearing.inner_race_radius, bearing.outer_race_radius), 1.0 / bearing.rotor_mass,
                      bearing.damping, bearing.radial_clearance, bearing.contact_stiffness, bearing.radial_load,
                      unbalance.effective_unbalance, unbalance.phase, ball_cos, ball_sin,
                      bearing.displacement_limit, fc, record[1:])
    if done != n_records:
        raise DivergenceError(f"the coupled reference diverged near t = {start_time + done * output_interval:.6g} s")
    result = np.empty(n_records + 1, dtype=[("time", "f8")] + [(c, "f8") for c in COLUMNS])
    result["time"] = start_time + np.arange(n_records + 1) * (steps_per_record * h)
    for j, name in enumerate(COLUMNS):
        result[name] = record[:, j]
    return result
