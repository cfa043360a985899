"""One communication step of the RotorBearing FMU in one compiled call.

The kernel's ``advance`` with the interval statistics, then the outputs at
the communication point (the state, the bearing, the rotor's acceleration,
f_vc) and those of the interval (``interval``), all into one array the FMU
adapter hands to its host.  Python calls numba once per doStep, and a call
costs about 0.1 us per array argument and 0.03 us per number: the constants
go in one packed array (``pack``), the statistics, the run's totals and the
outputs in one work array (``new_work``).
"""
from __future__ import annotations

import math

import numpy as np

from .. import stepping
from .._jit import njit
from ..bearing import contact, contact_3d, interval_outputs as interval
from ..bearing.kinematics import ball_passage_frequency, cage_ratio
from ..bearing.limits import MAX_BALLS
from . import kernel, kernel_3d, kernel_quasi_static

#: the outputs at the communication point (a kernel record, then f_vc), then the interval's, then the
#: axial motion's and the three-dimensional contact's at the communication point (0 with contact_model 0)
STATE_OUTPUTS = kernel.RECORD_COLUMNS + ("f_vc",)
AXIAL_OUTPUTS = kernel_3d.AXIAL_COLUMNS
OUTPUTS = STATE_OUTPUTS + interval.OUTPUTS + interval.ENVELOPE_OUTPUTS + AXIAL_OUTPUTS
_INTERVAL_AT = len(STATE_OUTPUTS)
_AXIAL_AT = len(OUTPUTS) - len(AXIAL_OUTPUTS)
_AXIAL_FORCE_AT = _AXIAL_AT + AXIAL_OUTPUTS.index("bearing_force_z")
#: ``step``'s warnings, added
WARN_MINIMUM_LOAD, WARN_AXIAL_LOAD = 1, 2
_RECORD_SIZE = len(kernel.RECORD_COLUMNS)

#: ``pack``'s layout: the model's constants, the bearing's (interval.C_*), the ball tables (cos, sin), the
#: life's weights (contact_3d.life_weights)
(P_SOLVER_STEP, P_CAGE_RATIO, P_MASS, P_DAMPING, P_STIFFNESS, P_RADIAL_LOAD, P_UNBALANCE, P_LIMIT,
 P_N_BALLS, P_CONTACT_MODEL, P_GROOVE_DISTANCE, P_LEVER, P_SPRING_STIFFNESS, P_AXIAL_FORCE, P_FIDELITY) = range(15)
P_BEARING = 15
P_BALLS = P_BEARING + interval.C_SIZE

#: the work array's layout: kernel statistics, the run's totals (interval.T_*), the interval accumulator
#: (interval.I_*), OUTPUTS
W_TOTALS = contact.STATS_SIZE
W_INTERVAL = W_TOTALS + interval.T_SIZE
W_OUTPUTS = W_INTERVAL + interval.I_SIZE
#: and after them room for the three-dimensional outputs' row and each ball's load and angle: no
#: allocation per doStep
W_SCRATCH = W_OUTPUTS + len(OUTPUTS)
W_SIZE = W_SCRATCH + len(kernel_3d.RECORD_COLUMNS_3D) + 2 * MAX_BALLS

_passage = njit(ball_passage_frequency)


def pack(p, constants: interval.BearingConstants, axial: tuple) -> np.ndarray:
    """The constants of parameters ``p``, the bearing's ``constants`` and the three-dimensional
    contact's ``axial`` ones (model.axial_constants) as ``step`` takes them."""
    ball_cos, ball_sin = contact.ball_tables(p.n_balls)
    model = (p.solver_step, cage_ratio(p.inner_race_radius, p.outer_race_radius), p.rotor_mass, p.damping,
             p.contact_stiffness, p.radial_load, p.unbalance, p.displacement_limit, float(p.n_balls),
             float(p.contact_model), *axial, p.axial_load + p.axial_preload, float(p.fidelity))
    weights = contact_3d.life_weights(p.ball_diameter / constants.pitch_diameter)
    return np.concatenate((np.array(model), constants.as_array(), ball_cos, ball_sin, weights))


