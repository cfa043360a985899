"""RotorBearing FMU: a rigid rotor on a deep-groove ball bearing (NSK 6002).

A thin adapter over the model core: the core's RK4 kernel runs inside each
doStep, in substeps of ``solver_step``, the last one shortened to land on
the communication point.  Inputs are held over the step.
"""
import math
import operator

from rotorbearing_fmu_loader import load_core

core = load_core(__file__)
interface = core.interface.rotor_bearing
_PARAMETER_NAMES = interface.PARAMETER_NAMES
_INPUT_NAMES = interface.INPUTS           # as _model_state lists them
_read_inputs = operator.itemgetter(*_INPUT_NAMES)
_read_conditions = operator.itemgetter(*core.interface.bearing.CONDITIONS)
_MINIMUM_LOAD_RATIO_AT = core.one_bearing.fmu_step.W_OUTPUTS + core.one_bearing.fmu_step.OUTPUTS.index("minimum_load_ratio")
_MODEL_STATE_FIELDS = ("state", "solver_steps", "extra_time", "speed", "totals", "clearance", "viscosity", "inputs")
restored_floats = core.fmi_slave.restored_floats


class RotorBearing(core.fmi_slave.SolverSteppedSlave):
    INTERFACE = interface

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._model = None
        self._inputs = _read_inputs(self._values)    # held over a step, in the order of core.Inputs

    def _initialize(self):
        values = self._values
        params = core.RotorBearingParameters(
            **{name: values[name] for name in _PARAMETER_NAMES}, omega=values["omega"])
        self._model = core.RotorBearingModel(params)
        self._constants = constants = core.bearing.interval_outputs.BearingConstants.of(params)
        self._packed = core.one_bearing.fmu_step.pack(params, constants)
        self._work = core.one_bearing.fmu_step.new_work()
        self._step_problems = {}
        self._totals = core.bearing.interval_outputs.RunTotals(core.one_bearing.fmu_step.totals_of(self._work))
        values["dynamic_load_rating_used"] = constants.dynamic_load_rating
        values["static_load_rating_used"] = constants.static_load_rating
        values["fatigue_load_limit_used"] = constants.fatigue_load_limit
        self._inputs = _read_inputs(values)
        self._speed = self._inputs[0]
        self._conditions = None
        self._set_conditions()
        self._update_outputs()
        values.update(core.bearing.interval_outputs.initial_outputs(
            params.x_start, params.y_start, values["max_ball_load"],
            math.sqrt(values["bearing_force_x"] ** 2 + values["bearing_force_y"] ** 2), self._inputs[0],
            self._viscosity, constants))
        self._bind_outputs(core.one_bearing.fmu_step.OUTPUTS, core.one_bearing.fmu_step.outputs_of(self._work))

    def _set_conditions(self):
        """The operating clearance and viscosity from the inputs, held over the next step (computed
        again only when the inputs they come from change)."""
        values, params = self._values, self._model.params
        conditions = _read_conditions(values)
        if conditions == self._conditions:
            return
        inner, outer, oil, factor = conditions
        clearance = core.bearing.clearance.operating_clearance(params, inner, outer)
        self._model.set_clearance(clearance)
        self._viscosity = core.bearing.lubrication.operating_viscosity(params, oil, factor)
        values["operating_clearance"], values["operating_viscosity"] = clearance, self._viscosity
        self._conditions = conditions

    def _step(self, step_size):
        self._inputs = inputs = _read_inputs(self._values)
        self._set_conditions()
        warn = self._model.advance_with_outputs(step_size, *inputs, self._viscosity, self._packed, self._work)
        self._speed = inputs[0] + inputs[1] * step_size
        self._outputs_written()
        if warn:
            ratio = self._work.item(_MINIMUM_LOAD_RATIO_AT)
            self.log(core.bearing.interval_outputs.minimum_load_warning(ratio).replace("%", "%%"), core.fmi_slave.Fmi2Status.warning)

    def _update_outputs(self):
        """The outputs at the communication point, from the model's state (outside the steps)."""
        self._values.update(self._model.outputs_at_state(core.Inputs(*self._inputs), self._speed, self._packed,
                                                         self._work))

    def _model_state(self):
        if self._model is None:
            return None
        return {"state": [float(v) for v in self._model.state], "solver_steps": self._model.solver_steps,
                "extra_time": self._model.extra_time, "speed": self._speed, "totals": self._totals.as_list(),
                "clearance": self._model.clearance, "viscosity": self._viscosity,
                "inputs": list(self._inputs)}

    def _restore_model_state(self, data):
        """Each field checked as rotor_bearing.c's model_restored checks it (ValueError)."""
        if self._model_data(data, _MODEL_STATE_FIELDS) is None:
            self._model = None
            return
        interval_values = {name: self._values[name]          # the restored ones
                           for name in core.bearing.interval_outputs.OUTPUTS + core.bearing.interval_outputs.ENVELOPE_OUTPUTS}
        self._initialize()   # parameters come from the restored values, checked as at initialization
        self._values.update(interval_values)
        state = restored_floats(data["state"], len(self._model.state), "the state vector is not valid")
        limit = self._model.params.displacement_limit
        if not (abs(state[0]) < limit and abs(state[1]) < limit):    # the kernel never keeps a state beyond it
            raise ValueError("the state vector is not valid")
        solver_steps = core.fmi_slave.restored_step_count(data["solver_steps"])
        extra_time, speed, *totals = restored_floats([data["extra_time"], data["speed"], *data["totals"]],
                                                     2 + len(self._totals.as_list()), "the state's totals are not valid")
        if extra_time < 0.0 or min(totals) < 0.0:
            raise ValueError("the state's totals are not valid")
        inputs = self._restored_inputs(data["inputs"], _INPUT_NAMES)
        self._model.state[:] = state
        clearance, viscosity = restored_floats([data["clearance"], data["viscosity"]], 2,
                                               "the state's operating clearance or viscosity is not valid")
        temperatures = [self._spec[name].bounds for name in ("inner_ring_temperature", "outer_ring_temperature")]
        if not (viscosity > 0.0 and core.bearing.clearance.clearance_holds(self._model.params, clearance, *temperatures)):
            raise ValueError("the state's operating clearance or viscosity is not valid")
        self._model.solver_steps = solver_steps
        self._model.extra_time = extra_time
        self._speed = speed
        self._totals.restore(totals)
        self._viscosity = viscosity
        self._model.set_clearance(clearance)
        self._inputs = inputs
        self._update_outputs()
