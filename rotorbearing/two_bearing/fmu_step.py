"""One communication step of the TwoBearingRotor FMU in one compiled call (as ``communication`` for
RotorBearing): the kernel's advance with each bearing's interval statistics, then the outputs at the
communication point and each bearing's interval outputs (``interval``, of its station), into one work
array.  The rotor's friction torque, power and energy are the two bearings' sums.
"""
from __future__ import annotations

import numpy as np

from .. import stepping
from .._jit import njit
from ..bearing import contact, interval_outputs as interval
from ..bearing.kinematics import ball_passage_frequency
from . import kernel

#: the rotor's outputs, then each bearing's (prefixed): its station's record columns, f_vc, the interval's
ROTOR_OUTPUTS = kernel.ROTOR_COLUMNS + ("friction_torque", "power_loss", "energy_loss", "friction_torque_step")
BEARING_OUTPUTS = kernel.BEARING_COLUMNS + ("f_vc",) + interval.OUTPUTS + interval.ENVELOPE_OUTPUTS
OUTPUTS = ROTOR_OUTPUTS + tuple(f"{b}.{n}" for b in kernel.BEARINGS for n in BEARING_OUTPUTS)
#: the outputs at the communication point (``write_state_outputs``'s; the others are the interval's)
STATE_OUTPUTS = kernel.ROTOR_COLUMNS + tuple(f"{b}.{n}" for b in kernel.BEARINGS for n in kernel.BEARING_COLUMNS + ("f_vc",))
#: where each bearing's outputs start in OUTPUTS, and where its interval's start within them
BEARING_AT = (len(ROTOR_OUTPUTS), len(ROTOR_OUTPUTS) + len(BEARING_OUTPUTS))
_INTERVAL_AT = len(kernel.BEARING_COLUMNS) + 1
_FRICTION_AT = _INTERVAL_AT + interval.OUTPUTS.index("friction_torque")
_RATIO_AT = _INTERVAL_AT + interval.ENVELOPE_AT + interval.ENVELOPE_OUTPUTS.index("minimum_load_ratio")
_ROTOR_FRICTION_AT = ROTOR_OUTPUTS.index("friction_torque")
_STEP_AT = _INTERVAL_AT + interval.OUTPUTS.index("friction_torque_step")
_ROTOR_STEP_AT = ROTOR_OUTPUTS.index("friction_torque_step")

#: the work array's layout: each bearing's statistics (contact.STATS_SIZE), each bearing's run totals
#: (interval.T_SIZE), each bearing's interval accumulator (interval.I_SIZE), OUTPUTS
W_STATS = (0, contact.STATS_SIZE)
W_TOTALS = (2 * contact.STATS_SIZE, 2 * contact.STATS_SIZE + interval.T_SIZE)
W_INTERVAL = (W_TOTALS[1] + interval.T_SIZE, W_TOTALS[1] + interval.T_SIZE + interval.I_SIZE)
W_OUTPUTS = W_INTERVAL[1] + interval.I_SIZE
W_SIZE = W_OUTPUTS + len(OUTPUTS)

_passage = njit(ball_passage_frequency)


def new_work() -> np.ndarray:
    return np.zeros(W_SIZE)


def outputs_of(work: np.ndarray) -> np.ndarray:
    return work[W_OUTPUTS:]


def totals_of(work: np.ndarray, i: int) -> np.ndarray:
    """Bearing i's run totals in ``work`` (a view)."""
    return work[W_TOTALS[i]:W_TOTALS[i] + interval.T_SIZE]


def interval_of(work: np.ndarray, i: int) -> np.ndarray:
    """Bearing i's interval accumulator in ``work`` (a view)."""
    return work[W_INTERVAL[i]:W_INTERVAL[i] + interval.I_SIZE]


