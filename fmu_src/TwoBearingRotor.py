"""TwoBearingRotor FMU: a rigid rotor (4 degrees of freedom, tilts and gyroscopic coupling) on two
deep-groove ball bearings (NSK 6002 by default), each the paper's bearing at its own axial station.

A thin adapter over the model core (rotorbearing/two_bearing*.py): the core's RK4 kernel runs inside
each doStep in substeps of ``solver_step``, the last one shortened to land on the communication
point; inputs are held over the step.  Each bearing's parameters, envelope inputs and outputs carry
its prefix, ``bearing_a.`` or ``bearing_b.``.
"""
import math
import operator

from rotorbearing_fmu_loader import load_core

core = load_core(__file__)
interface = core.interface.two_bearing_rotor
tbp = core.two_bearing.parameters
comm = core.two_bearing.fmu_step
BEARINGS = tbp.BEARINGS
_ALL_PARAMETERS = interface.PARAMETER_NAMES
_INPUT_NAMES = interface.INPUTS
_read_inputs = operator.itemgetter(*_INPUT_NAMES)
_read_conditions = tuple(operator.itemgetter(*(f"{b}.{c}" for c in core.interface.bearing.CONDITIONS))
                         for b in BEARINGS)
_RATIO_AT = tuple(comm.W_OUTPUTS + comm.OUTPUTS.index(f"{b}.minimum_load_ratio") for b in BEARINGS)
#: the outputs at the communication point (the others are the interval's)
_STATE_OUTPUTS = frozenset(core.two_bearing.kernel.ROTOR_COLUMNS) | {f"{b}.{n}" for b in BEARINGS
                                                              for n in core.two_bearing.kernel.BEARING_COLUMNS + ("f_vc",)}
_MODEL_STATE_FIELDS = ("state", "solver_steps", "extra_time", "speed", "totals", "clearances", "viscosities",
                       "inputs")
restored_floats = core.fmi_slave.restored_floats


