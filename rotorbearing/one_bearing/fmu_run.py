"""RotorBearing as its FMU runs it: the model, its bearing's run, and the communication steps.

``RotorBearingRun`` is what an FMU adapter (the pythonfmu slave; the native model_step of
rotor_bearing.c does the same) steps: one compiled call per communication step with the inputs
held (``fmu_step``), the outputs in one array the adapter binds, the bearing's operating point from
its envelope inputs, and the run saved and restored as the FMU's state.
"""
from __future__ import annotations

import dataclasses
import operator

from ..bearing.interval_outputs import axial_load_warning, settling_time
from ..bearing.run import CONDITIONS, BearingRun, restored_interval
from ..stepping import restored_floats, restored_step_count
from . import fmu_step
from .model import RotorBearingInputs, RotorBearingModel, axial_constants
from .parameters import RotorBearingParameters, field_names

#: the held inputs, in the order of ``RotorBearingInputs``
INPUTS = tuple(f.name for f in dataclasses.fields(RotorBearingInputs))
#: the outputs in ``outputs`` (written in place by each step), and those of the interval among them
OUTPUTS = fmu_step.OUTPUTS
INTERVAL_OUTPUTS = OUTPUTS[len(fmu_step.STATE_OUTPUTS):]
#: what ``saved`` holds
SAVED = ("state", "solver_steps", "extra_time", "speed", "totals", "interval", "clearance", "viscosity", "inputs")
_RATIO_AT = fmu_step.W_OUTPUTS + OUTPUTS.index("minimum_load_ratio")
_AXIAL_FORCE_AT = fmu_step.W_OUTPUTS + OUTPUTS.index("bearing_force_z")
#: the FMU's parameters (the speed, a field of the parameters, is an input)
_PARAMETERS = tuple(name for name in field_names() if name not in INPUTS)


class RotorBearingRun:
    """A run of ``params`` from the held ``inputs`` (INPUTS' values) and its bearing's envelope
    ``conditions`` (one tuple: CONDITIONS' values)."""
    INPUTS, OUTPUTS, INTERVAL_OUTPUTS, SAVED = INPUTS, OUTPUTS, INTERVAL_OUTPUTS, SAVED
    read_inputs = staticmethod(operator.itemgetter(*INPUTS))
    read_conditions = staticmethod(operator.itemgetter(*CONDITIONS))

    @classmethod
    def from_values(cls, values) -> "RotorBearingRun":
        """The run of the parameters, inputs and envelope inputs in ``values``, by the FMU's names."""
        params = RotorBearingParameters(**{name: values[name] for name in _PARAMETERS}, omega=values["omega"])
        return cls(params, cls.read_inputs(values), cls.read_conditions(values))

    def __init__(self, params: RotorBearingParameters, inputs: tuple, conditions: tuple):
        self.model = RotorBearingModel(params)
        self.work = fmu_step.new_work()
        self.bearing = BearingRun(params.bearing, fmu_step.totals_of(self.work),
                                  settling_time(params.damping / (2.0 * params.rotor_mass)))
        self._packed = fmu_step.pack(params, self.bearing.constants, axial_constants(params))
        self.inputs = inputs
        self.speed = inputs[0]          # rad/s at the communication point
        self.set_conditions(conditions)

    @property
    def params(self) -> RotorBearingParameters:
        return self.model.params

    @property
    def outputs(self):
        """OUTPUTS' values (a view: each step writes them in place)."""
        return fmu_step.outputs_of(self.work)

    def calculated(self) -> dict:
        """The calculated parameters and the operating point, by the FMU's names."""
        return {**self.bearing.calculated(), **self.operating_point()}

    def set_conditions(self, conditions: tuple) -> bool:
        """The bearing's operating point from its envelope inputs (bearing.run.BearingRun.set_conditions),
        held over the next steps; whether it changed."""
        changed = self.bearing.set_conditions(conditions)
        if changed:
            self.model.set_clearance(self.bearing.clearance)
        return changed

    def start_outputs(self) -> dict:
        """Every output before the first step: the state's, and the interval's from the start state."""
        values = self.state_outputs()
        p = self.params
        values.update(self.bearing.initial_outputs(p.x_start, p.y_start, values["max_ball_load"],
                                                   values["bearing_force_x"], values["bearing_force_y"],
                                                   self.inputs[0]))
        return values

    def state_outputs(self) -> dict:
        """The outputs at the communication point (fmu_step.STATE_OUTPUTS), from the state."""
        return self.model.outputs_at_state(RotorBearingInputs(*self.inputs), self.speed, self._packed, self.work)

    def operating_point(self) -> dict:
        """The bearing's operating clearance and viscosity, by the FMU's names."""
        return self.bearing.condition_outputs()

    def step(self, duration: float, inputs: tuple, continues: bool = False) -> list[str]:
        """One communication step of ``duration`` [s] with ``inputs`` held (and the operating point
        set last), its interval outputs gathered with the steps before it when it ``continues`` their
        interval (the accumulate_interval input); the warnings it gives (DivergenceError if the run
        diverged)."""
        self.inputs = inputs
        warn = self.model.advance_with_outputs(duration, *inputs, self.bearing.viscosity, self._packed, self.work,
                                               continues)
        self.speed = inputs[0] + inputs[1] * duration
        messages = []
        if warn & fmu_step.WARN_MINIMUM_LOAD:
            messages.append(BearingRun.warning(self.work.item(_RATIO_AT)))
        if warn & fmu_step.WARN_AXIAL_LOAD:
            messages.append(axial_load_warning(self.work.item(_AXIAL_FORCE_AT), self.bearing.constants.static_load_rating))
        fit = self.bearing.fit_warning()
        if fit is not None:
            messages.append(fit)
        return messages

    def saved(self) -> dict:
        """The run as the FMU's state holds it (numbers and lists: JSON)."""
        model = self.model
        return {"state": [float(v) for v in model.state], "solver_steps": model.solver_steps,
                "extra_time": model.extra_time, "speed": self.speed, "totals": self.bearing.totals.as_list(),
                "interval": fmu_step.interval_of(self.work).tolist(), "clearance": model.clearance, "viscosity": self.bearing.viscosity, "inputs": list(self.inputs)}

    def restore(self, data: dict, inputs: tuple) -> None:
        """Continue from ``saved``'s ``data`` (its held ``inputs`` checked by the adapter against the
        FMU's ranges), each field checked as rotor_bearing.c's model_restored checks it (ValueError)."""
        model = self.model
        state = restored_floats(data["state"], len(model.state), "the state vector is not valid")
        limit = self.params.displacement_limit
        # the kernel never keeps a state beyond it
        if not all(abs(state[i]) < limit for i in ((0, 1, 6) if model.three_dimensional else (0, 1))):
            raise ValueError("the state vector is not valid")
        solver_steps = restored_step_count(data["solver_steps"])
        extra_time, speed, *totals = restored_floats([data["extra_time"], data["speed"], *data["totals"]],
                                                     2 + len(self.bearing.totals.as_list()),
                                                     "the state's totals are not valid")
        if extra_time < 0.0:
            raise ValueError("the state's totals are not valid")
        clearance, viscosity = restored_floats([data["clearance"], data["viscosity"]], 2,
                                               "the state's operating clearance or viscosity is not valid")
        self.bearing.restore(totals, clearance, viscosity)
        fmu_step.interval_of(self.work)[:] = restored_interval(data["interval"])
        model.state[:] = state
        model.solver_steps = solver_steps
        model.extra_time = extra_time
        model.set_clearance(clearance)
        self.speed = speed
        self.inputs = inputs