def new_work() -> np.ndarray:
    return np.zeros(W_SIZE)


def totals_of(work: np.ndarray) -> np.ndarray:
    """The run's totals in ``work`` (a view: the compiled step updates them in place)."""
    return work[W_TOTALS:W_INTERVAL]


def interval_of(work: np.ndarray) -> np.ndarray:
    """The interval accumulator in ``work`` (a view)."""
    return work[W_INTERVAL:W_OUTPUTS]


def outputs_of(work: np.ndarray) -> np.ndarray:
    """OUTPUTS in ``work`` (a view)."""
    return work[W_OUTPUTS:W_SCRATCH]


@njit
def step(s, fault, packed, work, n_steps, h_last, duration, omega, alpha, f_ext_x, f_ext_y, f_rot, f_rot_phase,
         f_ext_z, clearance, viscosity, continues):
    """Advance ``s`` over the communication step ``duration`` [s] (n_steps solver steps, then
    h_last; see kernel.advance) and write OUTPUTS into ``work``; the interval's outputs hold
    when it had no solver step, and cover the steps before it back to the last that did not
    ``continue`` its interval (interval.write_interval).  Returns (status, steps done, the warnings due now: WARN_MINIMUM_LOAD
    and WARN_AXIAL_LOAD added); on a fault the outputs are left as they were."""
    n = int(packed[P_N_BALLS])
    ball_cos = packed[P_BALLS:P_BALLS + n]
    ball_sin = packed[P_BALLS + n:P_BALLS + 2 * n]
    c = packed[P_BEARING:P_BALLS]
    stats = work[:W_TOTALS]
    totals = work[W_TOTALS:W_INTERVAL]
    gathered = work[W_INTERVAL:W_OUTPUTS]
    out = work[W_OUTPUTS:W_SCRATCH]
    x_ref, y_ref = s[0], s[1]
    fix_x = packed[P_RADIAL_LOAD] + f_ext_x
    rot_a = f_rot * math.cos(f_rot_phase)
    rot_b = f_rot * math.sin(f_rot_phase)
    contact.reset_stats(stats)
    if packed[P_FIDELITY] == 1.0:
        status = kernel_quasi_static.quasi_static_advance(s, duration, omega, alpha, packed[P_CAGE_RATIO], clearance,
                                                          packed[P_STIFFNESS], fix_x, f_ext_y, rot_a, rot_b,
                                                          packed[P_UNBALANCE], ball_cos, ball_sin, packed[P_LIMIT],
                                                          stats)
        # the step is taken whole or not at all: as many solver steps as its dynamic run would count
        done = (n_steps + (1 if h_last > 0.0 else 0)) if status == stepping.OK else 0
    elif packed[P_CONTACT_MODEL] == 1.0:
        status, done = kernel_3d.advance_3d(s, n_steps, packed[P_SOLVER_STEP], h_last, omega, alpha,
                                            packed[P_CAGE_RATIO], packed[P_MASS], packed[P_DAMPING], clearance,
                                            packed[P_STIFFNESS], packed[P_GROOVE_DISTANCE], packed[P_LEVER],
                                            packed[P_SPRING_STIFFNESS], fix_x, f_ext_y,
                                            packed[P_AXIAL_FORCE] + f_ext_z, rot_a, rot_b, packed[P_UNBALANCE],
                                            ball_cos, ball_sin, packed[P_LIMIT], stats,
                                            packed[P_BALLS + 2 * n:P_BALLS + 2 * n + contact_3d.W_SIZE],
                                            c[interval.C_AXIAL_FACTOR])
    else:
        status, done = kernel.advance(s, n_steps, packed[P_SOLVER_STEP], h_last, omega, alpha,
                                      packed[P_CAGE_RATIO], packed[P_MASS], packed[P_DAMPING], clearance,
                                      packed[P_STIFFNESS], fix_x, f_ext_y, rot_a, rot_b, packed[P_UNBALANCE],
                                      ball_cos, ball_sin, packed[P_LIMIT], stats, fault)
    if status != stepping.OK:
        return status, done, 0
    interval.write_interval(stats, x_ref, y_ref, omega, alpha, duration, viscosity, c, totals, gathered, continues,
                            out, _INTERVAL_AT)
    interval.write_envelope(stats, gathered, viscosity, c, totals, out, _INTERVAL_AT + interval.ENVELOPE_AT)
    write_state_outputs(s, fault, packed, out, work[W_SCRATCH:], omega + alpha * duration, alpha, f_ext_x, f_ext_y,
                        f_rot, f_rot_phase, f_ext_z, clearance)
    warn = WARN_MINIMUM_LOAD if interval.minimum_load_warning_due(out[_INTERVAL_AT + interval.ENVELOPE_AT + 5],
                                                                  gathered, totals, c) else 0
    if packed[P_CONTACT_MODEL] == 1.0 and interval.axial_load_warning_due(out[_AXIAL_FORCE_AT], gathered, totals, c):
        warn += WARN_AXIAL_LOAD
    return status, done, warn


