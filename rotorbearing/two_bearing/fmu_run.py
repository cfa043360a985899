"""TwoBearingRotor as its FMU runs it: the model, each bearing's run, and the communication steps.

``TwoBearingRotorRun`` is what an FMU adapter steps (the pythonfmu slave; two_bearing.c's model_step
does the same), as ``one_bearing.fmu_run`` is RotorBearing's: one compiled call per communication
step with the inputs held (``fmu_step``), the outputs in one array the adapter binds, each bearing's
operating point from its own envelope inputs, and the run saved and restored as the FMU's state.
Each bearing's names carry its prefix, ``bearing_a.`` or ``bearing_b.``.
"""
from __future__ import annotations

import dataclasses
import operator

from ..bearing.interval_outputs import settling_time
from ..bearing.run import CONDITIONS, BearingRun, restored_interval
from ..stepping import restored_floats, restored_step_count
from . import fmu_step
from .model import TwoBearingInputs, TwoBearingRotorModel
from .parameters import BEARINGS, TwoBearingRotorParameters

#: the held inputs, in the order of ``TwoBearingInputs``
INPUTS = tuple(f.name for f in dataclasses.fields(TwoBearingInputs))
#: the outputs in ``outputs`` (written in place by each step), those at the communication point, the interval's
OUTPUTS = fmu_step.OUTPUTS
STATE_OUTPUTS = fmu_step.STATE_OUTPUTS
INTERVAL_OUTPUTS = tuple(name for name in OUTPUTS if name not in STATE_OUTPUTS)
#: what ``saved`` holds
SAVED = ("state", "solver_steps", "extra_time", "speed", "totals", "intervals", "clearances", "viscosities",
         "inputs")
_STATE_AT = tuple(OUTPUTS.index(name) for name in STATE_OUTPUTS)
_RATIO_AT = tuple(fmu_step.W_OUTPUTS + OUTPUTS.index(f"{b}.minimum_load_ratio") for b in BEARINGS)
_INTEGER_OUTPUTS = tuple(f"{b}.n_loaded_balls" for b in BEARINGS)
_READ_A, _READ_B = (operator.itemgetter(*(f"{b}.{c}" for c in CONDITIONS)) for b in BEARINGS)
_NONE = ()
#: the FMU's parameters by their flat names
_PARAMETERS = tuple(TwoBearingRotorParameters().flat())



def start_decay_rate(p: TwoBearingRotorParameters) -> float:
    """How fast the start transient dies away [1/s]: the slower of the rotor's translation,
    (c_a + c_b)/(2 m), and its tilt, (c_a z_a^2 + c_b z_b^2)/(2 I_t), on the bearings' damping."""
    ca, cb, za, zb = p.bearing_a.damping, p.bearing_b.damping, p.bearing_a_position, p.bearing_b_position
    return min((ca + cb) / (2.0 * p.rotor_mass), (ca * za * za + cb * zb * zb) / (2.0 * p.transverse_inertia))

