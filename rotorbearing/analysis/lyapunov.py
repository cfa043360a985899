"""The largest Lyapunov exponent by Benettin's method: a reference and a
neighbour trajectory a distance d0 apart, advanced together, the neighbour
pulled back to d0 along the separation after every interval tau; the
exponent is the mean log growth per unit time.

``benettin`` takes any stepper (the rotor's, or a test system's with a known
exponent, e.g. Lorenz at 0.906 /s); ``rotor_lyapunov`` applies it to the
rotor on its bearing, with the distance measured in displacement and
velocity scaled by a frequency so that both count alike.  Given the recorded
run of the same rotor, it takes that run as the reference trajectory and
integrates only the neighbour (``_neighbour_on_run``, compiled).
"""
from __future__ import annotations

import math

import numpy as np

from .. import stepping
from .._jit import njit
from ..bearing import contact
from ..errors import ParameterError
from ..loads import Inputs
from ..one_bearing import kernel
from ..one_bearing.model import RotorBearingModel
from ..one_bearing.parameters import RotorBearingParameters
from ..stepping import DivergenceError, split_duration

#: ``_neighbour_on_run``'s status when the neighbour collapsed onto the reference or diverged
COLLAPSED = -1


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
    neighbour = state + _offset(weights, mask, d0)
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


def _offset(weights, mask, d0):
    """The neighbour's first offset: d0 (in the weighted distance) along every perturbed component."""
    direction = np.where(mask, 1.0, 0.0) / weights
    direction *= d0 / np.linalg.norm((direction * weights)[mask])
    return direction


def rotor_lyapunov(params: RotorBearingParameters, inputs: Inputs | None = None, transient: float = 0.5,
                   measure: float = 1.0, tau: float = 1e-3, d0: float = 1e-12, reference=None,
                   reference_step: float | None = None) -> float:
    """Largest Lyapunov exponent [1/s] of the rotor at constant speed.

    Distance: sqrt(dx^2 + dy^2 + (dvx/w)^2 + (dvy/w)^2), w = 2 pi f_vc, with
    d0 = 1e-12 m (1e-5 of the 0.1 µm vibration); renormalised every ``tau``.
    A settled periodic or quasi-periodic response has a negative exponent
    (about -c/2m when the damping dominates); chaos a positive one.

    ``reference`` (rows of x, y, vx, vy, rotor angle, cage angle, one every
    ``reference_step`` s from the start values: a recorded run of these
    parameters and inputs) is taken as the reference trajectory instead of
    integrating it again; the neighbour then steps as that run did, record by
    record.  The exponent is the same to the rounding of the angles, which
    differ between stepping by records and by ``tau``: about 1e-8 of it for
    regular motion, the finite-time estimate's own scatter for chaos.
    """
    inputs = inputs if inputs is not None else Inputs(omega=params.omega)
    model = RotorBearingModel(params)
    w = max(2 * math.pi * model.f_vc(inputs.omega), 1.0)
    n_transient = int(round(transient / tau))
    n_intervals = int(round(measure / tau))
    scale, perturbed = [1.0, 1.0, 1.0 / w, 1.0 / w, 1.0, 1.0], [True, True, True, True, False, False]
    if reference is not None:
        return _on_run(model, inputs, np.asarray(reference, float), reference_step, tau, d0, n_transient,
                       n_intervals, np.asarray(scale), np.asarray(perturbed))

    def step(state, duration):
        model.state = state
        model.advance(duration, inputs)

    return benettin(step, model.state.copy(), d0, tau, n_intervals, n_transient, scale=scale, perturbed=perturbed)


def two_bearing_lyapunov(params, inputs=None, transient: float = 0.5, measure: float = 1.0, tau: float = 1e-3,
                         d0: float = 1e-12) -> float:
    """Largest Lyapunov exponent [1/s] of the rigid rotor on two bearings at constant speed
    (``rotorbearing.two_bearing.model``; ``params`` its TwoBearingRotorParameters, ``inputs`` its
    TwoBearingInputs), by ``benettin``.

    Distance as ``rotor_lyapunov``'s, the tilts counted as the displacements they give at half the
    bearing spacing L: sqrt(dx^2 + dy^2 + (L dtilt_x)^2 + (L dtilt_y)^2 + the same of the rates over w),
    w = 2 pi f_vc of the faster-passing bearing; the angles are shared, not perturbed."""
    from ..two_bearing.model import TwoBearingInputs, TwoBearingRotorModel
    inputs = inputs if inputs is not None else TwoBearingInputs()
    model = TwoBearingRotorModel(params)
    w = max(2 * math.pi * max(model.f_vc(0, inputs.omega), model.f_vc(1, inputs.omega)), 1.0)
    lever = 0.5 * params.spacing
    scale = [1.0, 1.0, 1.0 / w, 1.0 / w, lever, lever, lever / w, lever / w, 1.0, 1.0, 1.0]
    perturbed = [True] * 8 + [False] * 3

    def step(state, duration):
        model.state = state
        model.advance(duration, inputs)

    return benettin(step, model.state.copy(), d0, tau, int(round(measure / tau)), int(round(transient / tau)),
                    scale=scale, perturbed=perturbed)


