"""The rotor on two bearings as a steppable object, and a recorded run (see kernel.py's kernel).

``TwoBearingRotorModel`` owns the state and advances it by any duration with the inputs held (an
FMU's doStep); ``simulate`` records a run at constant speed (tests, sweeps, studies).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import stepping
from ..bearing import contact
from ..bearing.faults import fault_array
from ..bearing.kinematics import cage_ratio, varying_compliance_frequency
from ..errors import ParameterError
from ..loads import Inputs
from ..bearing.parameters import BallBearingParameters
from ..stepping import DivergenceError, SteppedModel, record_counts
from . import fmu_step, kernel
from .parameters import BEARINGS, TwoBearingRotorParameters, default_omega


@dataclass
class TwoBearingInputs(Inputs):
    """RotorBearing's inputs (F_ext_* act at load_position, F_rot at unbalance_position) and a moment
    fixed in the rotor (a couple unbalance's), held constant over a step."""
    omega: float = default_omega()   # rad/s: the FMU's start value (RotorBearing's default by another rounding)
    M_rot: float = 0.0        # N.m
    M_rot_phase: float = 0.0  # rad, relative to the rotor angle


def rotor_array(p: TwoBearingRotorParameters) -> np.ndarray:
    """The rotor's constants as the kernel takes them (kernel.R_*)."""
    values = (p.rotor_mass, p.transverse_inertia, p.polar_inertia, p.load_position, p.unbalance_position,
              p.static_unbalance, p.couple_unbalance, math.cos(p.couple_unbalance_phase),
              math.sin(p.couple_unbalance_phase), p.displacement_limit)
    assert len(values) == kernel.R_SIZE
    return np.array(values, dtype=np.float64)


def bearing_array(b: BallBearingParameters, position: float) -> np.ndarray:
    """A bearing's constants at axial ``position`` [m] as the kernel takes them (kernel.B_*)."""
    ball_cos, ball_sin = contact.ball_tables(b.n_balls)
    values = (position, b.damping, b.radial_clearance, b.contact_stiffness,
              cage_ratio(b.inner_race_radius, b.outer_race_radius), float(b.n_balls))
    assert len(values) == kernel.B_BALLS
    return np.concatenate((np.array(values), ball_cos, ball_sin))


def start_state(p: TwoBearingRotorParameters) -> np.ndarray:
    return np.array([p.x_start, p.y_start, p.vx_start, p.vy_start, p.tilt_x_start, p.tilt_y_start,
                     p.tilt_rate_x_start, p.tilt_rate_y_start, 0.0, 0.0, 0.0])


def external_loads(p: TwoBearingRotorParameters, inputs: TwoBearingInputs):
    """(fix_x, fix_y, rot_a, rot_b, mom_a, mom_b): the kernel's load arguments of ``inputs``."""
    return loads_of(p.radial_load, inputs.F_ext_x, inputs.F_ext_y, inputs.F_rot, inputs.F_rot_phase, inputs.M_rot,
                    inputs.M_rot_phase)


def loads_of(radial_load, F_ext_x, F_ext_y, F_rot, F_rot_phase, M_rot, M_rot_phase):
    """``external_loads`` of the inputs as numbers (an FMU's doStep: no object a step)."""
    return (radial_load + F_ext_x, F_ext_y, F_rot * math.cos(F_rot_phase), F_rot * math.sin(F_rot_phase),
            M_rot * math.cos(M_rot_phase), M_rot * math.sin(M_rot_phase))


class TwoBearingRotorModel(SteppedModel):
    """State and stepping of the rotor on its two bearings."""

    def __init__(self, params: TwoBearingRotorParameters | None = None):
        super().__init__()
        self.params = p = params if params is not None else TwoBearingRotorParameters()
        self.rotor = rotor_array(p)
        self.bearings = (bearing_array(p.bearing_a, p.bearing_a_position),
                         bearing_array(p.bearing_b, p.bearing_b_position))
        self.faults = (fault_array(p.bearing_a), fault_array(p.bearing_b))
        self.state = start_state(p)
        self.stats = (contact.new_stats(), contact.new_stats())

    def bearing_params(self, i: int) -> BallBearingParameters:
        return getattr(self.params, BEARINGS[i])

    def clearance(self, i: int) -> float:
        """Bearing i's clearance [m] the contact uses: its radial_clearance, or the operating one set."""
        return float(self.bearings[i][kernel.B_CLEARANCE])

    def set_clearance(self, i: int, clearance: float) -> None:
        """Bearing i uses the operating clearance ``clearance`` [m] from now on (negative: a preload)."""
        self.bearings[i][kernel.B_CLEARANCE] = clearance

    def advance(self, duration: float, inputs: TwoBearingInputs, collect: bool = False) -> None:
        """Advance by ``duration`` [s]; DivergenceError if the run leaves the physical range (the state
        then stays at the last good step).  With ``collect`` each bearing's interval statistics go to
        ``self.stats``."""
        n_steps, h_last = self.split(duration)
        if collect:
            for stats in self.stats:
                contact.reset_stats(stats)
        stats = self.stats if collect else (contact.NO_STATS, contact.NO_STATS)
        status, done = kernel.advance(self.state, n_steps, self.params.solver_step, h_last, inputs.omega,
                                           inputs.alpha, self.rotor, *self.bearings, *self.faults,
                                           *external_loads(self.params, inputs), *stats)
        self.count(status, done, n_steps, h_last)

    def advance_with_outputs(self, duration: float, inputs: tuple, constants: tuple, viscosities: tuple,
                             work, continues: bool = False) -> tuple[bool, bool]:
        """``advance`` with the inputs as numbers (TwoBearingInputs' in its order), and the FMU's outputs
        at its end and of the interval into ``work`` (see ``fmu_step``: ``constants`` are each bearing's
        interval.BearingConstants array, ``viscosities`` [m^2/s] its oil's), in one compiled call; the
        interval outputs gather this step with those before it when it ``continues`` their interval.
        Returns whether bearing a's and b's minimum-load warnings are due now."""
        n_steps, h_last = self.split(duration)
        p = self.params
        status, done, warn_a, warn_b = fmu_step.step(
            self.state, self.rotor, *self.bearings, *self.faults, *constants, work, n_steps, p.solver_step, h_last,
            duration, inputs[0], inputs[1], *loads_of(p.radial_load, *inputs[2:]), *viscosities, continues)
        self.count(status, done, n_steps, h_last)
        return warn_a, warn_b

    def outputs_at_state(self, inputs: tuple, speed: float, work) -> None:
        """What ``advance_with_outputs`` writes of the state (fmu_step.STATE_OUTPUTS), at the current state
        and ``speed`` [rad/s], into ``work``."""
        omega, alpha, *forces = inputs
        fmu_step.write_state_outputs(self.state, self.rotor, *self.bearings, *self.faults, fmu_step.outputs_of(work),
                                     speed, alpha, *loads_of(self.params.radial_load, *forces))

    def divergence_message(self, status: int, t_fail: float) -> str:
        p = self.params
        s = self.state
        why = ("the state became non-finite" if status == stepping.NOT_FINITE else
               f"a displacement (of the centre or a bearing station) exceeded displacement_limit = "
               f"{p.displacement_limit:.6g} m")
        return (f"the run diverged {t_fail:.9g} s after the start: {why} (last good state x = {s[0]:.6g} m, "
                f"y = {s[1]:.6g} m, tilt_x = {s[4]:.6g} rad, tilt_y = {s[5]:.6g} rad; operating clearances "
                f"{self.clearance(0):.6g} m and {self.clearance(1):.6g} m). A larger solver_step than the dynamics "
                f"allow, or an excessive load or unbalance, causes this.")

    def record(self, inputs: TwoBearingInputs, speed: float | None = None) -> dict:
        """RECORD_COLUMNS at the current state, the loads of ``inputs`` at ``speed`` (default inputs.omega)."""
        row = np.empty(len(kernel.RECORD_COLUMNS))
        kernel.write_record(self.state, inputs.omega if speed is None else speed, inputs.alpha, self.rotor,
                                 *self.bearings, *self.faults, *external_loads(self.params, inputs), row)
        return dict(zip(kernel.RECORD_COLUMNS, row.tolist()))

    def f_vc(self, i: int, omega: float) -> float:
        b = self.bearing_params(i)
        return varying_compliance_frequency(omega, b.n_balls, b.inner_race_radius, b.outer_race_radius)


def simulate(params: TwoBearingRotorParameters | None = None, stop_time: float = 1.0,
             output_interval: float = 1e-4, inputs: TwoBearingInputs | None = None, state0=None) -> np.ndarray:
    """Run at constant speed and loads; a structured array with ``time`` then kernel.RECORD_COLUMNS,
    one row per output point, t = 0 first.  ``state0`` (kernel.STATE_NAMES) continues from a state."""
    params = params if params is not None else TwoBearingRotorParameters()
    inputs = inputs if inputs is not None else TwoBearingInputs()
    if inputs.alpha != 0.0:
        raise ParameterError("simulate runs at constant speed: inputs.alpha must be 0 (step a "
                             "TwoBearingRotorModel for a varying speed)")
    model = TwoBearingRotorModel(params)
    if state0 is not None:
        model.start_from(state0)
    steps_per_record, n_records = record_counts(stop_time, output_interval, params.solver_step)
    loads = external_loads(params, inputs)
    record = np.empty((n_records + 1, len(kernel.RECORD_COLUMNS)))
    kernel.write_record(model.state, inputs.omega, 0.0, model.rotor, *model.bearings, *model.faults, *loads,
                             record[0])
    status, rows = kernel.integrate(model.state, n_records, steps_per_record, params.solver_step, inputs.omega,
                                         model.rotor, *model.bearings, *model.faults, *loads, record[1:])
    if status != stepping.OK:
        raise DivergenceError(model.divergence_message(status, rows * output_interval))
    result = np.empty(n_records + 1, dtype=[("time", "f8")] + [(n, "f8") for n in kernel.RECORD_COLUMNS])
    result["time"] = np.arange(n_records + 1) * (steps_per_record * params.solver_step)
    for j, name in enumerate(kernel.RECORD_COLUMNS):
        result[name] = record[:, j]
    return result