class TwoBearingRotor(core.fmi_slave.SolverSteppedSlave):
    INTERFACE = interface

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._model = None
        self._inputs = _read_inputs(self._values)

    def _initialize(self):
        values = self._values
        params = tbp.TwoBearingRotorParameters.from_flat({name: values[name] for name in _ALL_PARAMETERS})
        self._model = model = core.two_bearing.model.TwoBearingRotorModel(params)
        bearing_constants = [core.bearing.interval_outputs.BearingConstants.of(model.bearing_params(i)) for i in range(2)]
        self._constants = [constants.as_array() for constants in bearing_constants]
        for b, constants in zip(BEARINGS, bearing_constants):
            values[f"{b}.dynamic_load_rating_used"] = constants.dynamic_load_rating
            values[f"{b}.static_load_rating_used"] = constants.static_load_rating
            values[f"{b}.fatigue_load_limit_used"] = constants.fatigue_load_limit
        self._work = comm.new_work()
        self._totals = [core.bearing.interval_outputs.RunTotals(comm.totals_of(self._work, i)) for i in range(2)]
        self._step_problems = {}
        self._inputs = _read_inputs(values)
        self._speed = self._inputs[0]
        self._conditions = [None, None]
        self._viscosities = [0.0, 0.0]
        self._set_conditions()
        self._update_outputs()
        for i, b in enumerate(BEARINGS):
            fx, fy = values[f"{b}.bearing_force_x"], values[f"{b}.bearing_force_y"]
            initial = core.bearing.interval_outputs.initial_outputs(
                values[f"{b}.x"], values[f"{b}.y"], values[f"{b}.max_ball_load"], math.sqrt(fx ** 2 + fy ** 2),
                self._inputs[0], self._viscosities[i], bearing_constants[i])
            values.update({f"{b}.{n}": v for n, v in initial.items()})
        for n in ("friction_torque", "power_loss", "energy_loss"):
            values[n] = 0.0
        self._bind_outputs(comm.OUTPUTS, comm.outputs_of(self._work))

    def _set_conditions(self):
        """Each bearing's operating clearance and viscosity from its inputs, held over the next step."""
        values = self._values
        for i, b in enumerate(BEARINGS):
            conditions = _read_conditions[i](values)
            if conditions == self._conditions[i]:
                continue
            inner, outer, oil, factor = conditions
            params = self._model.bearing_params(i)
            clearance = core.bearing.clearance.operating_clearance(params, inner, outer)
            self._model.set_clearance(i, clearance)
            self._viscosities[i] = core.bearing.lubrication.operating_viscosity(params, oil, factor)
            values[f"{b}.operating_clearance"], values[f"{b}.operating_viscosity"] = clearance, self._viscosities[i]
            self._conditions[i] = conditions

    def _step(self, step_size):
        self._inputs = inputs = _read_inputs(self._values)
        self._set_conditions()
        model = self._model
        n_steps, h_last = model.split(step_size)
        loads = core.two_bearing.model.loads_of(model.params.radial_load, *inputs[2:])
        status, done, warn_a, warn_b = comm.step(
            model.state, model.rotor, *model.bearings, *model.faults, *self._constants, self._work, n_steps,
            model.params.solver_step, h_last, step_size, inputs[0], inputs[1], *loads, *self._viscosities)
        model.count(status, done, n_steps, h_last)
        self._speed = inputs[0] + inputs[1] * step_size
        self._outputs_written()
        for b, warn, at in zip(BEARINGS, (warn_a, warn_b), _RATIO_AT):
            if warn:
                message = core.bearing.interval_outputs.minimum_load_warning(self._work.item(at))
                self.log(f"{b}: {message}".replace("%", "%%"), core.fmi_slave.Fmi2Status.warning)

    def _update_outputs(self):
        """The outputs at the communication point, from the model's state (outside the steps)."""
        model = self._model
        loads = core.two_bearing.model.loads_of(model.params.radial_load, *self._inputs[2:])
        out = comm.outputs_of(self._work)
        comm.write_state_outputs(model.state, model.rotor, *model.bearings, *model.faults, out, self._speed,
                                 self._inputs[1], *loads)
        values = self._values
        for name, value in zip(comm.OUTPUTS, out.tolist()):
            if name in _STATE_OUTPUTS:
                values[name] = value
        for b in BEARINGS:
            values[f"{b}.n_loaded_balls"] = int(values[f"{b}.n_loaded_balls"])

    def _model_state(self):
        if self._model is None:
            return None
        model = self._model
        return {"state": [float(v) for v in model.state], "solver_steps": model.solver_steps,
                "extra_time": model.extra_time, "speed": self._speed,
                "totals": [t.as_list() for t in self._totals],
                "clearances": [model.clearance(0), model.clearance(1)], "viscosities": list(self._viscosities),
                "inputs": list(self._inputs)}

    def _restore_model_state(self, data):
        """Each field checked (ValueError), as RotorBearing's are."""
        if self._model_data(data, _MODEL_STATE_FIELDS) is None:
            self._model = None
            return
        interval_names = [f"{b}.{n}" for b in BEARINGS
                          for n in core.bearing.interval_outputs.OUTPUTS + core.bearing.interval_outputs.ENVELOPE_OUTPUTS] + \
            ["friction_torque", "power_loss", "energy_loss"]
        interval_values = {name: self._values[name] for name in interval_names}
        self._initialize()
        self._values.update(interval_values)
        model = self._model
        state = restored_floats(data["state"], len(model.state), "the state vector is not valid")
        limit = model.params.displacement_limit
        stations = [(state[0] + z * state[5], state[1] - z * state[4])
                    for z in (model.params.bearing_a_position, model.params.bearing_b_position)]
        # as the kernel keeps it: the centre and both bearing stations within the limit
        if not all(abs(x) < limit and abs(y) < limit for x, y in [(state[0], state[1]), *stations]):
            raise ValueError("the state vector is not valid")
        solver_steps = core.fmi_slave.restored_step_count(data["solver_steps"])
        if not isinstance(data["totals"], list) or len(data["totals"]) != 2:
            raise ValueError("the state's totals are not valid")
        size = len(self._totals[0].as_list())
        extra_time, speed, *totals = restored_floats([data["extra_time"], data["speed"], *data["totals"][0],
                                                      *data["totals"][1]], 2 + 2 * size,
                                                     "the state's totals are not valid")
        if extra_time < 0.0 or min(totals) < 0.0:
            raise ValueError("the state's totals are not valid")
        inputs = self._restored_inputs(data["inputs"], _INPUT_NAMES)
        clearances = restored_floats(data["clearances"], 2, "the state's operating clearances are not valid")
        viscosities = restored_floats(data["viscosities"], 2, "the state's viscosities are not valid")
        for i, b in enumerate(BEARINGS):
            temperatures = [self._spec[f"{b}.{n}"].bounds for n in ("inner_ring_temperature", "outer_ring_temperature")]
            if not (viscosities[i] > 0.0 and core.bearing.clearance.clearance_holds(model.bearing_params(i), clearances[i],
                                                                            *temperatures)):
                raise ValueError("the state's operating clearance or viscosity is not valid")
        model.state[:] = state
        model.solver_steps = solver_steps
        model.extra_time = extra_time
        self._speed = speed
        self._totals[0].restore(totals[:size])
        self._totals[1].restore(totals[size:])
        self._viscosities = list(viscosities)
        for i in range(2):
            model.set_clearance(i, clearances[i])
        self._inputs = inputs
        self._update_outputs()
