"""The e-compressor drive's mechanical side: inertia, PI speed control, load.

    J*domega/dt = T_motor - T_load(omega) - T_bearing*tanh(omega/1 rad/s)
    T_motor = clamp(Kp*e + Ki*integral(e), -T_max, T_max),  e = omega_ref - omega
    T_load  = T0*tanh(omega/1 rad/s) + k*omega*|omega|

The load is a scroll compressor's: a nearly constant torque from the gas
compression (T0, smoothed through zero speed so that a start from rest has
no discontinuity) plus a term growing with speed squared (gas flow, oil
churning).  T_bearing is the bearings' friction torque (a magnitude, the
RotorBearing FMU's friction_torque), opposing the rotation.  The PI controller has conditional-integration anti-windup: the
integral is frozen while the torque is saturated and the error would drive
it further.

Defaults describe a small EV air-conditioning compressor (about 1.2 kW at
5500 rpm): J = 1e-3 kg.m2 (motor rotor, shaft and orbiting scroll), T0 =
0.5 N.m, k = 5e-6 N.m.s2, a 10 N.m peak torque, and a speed loop tuned to a
critically damped 10 Hz (Kp = 2*zeta*wn*J, Ki = wn^2*J, wn = 2*pi*10/s).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .._jit import njit
from ..errors import ParameterError, check_int, check_real
from ..stepping import MAX_SOLVER_STEPS_PER_STEP, STEP_LIMIT_RANGE, checked_split
from ..units import RPM


def _meta(unit, doc):
    return {"unit": unit, "doc": doc}


@dataclass(frozen=True)
class MotorParameters:
    inertia: float = field(default=1.0e-3, metadata=_meta("kg.m2", "polar inertia of the rotating parts"))
    load_torque_constant: float = field(default=0.5, metadata=_meta("N.m", "load torque T0 (compression)"))
    load_torque_coefficient: float = field(
        default=5e-6, metadata=_meta("N.m.s2", "load torque k of the k*omega^2 term"))
    torque_limit: float = field(default=10.0, metadata=_meta("N.m", "peak motor torque"))
    speed_gain: float = field(default=0.125, metadata=_meta("N.m.s", "proportional gain Kp of the speed loop"))
    speed_integral_gain: float = field(
        default=4.0, metadata=_meta("N.m", "integral gain Ki of the speed loop (N.m per rad of error)"))
    speed_rpm: float = field(default=5500.0, metadata=_meta("rpm", "constant speed (when ramp_time = 0)"))
    speed_start_rpm: float = field(default=5500.0, metadata=_meta("rpm", "ramp: speed before ramp_start"))
    speed_end_rpm: float = field(default=5500.0, metadata=_meta("rpm", "ramp: speed after the ramp"))
    ramp_start: float = field(default=0.0, metadata=_meta("s", "ramp: time the ramp begins"))
    ramp_time: float = field(default=0.0, metadata=_meta("s", "ramp duration; 0 = constant speed_rpm"))
    use_speed_command: int = field(
        default=0, metadata=_meta("", "1: follow the speed_command input instead of the profile"))
    solver_step: float = field(default=1e-5, metadata=_meta("s", "fixed RK4 step"))
    max_solver_steps_per_step: int = field(
        default=MAX_SOLVER_STEPS_PER_STEP,
        metadata=_meta("", "a communication step of more solver steps than this is refused (a few seconds of "
                           "work at the default)"))

    def __post_init__(self):
        for name, (lo, lo_inc, hi, hi_inc) in MOTOR_RANGES.items():
            object.__setattr__(self, name, check_real(name, getattr(self, name), lo, lo_inc, hi, hi_inc,
                                                      self.__dataclass_fields__[name].metadata["unit"]))
        if self.use_speed_command not in (0, 1) or isinstance(self.use_speed_command, bool):
            raise ParameterError(f"use_speed_command = {self.use_speed_command!r} is not allowed: must be 0 or 1")
        name = "max_solver_steps_per_step"
        object.__setattr__(self, name, check_int(name, getattr(self, name), *STEP_LIMIT_RANGE))
        if 0.0 < self.speed_integral_gain < MIN_INTEGRAL_GAIN:
            raise ParameterError(
                f"speed_integral_gain = {self.speed_integral_gain!r} is not allowed: must be 0 or at least "
                f"{MIN_INTEGRAL_GAIN:g} [N.m] (the integral starts at the load torque over it)")
        # the speed loop's fastest pole, Kp/J, must be resolved by the fixed RK4 step
        # (RK4 is stable on the negative real axis up to 2.78)
        fast = self.speed_gain / self.inertia * self.solver_step
        if fast > 2.0:
            raise ParameterError(
                f"speed_gain = {self.speed_gain!r} is not allowed with inertia = {self.inertia!r} and solver_step = "
                f"{self.solver_step!r}: speed_gain/inertia*solver_step = {fast:.3g} must stay below 2 "
                f"(the speed loop would be unstable in RK4)")

    def as_array(self) -> np.ndarray:
        """The kernel's packed parameters (SI: speeds in rad/s)."""
        return np.array([self.inertia, self.load_torque_constant, self.load_torque_coefficient,
                         self.torque_limit, self.speed_gain, self.speed_integral_gain, self.speed_rpm * RPM,
                         self.speed_start_rpm * RPM, self.speed_end_rpm * RPM, self.ramp_start,
                         self.ramp_time])


