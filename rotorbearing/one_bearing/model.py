"""The rotor–bearing model as a steppable object, and a recorded run.

``RotorBearingModel`` owns the state and advances it by any duration with
the inputs held constant (what an FMU's doStep needs); ``simulate`` records a
run at constant speed (what tests, sweeps and benchmarks need).  Both call
the same kernel.
"""
from __future__ import annotations

import math

import numpy as np

from .. import stepping
from ..bearing import contact
from ..bearing.faults import fault_array
from ..bearing.kinematics import cage_ratio, varying_compliance_frequency
from ..errors import ParameterError
from ..loads import Inputs
from ..stepping import DivergenceError, SteppedModel, record_counts
from . import fmu_step as communication, kernel
from .parameters import RotorBearingParameters


class RotorBearingModel(SteppedModel):
    """State and stepping of the rotor on its bearing."""

    def __init__(self, params: RotorBearingParameters | None = None):
        super().__init__()
        self.params = params if params is not None else RotorBearingParameters()
        p = self.params
        self._ball_cos, self._ball_sin = contact.ball_tables(p.n_balls)
        self._cage_ratio = cage_ratio(p.inner_race_radius, p.outer_race_radius)
        self.state = np.array([p.x_start, p.y_start, p.vx_start, p.vy_start, 0.0, 0.0])
        # the kernel's constant arguments, packed once (this is on every doStep's path)
        self._bearing = (p.rotor_mass, p.damping, p.radial_clearance, p.contact_stiffness)
        self._tables = (p.unbalance, self._ball_cos, self._ball_sin, p.displacement_limit)
        self._fault = fault_array(p)   # empty without a defect or waviness: the defect-free kernel path
        self.stats = contact.new_stats()   # the last advance's interval statistics (when collected)

    @property
    def clearance(self) -> float:
        """gamma [m] the contact uses: radial_clearance, or the operating clearance a step sets."""
        return self._bearing[2]

    def set_clearance(self, clearance: float) -> None:
        """Use the operating clearance ``clearance`` [m] from now on (negative: a preload)."""
        if clearance != self._bearing[2]:
            mass, damping, _, stiffness = self._bearing
            self._bearing = (mass, damping, clearance, stiffness)

    def _forces(self, inputs: Inputs):
        """Forces fixed in space and (external part) fixed in the rotor."""
        rot_a = inputs.F_rot * math.cos(inputs.F_rot_phase)
        rot_b = inputs.F_rot * math.sin(inputs.F_rot_phase)
        return self.params.radial_load + inputs.F_ext_x, inputs.F_ext_y, rot_a, rot_b

    def advance(self, duration: float, inputs: Inputs, collect: bool = False) -> None:
        """Advance by ``duration`` [s]; raise DivergenceError if the run leaves
        the physical range (the state then stays at the last good step).
        With ``collect`` the interval's statistics go to ``self.stats``."""
        n_steps, h_last = self.split(duration)
        if collect:
            contact.reset_stats(self.stats)
        p = self.params
        status, done = kernel.advance(self.state, n_steps, p.solver_step, h_last, inputs.omega, inputs.alpha,
                                      self._cage_ratio, *self._bearing, *self._forces(inputs), *self._tables,
                                      self.stats if collect else contact.NO_STATS, self._fault)
        self.count(status, done, n_steps, h_last)

    def advance_with_outputs(self, duration: float, omega: float, alpha: float, F_ext_x: float, F_ext_y: float,
                             F_rot: float, F_rot_phase: float, viscosity: float, packed, work) -> bool:
        """``advance`` with the inputs as numbers (those of ``Inputs``), and the FMU's outputs at its
        end and of the interval into ``work`` (see ``communication``: ``packed`` holds this model's
        constants), in one compiled call; the speed-dependent ones at the speed the step ends at,
        ``viscosity`` [m^2/s] the oil's.  Returns whether the minimum-load warning is due now."""
        n_steps, h_last = self.split(duration)
        status, done, warn = communication.step(self.state, self._fault, packed, work, n_steps, h_last, duration,
                                                omega, alpha, F_ext_x, F_ext_y, F_rot, F_rot_phase, self._bearing[2],
                                                viscosity)
        self.count(status, done, n_steps, h_last)
        return warn

    def outputs_at_state(self, inputs: Inputs, speed: float, packed, work) -> dict:
        """What ``advance_with_outputs`` writes of the state (communication.STATE_OUTPUTS and
        n_loaded_balls), at the current state, as a dict (and into ``work``)."""
        return communication.state_outputs(self.state, self._fault, packed, work, speed, inputs, self._bearing[2])

    def divergence_message(self, status: int, t_fail: float) -> str:
        p = self.params
        x, y = self.state[0], self.state[1]
        why = ("the state became non-finite" if status == stepping.NOT_FINITE else
               f"the displacement exceeded displacement_limit = {p.displacement_limit:.6g} m")
        return (f"the run diverged {t_fail:.9g} s after the start: {why} "
                f"(last good state x = {x:.6g} m, y = {y:.6g} m; operating clearance = "
                f"{self.clearance:.6g} m). A larger solver_step than the dynamics allow, or an "
                f"excessive load or unbalance, causes this.")

    def bearing_outputs(self):
        """(Fx, Fy, loaded balls, largest ball load) at the current state."""
        if self._fault.size == 0:
            x, y, cage = self.state[0], self.state[1], self.state[5]
            return contact.bearing_force(x, y, math.cos(cage), math.sin(cage), self._bearing[2], self._bearing[3],
                                        self._ball_cos, self._ball_sin)
        return self.state_outputs(Inputs())[:4]

    def state_outputs(self, inputs: Inputs, speed: float | None = None):
        """(Fx, Fy, loaded balls, largest ball load, ax, ay) at the current state: the
        bearing and the rotor's acceleration (what an accelerometer on it reads), with
        the forces of ``inputs`` at ``speed`` (default inputs.omega)."""
        speed = inputs.omega if speed is None else speed
        return kernel.state_outputs(self.state, speed, inputs.alpha, self._cage_ratio, *self._bearing,
                                    *self._forces(inputs), self.params.unbalance, self._ball_cos, self._ball_sin,
                                    self._fault)

    def f_vc(self, omega: float) -> float:
        p = self.params
        return varying_compliance_frequency(omega, p.n_balls, p.inner_race_radius, p.outer_race_radius)


