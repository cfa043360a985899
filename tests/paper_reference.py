"""An independent, deliberately plain transcription of the paper's equations
(8)-(11) for scipy's integrators: ball angles straight from eq. (10), no
cage-frame rotation, no precomputed tables.  Test use only."""
import numpy as np
from scipy.integrate import solve_ivp

from rotorbearing import RotorBearingParameters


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


def dop853(p: RotorBearingParameters, t_eval, omega=None, rtol=1e-11):
    omega = p.omega if omega is None else omega
    s0 = [p.x_start, p.y_start, p.vx_start, p.vy_start]
    sol = solve_ivp(paper_rhs, (0.0, t_eval[-1]), s0, method="DOP853", t_eval=t_eval,
                    args=(p, omega), rtol=rtol, atol=[1e-20, 1e-20, 1e-17, 1e-17])
    assert sol.success, sol.message
    return sol.y