MOTOR_RANGES = {
    "inertia": (1e-9, True, 10.0, True),          # above 0: the acceleration is torque/inertia
    "load_torque_constant": (0.0, True, 1e3, True),      # the compressor absorbs power
    "load_torque_coefficient": (0.0, True, 1.0, True),
    "torque_limit": (0.0, False, 1e4, True),
    "speed_gain": (0.0, True, 1e3, True),
    "speed_integral_gain": (0.0, True, 1e5, True),
    "speed_rpm": (-1e6, True, 1e6, True),
    "speed_start_rpm": (-1e6, True, 1e6, True),
    "speed_end_rpm": (-1e6, True, 1e6, True),
    "ramp_start": (0.0, True, 1e6, True),
    "ramp_time": (0.0, True, 1e6, True),
    "solver_step": (1e-9, True, 1e-2, True),      # as the rotor's: a step count that stays countable
}

# indices into MotorParameters.as_array()
J, T0, K_LOAD, T_MAX, KP, KI, SPEED, SPEED_START, SPEED_END, RAMP_START, RAMP_TIME = range(11)
#: speed below which the constant load torque fades out (tanh), rad/s
OMEGA_SMOOTH = 1.0
#: a speed beyond this [rad/s] (about 10 million rpm) stops the run as diverged
DIVERGED_SPEED = 1e6
#: the smallest speed_integral_gain above 0 [N.m]: the integral starts at the load torque over it
MIN_INTEGRAL_GAIN = 1e-6


@njit
def speed_reference(t, mp):
    """The profile's speed [rad/s] at time t."""
    if mp[RAMP_TIME] <= 0.0:
        return mp[SPEED]
    if t <= mp[RAMP_START]:
        return mp[SPEED_START]
    if t >= mp[RAMP_START] + mp[RAMP_TIME]:
        return mp[SPEED_END]
    return mp[SPEED_START] + (mp[SPEED_END] - mp[SPEED_START]) * (t - mp[RAMP_START]) / mp[RAMP_TIME]


@njit
def load_torque(omega, mp):
    return mp[T0] * math.tanh(omega / OMEGA_SMOOTH) + mp[K_LOAD] * omega * abs(omega)