def simulate(params: RotorBearingParameters | None = None, stop_time: float = 1.0,
             output_interval: float = 1e-4, inputs: Inputs | None = None, state0=None) -> np.ndarray:
    """Run at constant speed and forces; return a structured array with
    ``time`` then kernel.RECORD_COLUMNS, one row per output point, t = 0 first.

    ``inputs.omega`` defaults to ``params.omega``; ``state0`` (x, y, vx, vy,
    rotor angle, cage angle) continues from a state instead of the start values.
    """
    params = params if params is not None else RotorBearingParameters()
    if inputs is None:
        inputs = Inputs(omega=params.omega)
    model = RotorBearingModel(params)
    if state0 is not None:
        model.start_from(state0)
    steps_per_record, n_records = record_counts(stop_time, output_interval, params.solver_step)
    if inputs.alpha != 0.0:
        raise ParameterError("simulate runs at constant speed: inputs.alpha must be 0 "
                             "(step a RotorBearingModel for a varying speed)")
    record = np.empty((n_records + 1, len(kernel.RECORD_COLUMNS)))
    fix_x, fix_y, rot_a, rot_b = model._forces(inputs)
    kernel.write_record(model.state, inputs.omega, 0.0, model._cage_ratio, params.rotor_mass, params.damping,
                        params.radial_clearance, params.contact_stiffness, fix_x, fix_y, rot_a, rot_b,
                        params.unbalance, model._ball_cos, model._ball_sin, model._fault, record[0])
    status, rows = kernel.integrate(
        model.state, n_records, steps_per_record, params.solver_step, inputs.omega, model._cage_ratio,
        params.rotor_mass, params.damping, params.radial_clearance, params.contact_stiffness,
        fix_x, fix_y, rot_a, rot_b, params.unbalance, model._ball_cos, model._ball_sin,
        params.displacement_limit, model._fault, record[1:])
    if status != stepping.OK:
        raise DivergenceError(model.divergence_message(status, rows * output_interval))
    dtype = [("time", "f8")] + [(name, "f8") for name in kernel.RECORD_COLUMNS]
    result = np.empty(n_records + 1, dtype=dtype)
    result["time"] = np.arange(n_records + 1) * (steps_per_record * params.solver_step)
    for j, name in enumerate(kernel.RECORD_COLUMNS):
        result[name] = record[:, j]
    return result