@njit
def write_state_outputs(s, fault, packed, out, scratch, speed, alpha, f_ext_x, f_ext_y, f_rot, f_rot_phase, f_ext_z,
                        clearance):
    """STATE_OUTPUTS and AXIAL_OUTPUTS at state ``s``, the forces of the inputs at ``speed``, into ``out``
    (``scratch``: work room, W_SCRATCH on)."""
    n = int(packed[P_N_BALLS])
    if packed[P_CONTACT_MODEL] == 1.0:
        size = len(kernel_3d.RECORD_COLUMNS_3D)
        row = scratch[:size]
        kernel_3d.write_record_3d(s, speed, alpha, packed[P_MASS], packed[P_DAMPING], clearance, packed[P_STIFFNESS],
                                  packed[P_GROOVE_DISTANCE], packed[P_LEVER], packed[P_SPRING_STIFFNESS],
                                  packed[P_RADIAL_LOAD] + f_ext_x, f_ext_y, packed[P_AXIAL_FORCE] + f_ext_z,
                                  f_rot * math.cos(f_rot_phase), f_rot * math.sin(f_rot_phase), packed[P_UNBALANCE],
                                  packed[P_BALLS:P_BALLS + n], packed[P_BALLS + n:P_BALLS + 2 * n],
                                  scratch[size:size + n], scratch[size + n:size + 2 * n], row)
        out[:_RECORD_SIZE] = row[:_RECORD_SIZE]
        out[_AXIAL_AT:] = row[_RECORD_SIZE:]
        out[_INTERVAL_AT - 1] = _passage(speed, packed[P_N_BALLS], packed[P_CAGE_RATIO])
        return
    kernel.write_record(s, speed, alpha, packed[P_CAGE_RATIO], packed[P_MASS], packed[P_DAMPING], clearance,
                        packed[P_STIFFNESS], packed[P_RADIAL_LOAD] + f_ext_x, f_ext_y, f_rot * math.cos(f_rot_phase),
                        f_rot * math.sin(f_rot_phase), packed[P_UNBALANCE], packed[P_BALLS:P_BALLS + n],
                        packed[P_BALLS + n:P_BALLS + 2 * n], fault, out)
    out[_INTERVAL_AT - 1] = _passage(speed, packed[P_N_BALLS], packed[P_CAGE_RATIO])


def state_outputs(s, fault, packed, work, speed, inputs, clearance) -> dict:
    """STATE_OUTPUTS at state ``s``, the forces of ``inputs`` (model.Inputs) at ``speed``, into
    ``work`` and as a dict (n_loaded_balls an int), for the adapter's use outside the steps."""
    out = outputs_of(work)
    write_state_outputs(s, fault, packed, out, work[W_SCRATCH:], speed, inputs.alpha, inputs.F_ext_x, inputs.F_ext_y,
                        inputs.F_rot, inputs.F_rot_phase, inputs.F_ext_z, clearance)
    values = dict(zip(STATE_OUTPUTS, out[:_INTERVAL_AT].tolist()))
    values.update(zip(AXIAL_OUTPUTS, out[_AXIAL_AT:].tolist()))
    values["n_loaded_balls"] = int(values["n_loaded_balls"])
    return values