@njit
def drive(t, omega, integral, mp, use_command, command, bearing_torque):
    """(domega/dt, d integral/dt, motor torque) of the drive at time t."""
    reference = command if use_command else speed_reference(t, mp)
    error = reference - omega
    demand = mp[KP] * error + mp[KI] * integral
    torque = min(max(demand, -mp[T_MAX]), mp[T_MAX])
    saturated = (demand > mp[T_MAX] and error > 0.0) or (demand < -mp[T_MAX] and error < 0.0)
    d_integral = 0.0 if saturated else error
    resisting = load_torque(omega, mp) + bearing_torque * math.tanh(omega / OMEGA_SMOOTH)
    return (torque - resisting) / mp[J], d_integral, torque


@njit
def motor_advance(s, t0, n_steps, h, h_last, mp, use_command, command, bearing_torque):
    """RK4 of the drive state s = (omega, rotor angle, integral) in place."""
    omega, phi, integral = s[0], s[1], s[2]
    n_total = n_steps + (1 if h_last > 0.0 else 0)
    for k in range(n_total):
        step = h if k < n_steps else h_last
        t = t0 + k * h
        hh = 0.5 * step
        a1, i1, _ = drive(t, omega, integral, mp, use_command, command, bearing_torque)
        w2 = omega + hh * a1
        a2, i2, _ = drive(t + hh, w2, integral + hh * i1, mp, use_command, command, bearing_torque)
        w3 = omega + hh * a2
        a3, i3, _ = drive(t + hh, w3, integral + hh * i2, mp, use_command, command, bearing_torque)
        w4 = omega + step * a3
        a4, i4, _ = drive(t + step, w4, integral + step * i3, mp, use_command, command, bearing_torque)
        sixth = step / 6.0
        phi += sixth * (omega + 2.0 * (w2 + w3) + w4)
        integral += sixth * (i1 + 2.0 * (i2 + i3) + i4)
        omega += sixth * (a1 + 2.0 * (a2 + a3) + a4)
    s[0], s[1], s[2] = omega, phi, integral


@njit
def motor_outputs(t, s, mp, use_command, command, bearing_torque):
    """(omega, rotor angle, alpha, motor torque, load torque) of state s at time t."""
    alpha, _, torque = drive(t, s[0], s[2], mp, use_command, command, bearing_torque)
    return s[0], s[1], alpha, torque, load_torque(s[0], mp)


class MotorLoadModel:
    """State and stepping of the drive; time is tracked by the caller."""

    def __init__(self, params: MotorParameters | None = None, start_time: float = 0.0, command: float = 0.0):
        self.params = params if params is not None else MotorParameters()
        self._mp = self.params.as_array()
        omega0 = command if self.params.use_speed_command else float(speed_reference(start_time, self._mp))
        # start in equilibrium: the integral already supplies the load torque
        ki = self.params.speed_integral_gain
        integral0 = float(load_torque(omega0, self._mp)) / ki if ki > 0.0 else 0.0
        self.state = np.array([omega0, 0.0, integral0])
        self._use_command = bool(self.params.use_speed_command)
        self._splits = {}

    def advance(self, t0: float, duration: float, command: float = 0.0, bearing_torque: float = 0.0) -> None:
        split = self._splits.get(duration)
        if split is None:
            p = self.params
            split = self._splits[duration] = checked_split(duration, p.solver_step, p.max_solver_steps_per_step)
        motor_advance(self.state, t0, split[0], self.params.solver_step, split[1], self._mp,
                      self._use_command, command, bearing_torque)
        omega, phi, integral = self.state.tolist()
        if not (math.isfinite(omega) and math.isfinite(phi) and math.isfinite(integral)) or abs(omega) > DIVERGED_SPEED:
            raise ArithmeticError(
                f"the drive diverged (speed {omega!r} rad/s): the speed loop or the load is too stiff for "
                f"solver_step = {self.params.solver_step!r} s (see speed_gain, speed_integral_gain, inertia, "
                f"load_torque_coefficient)")

    def outputs(self, t: float, command: float = 0.0, bearing_torque: float = 0.0):
        """(omega, rotor angle, alpha, motor torque, load torque) at time t."""
        return motor_outputs(t, self.state, self._mp, self._use_command, command, bearing_torque)
