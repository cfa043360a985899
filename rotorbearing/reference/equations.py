"""Independent, deliberately plain transcriptions of the equations for
scipy's integrators: ball angles straight from the paper's eq. (10), no
cage-frame rotation, no precomputed tables, nothing compiled.  The kernel is
checked against them (tests), and they are the baseline a Python user would
write (benchmarks).  scipy is imported here only."""
import numpy as np
from scipy.integrate import solve_ivp

from ..one_bearing.parameters import RotorBearingParameters
from ..bearing.ratings import ratings_used


def paper_rhs(t, s, p: RotorBearingParameters, omega: float):
    x, y, vx, vy = s
    omega_cage = omega * p.inner_race_radius / (p.inner_race_radius + p.outer_race_radius)
    j = np.arange(1, p.n_balls + 1)
    theta = 2 * np.pi / p.n_balls * (j - 1) + omega_cage * t
    delta = x * np.cos(theta) + y * np.sin(theta) - p.radial_clearance
    load = p.contact_stiffness * np.where(delta > 0, delta, 0.0) ** 1.5
    fx, fy = np.sum(load * np.cos(theta)), np.sum(load * np.sin(theta))
    fu = p.unbalance * omega ** 2
    ax = (p.radial_load + fu * np.cos(omega * t) - p.damping * vx - fx) / p.rotor_mass
    ay = (fu * np.sin(omega * t) - p.damping * vy - fy) / p.rotor_mass
    return [vx, vy, ax, ay]


def solve(p: RotorBearingParameters, t_eval, omega=None, method="DOP853", rtol=1e-11):
    """x, y, vx, vy at ``t_eval`` by scipy's ``method`` at ``rtol``."""
    omega = p.omega if omega is None else omega
    s0 = [p.x_start, p.y_start, p.vx_start, p.vy_start]
    sol = solve_ivp(paper_rhs, (0.0, t_eval[-1]), s0, method=method, t_eval=t_eval,
                    args=(p, omega), rtol=rtol, atol=[1e-20, 1e-20, 1e-17, 1e-17])
    if not sol.success:
        raise ArithmeticError(f"{method} failed: {sol.message}")
    return sol.y


def dop853(p: RotorBearingParameters, t_eval, omega=None, rtol=1e-11):
    return solve(p, t_eval, omega, "DOP853", rtol)


def palmgren_torque(omega, radial_load, p: RotorBearingParameters):
    """Palmgren's bearing friction [N.m], in the catalogue's units (N.mm, cSt, rpm, mm)."""
    nu_n = p.lubricant_viscosity * 1e6 * abs(omega) / (2 * np.pi / 60)
    dm = (p.inner_race_radius + p.outer_race_radius) * 1e3
    m0 = p.viscous_friction_factor * dm ** 3 * (1e-7 * nu_n ** (2 / 3) if nu_n >= 2000 else 160e-7)
    c0 = ratings_used(p)[1]      # the one the FMU uses (the ratings are checked against ISO 76 on their own)
    m1 = 0.0007 * np.sqrt(radial_load / c0) * radial_load * dm
    return (m0 + m1) * 1e-3


def coupled_rhs(t, s, p: RotorBearingParameters, motor, unbalance, friction=True):
    """Drive + unbalance + rotor, transcribed independently of the package:
    state x, y, vx, vy, rotor angle, speed, PI integral.  With ``friction`` the
    bearing's friction torque loads the drive."""
    x, y, vx, vy, phi, omega, integral = s
    rpm = 2 * np.pi / 60
    if motor.ramp_time > 0:
        frac = np.clip((t - motor.ramp_start) / motor.ramp_time, 0.0, 1.0)
        ref = (motor.speed_start_rpm + frac * (motor.speed_end_rpm - motor.speed_start_rpm)) * rpm
    else:
        ref = motor.speed_rpm * rpm
    e = ref - omega
    demand = motor.speed_gain * e + motor.speed_integral_gain * integral
    torque = np.clip(demand, -motor.torque_limit, motor.torque_limit)
    frozen = (demand > motor.torque_limit and e > 0) or (demand < -motor.torque_limit and e < 0)
    load = motor.load_torque_constant * np.tanh(omega) + motor.load_torque_coefficient * omega * abs(omega)
    cage = phi * p.inner_race_radius / (p.inner_race_radius + p.outer_race_radius)
    theta_j = 2 * np.pi / p.n_balls * np.arange(p.n_balls) + cage
    delta = x * np.cos(theta_j) + y * np.sin(theta_j) - p.radial_clearance
    ball = p.contact_stiffness * np.where(delta > 0, delta, 0.0) ** 1.5
    fbx, fby = np.sum(ball * np.cos(theta_j)), np.sum(ball * np.sin(theta_j))
    if friction:
        load += palmgren_torque(omega, np.hypot(fbx, fby), p) * np.tanh(omega)
    alpha = (torque - load) / motor.inertia
    # point mass at theta = phi + phase: the rotor feels -U * d2/dt2 (cos, sin)(theta)
    theta = phi + unbalance.phase
    u = unbalance.effective_unbalance
    fux = u * (omega ** 2 * np.cos(theta) + alpha * np.sin(theta))
    fuy = u * (omega ** 2 * np.sin(theta) - alpha * np.cos(theta))
    ax = (p.radial_load + fux - p.damping * vx - fbx) / p.rotor_mass
    ay = (fuy - p.damping * vy - fby) / p.rotor_mass
    return [vx, vy, ax, ay, omega, alpha, 0.0 if frozen else e]
