"""The rotor–bearing model as a steppable object, and a recorded run.

``RotorBearingModel`` owns the state and advances it by any duration with
the inputs held constant (what an FMU's doStep needs); ``simulate`` records a
run at constant speed (what tests, sweeps and benchmarks need).  Both call
the same kernel.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import stepping
from ..bearing import contact, contact_3d, ratings
from ..bearing.faults import fault_array
from ..bearing.interval_outputs import axial_factor
from ..bearing.kinematics import cage_ratio, varying_compliance_frequency
from ..bearing.quasi_static import BearingGeometry
from ..errors import ParameterError
from ..loads import Inputs
from ..stepping import DivergenceError, SteppedModel, record_counts
from . import fmu_step as communication, kernel, kernel_3d
from .parameters import RotorBearingParameters


@dataclass
class RotorBearingInputs(Inputs):
    """Inputs, with the axial force the three-dimensional contact takes (contact_model 1)."""
    F_ext_z: float = 0.0      # N, fixed in space, along +z


def axial_constants(p: RotorBearingParameters) -> tuple[float, float, float]:
    """(A [m], R_i [m], the wave spring's stiffness [N/m]) of the three-dimensional contact: the
    grooves' curvature centres' distance and the tilt's lever (quasi_static.BearingGeometry's)."""
    g = BearingGeometry.of(p)
    return g.groove_distance, g.centre_radius, p.preload_spring_stiffness


class RotorBearingModel(SteppedModel):
    """State and stepping of the rotor on its bearing."""

    def __init__(self, params: RotorBearingParameters | None = None):
        super().__init__()
        self.params = params if params is not None else RotorBearingParameters()
        p = self.params
        self._ball_cos, self._ball_sin = contact.ball_tables(p.n_balls)
        self._cage_ratio = cage_ratio(p.inner_race_radius, p.outer_race_radius)
        self.three_dimensional = p.contact_model == 1
        start = [p.x_start, p.y_start, p.vx_start, p.vy_start, 0.0, 0.0]
        self.state = np.array(start + [p.z_start, p.vz_start] if self.three_dimensional else start)
        self._axial = axial_constants(p) if self.three_dimensional else (0.0, 0.0, 0.0)
        # the lives': the capacities' weights at a contact angle, f_0/C_0 of ISO 281's P
        self._life_weights = contact_3d.life_weights(p.ball_diameter / (p.inner_race_radius + p.outer_race_radius))
        self._axial_factor = axial_factor(ratings.ratings_used(p)[1], p.n_balls, p.ball_diameter)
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

    def axial_force(self, inputs: Inputs) -> float:
        """The axial force fixed in space [N]: the axial load, the external one, the spring's preload."""
        p = self.params
        return p.axial_load + p.axial_preload + getattr(inputs, "F_ext_z", 0.0)

    def advance(self, duration: float, inputs: Inputs, collect: bool = False) -> None:
        """Advance by ``duration`` [s]; raise DivergenceError if the run leaves
        the physical range (the state then stays at the last good step).
        With ``collect`` the interval's statistics go to ``self.stats``."""
        n_steps, h_last = self.split(duration)
        if collect:
            contact.reset_stats(self.stats)
        p = self.params
        stats = self.stats if collect else contact.NO_STATS
        if self.three_dimensional:
            fix_x, fix_y, rot_a, rot_b = self._forces(inputs)
            status, done = kernel_3d.advance_3d(self.state, n_steps, p.solver_step, h_last, inputs.omega,
                                                inputs.alpha, self._cage_ratio, *self._bearing, *self._axial, fix_x,
                                                fix_y, self.axial_force(inputs), rot_a, rot_b, p.unbalance,
                                                self._ball_cos, self._ball_sin, p.displacement_limit, stats,
                                                self._life_weights, self._axial_factor)
        else:
            status, done = kernel.advance(self.state, n_steps, p.solver_step, h_last, inputs.omega, inputs.alpha,
                                          self._cage_ratio, *self._bearing, *self._forces(inputs), *self._tables,
                                          stats, self._fault)
        self.count(status, done, n_steps, h_last)

    def advance_with_outputs(self, duration: float, omega: float, alpha: float, F_ext_x: float, F_ext_y: float,
                             F_rot: float, F_rot_phase: float, F_ext_z: float, viscosity: float, packed,
                             work, continues: bool = False) -> int:
        """``advance`` with the inputs as numbers (those of ``Inputs``), and the FMU's outputs at its
        end and of the interval into ``work`` (see ``communication``: ``packed`` holds this model's
        constants), in one compiled call; the speed-dependent ones at the speed the step ends at,
        ``viscosity`` [m^2/s] the oil's; the interval outputs gather this step with those before it when it
        ``continues`` their interval.  Returns the warnings due now (communication.WARN_*, added)."""
        n_steps, h_last = self.split(duration)
        status, done, warn = communication.step(self.state, self._fault, packed, work, n_steps, h_last, duration,
                                                omega, alpha, F_ext_x, F_ext_y, F_rot, F_rot_phase, F_ext_z,
                                                self._bearing[2], viscosity, continues)
        self.count(status, done, n_steps, h_last)
        return warn

    def outputs_at_state(self, inputs: Inputs, speed: float, packed, work) -> dict:
        """What ``advance_with_outputs`` writes of the state (communication.STATE_OUTPUTS and
        n_loaded_balls), at the current state, as a dict (and into ``work``)."""
        return communication.state_outputs(self.state, self._fault, packed, work, speed, inputs, self._bearing[2])

    def divergence_message(self, status: int, t_fail: float) -> str:
        p = self.params
        x, y = self.state[0], self.state[1]
        if status == stepping.NO_EQUILIBRIUM:
            return (f"the bearing's quasi-static equilibrium was not found in the step from {t_fail:.9g} s after the "
                    f"start (fidelity = 1; last state x = {x:.6g} m, y = {y:.6g} m; operating clearance = "
                    f"{self.clearance:.6g} m): set fidelity = 0 to run the balls' dynamics")
        why = ("the state became non-finite" if status == stepping.NOT_FINITE else
               f"the displacement exceeded displacement_limit = {p.displacement_limit:.6g} m")
        axial = f", z = {self.state[6]:.6g} m" if self.three_dimensional else ""
        return (f"the run diverged {t_fail:.9g} s after the start: {why} "
                f"(last good state x = {x:.6g} m, y = {y:.6g} m{axial}; operating clearance = "
                f"{self.clearance:.6g} m). A larger solver_step than the dynamics allow, or an "
                f"excessive load or unbalance, causes this.")

    def bearing_outputs(self):
        """(Fx, Fy, loaded balls, largest ball load) at the current state."""
        if self.three_dimensional:
            return self.state_outputs(Inputs())[:4]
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
        if self.three_dimensional:
            row = self.record_3d(inputs, speed)
            return row[6], row[7], int(row[8]), row[9], row[10], row[11]
        return kernel.state_outputs(self.state, speed, inputs.alpha, self._cage_ratio, *self._bearing,
                                    *self._forces(inputs), self.params.unbalance, self._ball_cos, self._ball_sin,
                                    self._fault)

    def record_3d(self, inputs: Inputs, speed: float | None = None, loads=None, angles=None) -> np.ndarray:
        """A row of kernel_3d.RECORD_COLUMNS_3D at the current state (contact_model 1), each ball's load
        and contact angle into ``loads`` and ``angles`` where they are given."""
        p = self.params
        speed = inputs.omega if speed is None else speed
        n = p.n_balls
        loads = np.empty(n) if loads is None else loads
        angles = np.empty(n) if angles is None else angles
        row = np.empty(len(kernel_3d.RECORD_COLUMNS_3D))
        fix_x, fix_y, rot_a, rot_b = self._forces(inputs)
        kernel_3d.write_record_3d(self.state, speed, inputs.alpha, *self._bearing, *self._axial, fix_x, fix_y,
                                  self.axial_force(inputs), rot_a, rot_b, p.unbalance, self._ball_cos, self._ball_sin,
                                  loads, angles, row)
        return row

    def f_vc(self, omega: float) -> float:
        p = self.params
        return varying_compliance_frequency(omega, p.n_balls, p.inner_race_radius, p.outer_race_radius)


