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
from ..bearing import contact, interval_outputs as interval
from ..bearing.kinematics import ball_passage_frequency, cage_ratio
from . import kernel

#: the outputs at the communication point (a kernel record, then f_vc), then the interval's
STATE_OUTPUTS = kernel.RECORD_COLUMNS + ("f_vc",)
OUTPUTS = STATE_OUTPUTS + interval.OUTPUTS + interval.ENVELOPE_OUTPUTS
_INTERVAL_AT = len(STATE_OUTPUTS)

#: ``pack``'s layout: the model's constants, the bearing's (interval.C_*), the ball tables (cos, sin)
(P_SOLVER_STEP, P_CAGE_RATIO, P_MASS, P_DAMPING, P_STIFFNESS, P_RADIAL_LOAD, P_UNBALANCE, P_LIMIT,
 P_N_BALLS) = range(9)
P_BEARING = 9
P_BALLS = P_BEARING + interval.C_SIZE

#: the work array's layout: kernel statistics, the run's totals (interval.T_*), OUTPUTS
W_TOTALS = contact.STATS_SIZE
W_OUTPUTS = W_TOTALS + interval.T_SIZE
W_SIZE = W_OUTPUTS + len(OUTPUTS)

_passage = njit(ball_passage_frequency)


def pack(p, constants: interval.BearingConstants) -> np.ndarray:
    """The constants of parameters ``p`` and the bearing's ``constants`` as ``step`` takes them."""
    ball_cos, ball_sin = contact.ball_tables(p.n_balls)
    model = (p.solver_step, cage_ratio(p.inner_race_radius, p.outer_race_radius), p.rotor_mass, p.damping,
             p.contact_stiffness, p.radial_load, p.unbalance, p.displacement_limit, float(p.n_balls))
    return np.concatenate((np.array(model), constants.as_array(), ball_cos, ball_sin))


def new_work() -> np.ndarray:
    return np.zeros(W_SIZE)


def totals_of(work: np.ndarray) -> np.ndarray:
    """The run's totals in ``work`` (a view: the compiled step updates them in place)."""
    return work[W_TOTALS:W_OUTPUTS]


def outputs_of(work: np.ndarray) -> np.ndarray:
    """OUTPUTS in ``work`` (a view)."""
    return work[W_OUTPUTS:]


@njit
def step(s, fault, packed, work, n_steps, h_last, duration, omega, alpha, f_ext_x, f_ext_y, f_rot, f_rot_phase,
         clearance, viscosity):
    """Advance ``s`` over the communication step ``duration`` [s] (n_steps solver steps, then
    h_last; see kernel.advance) and write OUTPUTS into ``work``; the interval's outputs hold
    when it had no solver step.  Returns (status, steps done, the minimum-load warning is due
    now); on a fault the outputs are left as they were."""
    n = int(packed[P_N_BALLS])
    ball_cos = packed[P_BALLS:P_BALLS + n]
    ball_sin = packed[P_BALLS + n:P_BALLS + 2 * n]
    c = packed[P_BEARING:P_BALLS]
    stats = work[:W_TOTALS]
    totals = work[W_TOTALS:W_OUTPUTS]
    out = work[W_OUTPUTS:]
    x_ref, y_ref = s[0], s[1]
    fix_x = packed[P_RADIAL_LOAD] + f_ext_x
    rot_a = f_rot * math.cos(f_rot_phase)
    rot_b = f_rot * math.sin(f_rot_phase)
    contact.reset_stats(stats)
    status, done = kernel.advance(s, n_steps, packed[P_SOLVER_STEP], h_last, omega, alpha, packed[P_CAGE_RATIO],
                                  packed[P_MASS], packed[P_DAMPING], clearance, packed[P_STIFFNESS], fix_x, f_ext_y,
                                  rot_a, rot_b, packed[P_UNBALANCE], ball_cos, ball_sin, packed[P_LIMIT], stats,
                                  fault)
    if status != stepping.OK:
        return status, done, False
    interval.write_interval(stats, x_ref, y_ref, omega, alpha, duration, viscosity, c, totals, out, _INTERVAL_AT)
    interval.write_envelope(stats, omega, alpha, duration, viscosity, c, totals, out,
                            _INTERVAL_AT + interval.ENVELOPE_AT)
    write_state_outputs(s, fault, packed, out, omega + alpha * duration, alpha, f_ext_x, f_ext_y, f_rot,
                        f_rot_phase, clearance)
    ratio = out[_INTERVAL_AT + interval.ENVELOPE_AT + 5]
    warn = ratio < 1.0 and totals[interval.T_WARNED_MINIMUM_LOAD] == 0.0
    if warn:
        totals[interval.T_WARNED_MINIMUM_LOAD] = 1.0
    return status, done, warn


@njit
def write_state_outputs(s, fault, packed, out, speed, alpha, f_ext_x, f_ext_y, f_rot, f_rot_phase, clearance):
    """STATE_OUTPUTS at state ``s``, the forces of the inputs at ``speed``, into ``out``."""
    n = int(packed[P_N_BALLS])
    kernel.write_record(s, speed, alpha, packed[P_CAGE_RATIO], packed[P_MASS], packed[P_DAMPING], clearance,
                        packed[P_STIFFNESS], packed[P_RADIAL_LOAD] + f_ext_x, f_ext_y, f_rot * math.cos(f_rot_phase),
                        f_rot * math.sin(f_rot_phase), packed[P_UNBALANCE], packed[P_BALLS:P_BALLS + n],
                        packed[P_BALLS + n:P_BALLS + 2 * n], fault, out)
    out[_INTERVAL_AT - 1] = _passage(speed, packed[P_N_BALLS], packed[P_CAGE_RATIO])


def state_outputs(s, fault, packed, work, speed, inputs, clearance) -> dict:
    """STATE_OUTPUTS at state ``s``, the forces of ``inputs`` (model.Inputs) at ``speed``, into
    ``work`` and as a dict (n_loaded_balls an int), for the adapter's use outside the steps."""
    out = outputs_of(work)
    write_state_outputs(s, fault, packed, out, speed, inputs.alpha, inputs.F_ext_x, inputs.F_ext_y, inputs.F_rot,
                        inputs.F_rot_phase, clearance)
    values = dict(zip(STATE_OUTPUTS, out[:_INTERVAL_AT].tolist()))
    values["n_loaded_balls"] = int(values["n_loaded_balls"])
    return values