def run_states(run, prefix: str = "") -> tuple[np.ndarray, float]:
    """(states, step) of a recorded run (``rotorbearing.simulate``'s columns, under ``prefix``): the
    ``reference`` and ``reference_step`` of ``rotor_lyapunov``."""
    names = kernel.RECORD_COLUMNS[:kernel.STATE_SIZE]
    return np.column_stack([run[prefix + name] for name in names]), float(run["time"][1] - run["time"][0])


def _kernel_arguments(model: RotorBearingModel, inputs: Inputs) -> tuple:
    """``kernel.advance``'s arguments after (state, steps, h, h_last, omega, alpha), as the model steps."""
    return (model._cage_ratio, *model._bearing, *model._forces(inputs), *model._tables)


def _on_run(model, inputs, states, step, tau, d0, n_transient, n_intervals, weights, mask) -> float:
    """Benettin's exponent with the run ``states`` (every ``step`` s) as the reference trajectory."""
    p = model.params
    if inputs.alpha != 0.0:
        raise ParameterError(f"inputs.alpha = {inputs.alpha!r} is not allowed with a reference: must be 0 (the "
                             f"recorded run is at constant speed)")
    if states.ndim != 2 or states.shape[1] != kernel.STATE_SIZE or len(states) < 2 \
            or not np.all(np.isfinite(states)):
        raise ParameterError(f"reference must be rows of {kernel.STATE_SIZE} finite numbers (x, y, vx, vy, rotor "
                             f"angle, cage angle), at least 2; got shape {states.shape}")
    steps, rest = split_duration(step, p.solver_step) if step is not None and step > 0.0 else (0, 1.0)
    per_interval = int(round(tau / step)) if steps else 0
    if rest != 0.0 or steps < 1 or per_interval < 1 or not math.isclose(per_interval * step, tau, rel_tol=1e-9):
        raise ParameterError(f"reference_step = {step!r} is not allowed: must be a whole multiple of solver_step = "
                             f"{p.solver_step!r} s and divide tau = {tau!r} s")
    first = n_transient * per_interval
    if first + n_intervals * per_interval > len(states) - 1:
        raise ParameterError(f"reference covers {(len(states) - 1) * step:.6g} s; the exponent needs transient + "
                             f"measure = {(n_transient + n_intervals) * tau:.6g} s")
    args = _kernel_arguments(model, inputs)
    # the run's start, and a record where the measure starts and where it ends, stepped again
    same = np.array_equal(states[0], model.state)
    for row in (first, first + n_intervals * per_interval - 1):
        check = states[row].copy()
        kernel.advance(check, steps, p.solver_step, 0.0, inputs.omega, 0.0, *args, contact.NO_STATS, model._fault)
        same = same and np.array_equal(check, states[row + 1])
    if not same:
        raise ParameterError("reference is not a run of these parameters and inputs from their start values "
                             "(its rows differ from the kernel's)")
    states = np.ascontiguousarray(states)
    neighbour = states[first] + _offset(weights, mask, d0)
    status, done, total = _neighbour_on_run(states, neighbour, first, per_interval, n_intervals, steps,
                                            p.solver_step, inputs.omega, *args, model._fault, weights, d0)
    if status == COLLAPSED:
        raise ArithmeticError("the neighbour trajectory collapsed onto the reference or diverged")
    if status != stepping.OK:
        model.state[:] = neighbour           # its last good state
        raise DivergenceError("the neighbour trajectory: " + model.divergence_message(
            status, (first + (done + 1) * per_interval) * step))
    return total / (n_intervals * tau)


@njit
def _neighbour_on_run(states, neighbour, first, per_interval, n_intervals, steps, h, omega, cage_ratio, mass,
                      damping, clearance, stiffness, fix_x, fix_y, rot_a, rot_b, unbalance, ball_cos, ball_sin,
                      limit, fault, weights, d0):
    """``benettin``'s loop against the recorded reference ``states`` (row ``first`` the start): the
    neighbour advanced ``per_interval`` records of ``steps`` RK4 steps (as ``kernel.integrate``
    records), then measured and pulled back to d0 in x, y, vx, vy; it shares the reference's
    angles.  Returns (status, intervals done, sum of the log growths)."""
    no_stats = np.empty(0)
    total = 0.0
    for i in range(n_intervals):
        for _ in range(per_interval):
            status, _ = kernel.advance(neighbour, steps, h, 0.0, omega, 0.0, cage_ratio, mass, damping, clearance,
                                       stiffness, fix_x, fix_y, rot_a, rot_b, unbalance, ball_cos, ball_sin, limit,
                                       no_stats, fault)
            if status != stepping.OK:
                return status, i, total
        ref = states[first + (i + 1) * per_interval]
        square = 0.0
        for j in range(4):
            separation = (neighbour[j] - ref[j]) * weights[j]
            square += separation * separation
        distance = math.sqrt(square)
        if not (distance > 0.0 and distance < math.inf):
            return COLLAPSED, i, total
        total += math.log(distance / d0)
        for j in range(4):
            neighbour[j] = ref[j] + ((neighbour[j] - ref[j]) * weights[j] * (d0 / distance)) / weights[j]
        neighbour[4], neighbour[5] = ref[4], ref[5]
    return stepping.OK, n_intervals, total
