"""The largest Lyapunov exponent by Benettin's method: a reference and a
neighbour trajectory a distance d0 apart, advanced together, the neighbour
pulled back to d0 along the separation after every interval tau; the
exponent is the mean log growth per unit time.

``benettin`` takes any stepper (the rotor's, or a test system's with a known
exponent, e.g. Lorenz at 0.906 /s); ``rotor_lyapunov`` applies it to the
rotor on its bearing, with the distance measured in displacement and
velocity scaled by a frequency so that both count alike.
"""
from __future__ import annotations

import math

import numpy as np

from .model import Inputs, RotorBearingModel
from .parameters import RotorBearingParameters


def benettin(step, state0, d0: float, tau: float, n_intervals: int, n_transient: int = 0,
             scale=None, perturbed=None) -> float:
    """Largest Lyapunov exponent [1/time].

    ``step(state, duration)`` advances a state array in place; ``scale`` (per
    component, default 1) weights the distance; ``perturbed`` selects the
    components that are perturbed and measured (default all; e.g. not the
    rotor's angles, which both trajectories share).
    """
    state = np.array(state0, dtype=float)
    weights = np.ones_like(state) if scale is None else np.asarray(scale, float)
    mask = np.ones(state.size, bool) if perturbed is None else np.asarray(perturbed, bool)
    for _ in range(n_transient):
        step(state, tau)
    direction = np.where(mask, 1.0, 0.0) / weights
    direction *= d0 / np.linalg.norm((direction * weights)[mask])
    neighbour = state + direction
    total = 0.0
    for _ in range(n_intervals):
        step(state, tau)
        step(neighbour, tau)
        separation = (neighbour - state) * weights
        distance = float(np.linalg.norm(separation[mask]))
        if not (distance > 0.0 and math.isfinite(distance)):
            raise ArithmeticError("the neighbour trajectory collapsed onto the reference or diverged")
        total += math.log(distance / d0)
        neighbour[mask] = state[mask] + (separation[mask] * (d0 / distance)) / weights[mask]
    return total / (n_intervals * tau)


def rotor_lyapunov(params: RotorBearingParameters, inputs: Inputs | None = None, transient: float = 0.5,
                   measure: float = 1.0, tau: float = 1e-3, d0: float = 1e-12) -> float:
    """Largest Lyapunov exponent [1/s] of the rotor at constant speed.

    Distance: sqrt(dx^2 + dy^2 + (dvx/w)^2 + (dvy/w)^2), w = 2 pi f_vc, with
    d0 = 1e-12 m (1e-5 of the 0.1 µm vibration); renormalised every ``tau``.
    A settled periodic or quasi-periodic response has a negative exponent
    (about -c/2m when the damping dominates); chaos a positive one.
    """
    inputs = inputs if inputs is not None else Inputs(omega=params.omega)
    model = RotorBearingModel(params)
    w = max(2 * math.pi * model.f_vc(inputs.omega), 1.0)

    def step(state, duration):
        model.state = state
        model.advance(duration, inputs)

    n_transient = int(round(transient / tau))
    n_intervals = int(round(measure / tau))
    return benettin(step, model.state.copy(), d0, tau, n_intervals, n_transient,
                    scale=[1.0, 1.0, 1.0 / w, 1.0 / w, 1.0, 1.0], perturbed=[True, True, True, True, False, False])