def simulate(params: RotorBearingParameters | None = None, stop_time: float = 1.0,
             output_interval: float = 1e-4, inputs: Inputs | None = None, state0=None) -> np.ndarray:
    """Run at constant speed and forces; return a structured array with
    ``time`` then kernel.RECORD_COLUMNS (with contact_model 1: kernel_3d.RECORD_COLUMNS_3D), one row
    per output point, t = 0 first.

    ``inputs.omega`` defaults to ``params.omega``; ``state0`` (x, y, vx, vy, rotor angle, cage angle;
    then z, vz with contact_model 1) continues from a state instead of the start values.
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
    fix_x, fix_y, rot_a, rot_b = model._forces(inputs)
    if model.three_dimensional:
        columns = kernel_3d.RECORD_COLUMNS_3D
        record = np.empty((n_records + 1, len(columns)))
        loads, angles = np.empty(params.n_balls), np.empty(params.n_balls)
        record[0] = model.record_3d(inputs, loads=loads, angles=angles)
        status, rows = kernel_3d.integrate_3d(
            model.state, n_records, steps_per_record, params.solver_step, inputs.omega, model._cage_ratio,
            params.rotor_mass, params.damping, params.radial_clearance, params.contact_stiffness, *model._axial,
            fix_x, fix_y, model.axial_force(inputs), rot_a, rot_b, params.unbalance, model._ball_cos,
            model._ball_sin, params.displacement_limit, loads, angles, record[1:])
        return _recorded(model, record, columns, status, rows, steps_per_record, params, output_interval)
    record = np.empty((n_records + 1, len(kernel.RECORD_COLUMNS)))
    kernel.write_record(model.state, inputs.omega, 0.0, model._cage_ratio, params.rotor_mass, params.damping,
                        params.radial_clearance, params.contact_stiffness, fix_x, fix_y, rot_a, rot_b,
                        params.unbalance, model._ball_cos, model._ball_sin, model._fault, record[0])
    status, rows = kernel.integrate(
        model.state, n_records, steps_per_record, params.solver_step, inputs.omega, model._cage_ratio,
        params.rotor_mass, params.damping, params.radial_clearance, params.contact_stiffness,
        fix_x, fix_y, rot_a, rot_b, params.unbalance, model._ball_cos, model._ball_sin,
        params.displacement_limit, model._fault, record[1:])
    return _recorded(model, record, kernel.RECORD_COLUMNS, status, rows, steps_per_record, params, output_interval)


def _recorded(model, record, columns, status, rows, steps_per_record, params, output_interval) -> np.ndarray:
    """simulate's structured array of ``record`` (DivergenceError if the run diverged)."""
    if status != stepping.OK:
        raise DivergenceError(model.divergence_message(status, rows * output_interval))
    dtype = [("time", "f8")] + [(name, "f8") for name in columns]
    result = np.empty(len(record), dtype=dtype)
    result["time"] = np.arange(len(record)) * (steps_per_record * params.solver_step)
    for j, name in enumerate(columns):
        result[name] = record[:, j]
    return result