@njit
def step(s, rotor, ba, bb, fault_a, fault_b, const_a, const_b, work, n_steps, h, h_last, duration, omega, alpha,
         fix_x, fix_y, rot_a, rot_b, mom_a, mom_b, viscosity_a, viscosity_b, continues):
    """Advance ``s`` over the communication step ``duration`` [s] and write OUTPUTS into ``work``
    (each bearing's interval outputs gathered over the steps that ``continue`` it: interval.write_interval);
    ``const_*``: each bearing's interval.BearingConstants array, ``viscosity_*`` [m^2/s] its oil's.
    Returns (status, steps done, bearing a's and b's minimum-load warning is due now); on a fault the
    outputs are left as they were."""
    stats_a = work[W_STATS[0]:W_STATS[0] + contact.STATS_SIZE]
    stats_b = work[W_STATS[1]:W_STATS[1] + contact.STATS_SIZE]
    out = work[W_OUTPUTS:]
    za, zb = ba[kernel.B_POSITION], bb[kernel.B_POSITION]
    refs = (s[0] + za * s[5], s[1] - za * s[4], s[0] + zb * s[5], s[1] - zb * s[4])
    contact.reset_stats(stats_a)
    contact.reset_stats(stats_b)
    status, done = kernel.advance(s, n_steps, h, h_last, omega, alpha, rotor, ba, bb, fault_a, fault_b, fix_x,
                                       fix_y, rot_a, rot_b, mom_a, mom_b, stats_a, stats_b)
    if status != stepping.OK:
        return status, done, False, False
    warn_a = _write_interval(work, 0, stats_a, refs[0], refs[1], omega, alpha, duration, viscosity_a, const_a, out,
                             continues)
    warn_b = _write_interval(work, 1, stats_b, refs[2], refs[3], omega, alpha, duration, viscosity_b, const_b, out,
                             continues)
    for k in range(3):    # friction torque, power, energy: the two bearings' sums
        out[_ROTOR_FRICTION_AT + k] = out[BEARING_AT[0] + _FRICTION_AT + k] + out[BEARING_AT[1] + _FRICTION_AT + k]
    out[_ROTOR_STEP_AT] = out[BEARING_AT[0] + _STEP_AT] + out[BEARING_AT[1] + _STEP_AT]
    write_state_outputs(s, rotor, ba, bb, fault_a, fault_b, out, omega + alpha * duration, alpha, fix_x, fix_y,
                        rot_a, rot_b, mom_a, mom_b)
    return status, done, warn_a, warn_b


@njit
def _write_interval(work, i, stats, x_ref, y_ref, omega, alpha, duration, viscosity, c, out, continues):
    """Bearing i's interval outputs; whether its minimum-load warning is due now."""
    totals = work[W_TOTALS[i]:W_TOTALS[i] + interval.T_SIZE]
    gathered = work[W_INTERVAL[i]:W_INTERVAL[i] + interval.I_SIZE]
    at = BEARING_AT[i] + _INTERVAL_AT
    interval.write_interval(stats, x_ref, y_ref, omega, alpha, duration, viscosity, c, totals, gathered, continues,
                            out, at)
    interval.write_envelope(stats, gathered, viscosity, c, totals, out, at + interval.ENVELOPE_AT)
    return interval.minimum_load_warning_due(out[BEARING_AT[i] + _RATIO_AT], gathered, totals, c)


@njit
def write_state_outputs(s, rotor, ba, bb, fault_a, fault_b, out, speed, alpha, fix_x, fix_y, rot_a, rot_b, mom_a,
                        mom_b):
    """The outputs at the communication point (the record's columns and each bearing's f_vc) into ``out``."""
    row = np.empty(len(kernel.RECORD_COLUMNS))
    kernel.write_record(s, speed, alpha, rotor, ba, bb, fault_a, fault_b, fix_x, fix_y, rot_a, rot_b, mom_a,
                             mom_b, row)
    n_rotor = len(kernel.ROTOR_COLUMNS)
    n_bearing = len(kernel.BEARING_COLUMNS)
    for j in range(n_rotor):
        out[j] = row[j]
    for i in range(2):
        b = ba if i == 0 else bb
        for j in range(n_bearing):
            out[BEARING_AT[i] + j] = row[n_rotor + i * n_bearing + j]
        out[BEARING_AT[i] + n_bearing] = _passage(speed, b[kernel.B_N_BALLS], b[kernel.B_CAGE_RATIO])