class TwoBearingRotorRun:
    """A run of ``params`` from the held ``inputs`` (INPUTS' values) and each bearing's envelope
    ``conditions`` (a pair of tuples of CONDITIONS' values, a then b)."""
    INPUTS, OUTPUTS, INTERVAL_OUTPUTS, SAVED = INPUTS, OUTPUTS, INTERVAL_OUTPUTS, SAVED
    read_inputs = staticmethod(operator.itemgetter(*INPUTS))

    @staticmethod
    def read_conditions(values) -> tuple:
        """Each bearing's envelope inputs in ``values``, by the FMU's names."""
        return _READ_A(values), _READ_B(values)

    @classmethod
    def from_values(cls, values) -> "TwoBearingRotorRun":
        """The run of the parameters, inputs and envelope inputs in ``values``, by the FMU's names."""
        params = TwoBearingRotorParameters.from_flat({name: values[name] for name in _PARAMETERS})
        return cls(params, cls.read_inputs(values), cls.read_conditions(values))

    def __init__(self, params: TwoBearingRotorParameters, inputs: tuple, conditions: tuple):
        self.model = TwoBearingRotorModel(params)
        self.work = fmu_step.new_work()
        settling = settling_time(start_decay_rate(params))
        self.bearings = tuple(BearingRun(self.model.bearing_params(i), fmu_step.totals_of(self.work, i), settling)
                              for i in range(2))
        self._constants = tuple(b.constants_array for b in self.bearings)
        self.inputs = inputs
        self.speed = inputs[0]          # rad/s at the communication point
        self._conditions = None
        self.set_conditions(conditions)

    @property
    def params(self) -> TwoBearingRotorParameters:
        return self.model.params

    @property
    def outputs(self):
        """OUTPUTS' values (a view: each step writes them in place)."""
        return fmu_step.outputs_of(self.work)

    def calculated(self) -> dict:
        """Each bearing's calculated parameters and operating point, by the FMU's names."""
        values = {f"{b}.{n}": v for b, run in zip(BEARINGS, self.bearings) for n, v in run.calculated().items()}
        values.update(self.operating_point())
        return values

    def operating_point(self) -> dict:
        """Each bearing's operating clearance and viscosity, by the FMU's names."""
        return {f"{b}.{n}": v for b, run in zip(BEARINGS, self.bearings) for n, v in run.condition_outputs().items()}

    def set_conditions(self, conditions: tuple) -> bool:
        """Each bearing's operating point from its envelope inputs (BearingRun.set_conditions), held over
        the next steps; whether one changed."""
        if conditions == self._conditions:       # a doStep's usual case: held since the last
            return False
        self._conditions = conditions
        changed = False
        for i, (run, own) in enumerate(zip(self.bearings, conditions)):
            if run.set_conditions(own):
                self.model.set_clearance(i, run.clearance)
                changed = True
        return changed

    def start_outputs(self) -> dict:
        """Every output before the first step: the state's, each bearing's interval outputs from the
        start state, and the rotor's friction (none yet)."""
        values = self.state_outputs()
        for b, run in zip(BEARINGS, self.bearings):
            initial = run.initial_outputs(values[f"{b}.x"], values[f"{b}.y"], values[f"{b}.max_ball_load"],
                                          values[f"{b}.bearing_force_x"], values[f"{b}.bearing_force_y"],
                                          self.inputs[0])
            values.update({f"{b}.{n}": v for n, v in initial.items()})
        values.update(friction_torque=0.0, power_loss=0.0, energy_loss=0.0, friction_torque_step=0.0)
        return values

    def state_outputs(self) -> dict:
        """The outputs at the communication point (STATE_OUTPUTS), from the state."""
        self.model.outputs_at_state(self.inputs, self.speed, self.work)
        out = self.outputs.tolist()
        values = {name: out[at] for name, at in zip(STATE_OUTPUTS, _STATE_AT)}
        for name in _INTEGER_OUTPUTS:
            values[name] = int(values[name])
        return values

    def step(self, duration: float, inputs: tuple, continues: bool = False) -> list[str]:
        """One communication step of ``duration`` [s] with ``inputs`` held (and the operating points
        set last), its interval outputs gathered with the steps before it when it ``continues`` their
        interval (the accumulate_interval input); the warnings it gives, each named by its bearing
        (DivergenceError if the run diverged)."""
        self.inputs = inputs
        a, b = self.bearings
        warn_a, warn_b = self.model.advance_with_outputs(duration, inputs, self._constants,
                                                         (a.viscosity, b.viscosity), self.work, continues)
        self.speed = inputs[0] + inputs[1] * duration
        fits = [(name, run.fit_warning()) for name, run in zip(BEARINGS, self.bearings)]
        if not (warn_a or warn_b) and fits[0][1] is None and fits[1][1] is None:
            return _NONE
        messages = [f"{b}: {BearingRun.warning(self.work.item(at))}"
                    for b, warn, at in zip(BEARINGS, (warn_a, warn_b), _RATIO_AT) if warn]
        return messages + [f"{b}: {fit}" for b, fit in fits if fit is not None]

    def saved(self) -> dict:
        """The run as the FMU's state holds it (numbers and lists: JSON)."""
        model = self.model
        return {"state": [float(v) for v in model.state], "solver_steps": model.solver_steps,
                "extra_time": model.extra_time, "speed": self.speed,
                "totals": [run.totals.as_list() for run in self.bearings],
                "intervals": [fmu_step.interval_of(self.work, i).tolist() for i in range(2)],
                "clearances": [model.clearance(0), model.clearance(1)],
                "viscosities": [run.viscosity for run in self.bearings], "inputs": list(self.inputs)}

    def restore(self, data: dict, inputs: tuple) -> None:
        """Continue from ``saved``'s ``data`` (its held ``inputs`` checked by the adapter against the
        FMU's ranges), each field checked as two_bearing.c's model_restored checks it (ValueError)."""
        model, p = self.model, self.params
        state = restored_floats(data["state"], len(model.state), "the state vector is not valid")
        limit = p.displacement_limit
        stations = [(state[0] + z * state[5], state[1] - z * state[4])
                    for z in (p.bearing_a_position, p.bearing_b_position)]
        # as the kernel keeps it: the centre and both bearing stations within the limit
        if not all(abs(x) < limit and abs(y) < limit for x, y in [(state[0], state[1]), *stations]):
            raise ValueError("the state vector is not valid")
        solver_steps = restored_step_count(data["solver_steps"])
        if not isinstance(data["totals"], list) or len(data["totals"]) != 2:
            raise ValueError("the state's totals are not valid")
        size = len(self.bearings[0].totals.as_list())
        extra_time, speed, *totals = restored_floats([data["extra_time"], data["speed"], *data["totals"][0],
                                                      *data["totals"][1]], 2 + 2 * size,
                                                     "the state's totals are not valid")
        if extra_time < 0.0:
            raise ValueError("the state's totals are not valid")
        clearances = restored_floats(data["clearances"], 2, "the state's operating clearances are not valid")
        viscosities = restored_floats(data["viscosities"], 2, "the state's viscosities are not valid")
        for i, run in enumerate(self.bearings):
            run.restore(totals[i * size:(i + 1) * size], clearances[i], viscosities[i])
        if not isinstance(data["intervals"], list) or len(data["intervals"]) != 2:
            raise ValueError("the state's interval statistics are not valid")
        for i, values in enumerate(data["intervals"]):
            fmu_step.interval_of(self.work, i)[:] = restored_interval(values)
        model.state[:] = state
        model.solver_steps = solver_steps
        model.extra_time = extra_time
        for i in range(2):
            model.set_clearance(i, clearances[i])
        self.speed = speed
        self.inputs = inputs
