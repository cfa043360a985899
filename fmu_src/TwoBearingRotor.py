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
fv = core.fmi_variables
Variable = fv.Variable
INPUT, OUTPUT, CALCULATED = fv.INPUT, fv.OUTPUT, fv.CALCULATED_PARAMETER
tbp = core.two_bearing.parameters
comm = core.two_bearing.fmu_step
BEARINGS = tbp.BEARINGS
_parameters = core.one_bearing.parameters
_limits = core.bearing.limits

_ROTOR_PARAMETERS = fv.parameters_of(tbp.TwoBearingRotorParameters, exclude=BEARINGS)
_DEFAULT_BEARING = tbp.default_bearing()


def _bearing_parameters(b):
    label = b.replace("_", " ")
    return tuple(Variable(f"{b}.{name}", fv.PARAMETER, _parameters.unit_of(name), f"{label}: {_parameters.doc_of(name)}",
                          getattr(_DEFAULT_BEARING, name), integer=name in _parameters.INTEGER_RANGES)
                 for name in tbp.BEARING_FIELDS)


_ALL_PARAMETERS = tuple(v.name for v in _ROTOR_PARAMETERS) + tuple(f"{b}.{n}" for b in BEARINGS
                                                                    for n in tbp.BEARING_FIELDS)
_INPUT_NAMES = ("omega", "alpha", "F_ext_x", "F_ext_y", "F_rot", "F_rot_phase", "M_rot", "M_rot_phase")
_CONDITIONS = ("inner_ring_temperature", "outer_ring_temperature", "oil_temperature", "viscosity_factor")
_STARTS = ("x_start", "y_start", "vx_start", "vy_start", "tilt_x_start", "tilt_y_start", "tilt_rate_x_start",
           "tilt_rate_y_start")
#: an output at the start depends on the parameters and inputs (a coarse but true list: every one of them)
_EVERYTHING = _ALL_PARAMETERS + _INPUT_NAMES + tuple(f"{b}.{c}" for b in BEARINGS for c in _CONDITIONS)


def _bearing_inputs(b):
    label = b.replace("_", " ")
    return (
        Variable(f"{b}.inner_ring_temperature", INPUT, "K", f"{label}: temperature of the inner ring (and, averaged "
                 "with the outer's, of the balls): sets its operating clearance", 293.15,
                 bounds=_limits.TEMPERATURE_RANGE),
        Variable(f"{b}.outer_ring_temperature", INPUT, "K", f"{label}: temperature of the outer ring: sets its "
                 "operating clearance", 293.15, bounds=_limits.TEMPERATURE_RANGE),
        Variable(f"{b}.oil_temperature", INPUT, "K", f"{label}: temperature of its oil: sets the viscosity when "
                 "viscosity_40 and viscosity_100 give its curve", 293.15, bounds=_limits.TEMPERATURE_RANGE),
        Variable(f"{b}.viscosity_factor", INPUT, "", f"{label}: the refrigerant's dilution of its oil (mixture's "
                 "viscosity over the pure oil's)", 1.0, bounds=_limits.VISCOSITY_FACTOR_RANGE),
    )


#: each bearing output's unit and description (its station's: x_s = x + z tilt_y, y_s = y - z tilt_x)
_BEARING_OUTPUTS = {
    "x": ("m", "displacement of the bearing's station along the radial load (x + z*tilt_y)"),
    "y": ("m", "displacement of the bearing's station across the radial load (y - z*tilt_x)"),
    "bearing_force_x": ("N", "restoring force of its balls on the rotor (acting as -F), x"),
    "bearing_force_y": ("N", "restoring force of its balls on the rotor (acting as -F), y"),
    "n_loaded_balls": ("", "number of its balls in the load zone"),
    "max_ball_load": ("N", "largest single-ball contact load"),
    "cage_angle": ("rad", "its cage angle, the integral of its cage speed (unwrapped)"),
    "ax": ("m/s2", "acceleration of its station along the radial load (an accelerometer at the bearing)"),
    "ay": ("m/s2", "acceleration of its station across the radial load"),
    "f_vc": ("Hz", "its varying-compliance (ball-passage) frequency at the current speed"),
    "x_mean": ("m", "mean of the station's x over the last communication interval"),
    "y_mean": ("m", "mean of the station's y over the last communication interval"),
    "x_p2p": ("m", "peak-to-peak of the station's x over the last communication interval"),
    "y_p2p": ("m", "peak-to-peak of the station's y over the last communication interval"),
    "displacement_rms": ("m", "vibration level of the station over the last communication interval"),
    "acceleration_rms": ("m/s2", "the same of the station's acceleration"),
    "max_ball_load_peak": ("N", "largest ball load in the last communication interval"),
    "max_contact_pressure": ("Pa", "largest Hertzian contact pressure in the last interval"),
    "friction_torque": ("N.m", "its friction torque (Palmgren: viscous + load terms), mean over the last interval"),
    "power_loss": ("W", "its friction power, mean of torque x speed over the last interval"),
    "energy_loss": ("J", "its friction energy since the start"),
    "l10_life": ("h", "ISO 281 basic rating life from its load history so far and the mean speed"),
    "film_thickness": ("m", "smallest Hamrock-Dowson minimum film thickness of the last interval"),
    "lambda_ratio": ("", "film_thickness over surface_roughness"),
    "viscosity_ratio": ("", "ISO 281's kappa = nu/nu1 at the last interval's mean speed"),
    "life_modification_factor": ("", "ISO 281's a_ISO of the last interval"),
    "l10m_life": ("h", "ISO 281 modified rating life L10m from its history so far"),
    "minimum_load_ratio": ("", "the last interval's mean radial load over its minimum load F_rm"),
}
assert set(_BEARING_OUTPUTS) == set(comm.BEARING_OUTPUTS)
_ROTOR_OUTPUTS = {
    "x": ("m", "displacement of the rotor's centre of mass along the radial load"),
    "y": ("m", "displacement of the rotor's centre of mass across the radial load"),
    "vx": ("m/s", "velocity of the centre along the radial load"),
    "vy": ("m/s", "velocity of the centre across the radial load"),
    "tilt_x": ("rad", "tilt of the rotor about x"),
    "tilt_y": ("rad", "tilt of the rotor about y"),
    "tilt_rate_x": ("rad/s", "tilt rate about x"),
    "tilt_rate_y": ("rad/s", "tilt rate about y"),
    "rotor_angle": ("rad", "rotor angle, the integral of omega (unwrapped)"),
    "ax": ("m/s2", "acceleration of the centre along the radial load"),
    "ay": ("m/s2", "acceleration of the centre across the radial load"),
    "friction_torque": ("N.m", "the rotor's friction torque: both bearings', mean over the last interval (what "
                               "MotorLoad takes as bearing_torque)"),
    "power_loss": ("W", "both bearings' friction power over the last interval"),
    "energy_loss": ("J", "both bearings' friction energy since the start"),
}
assert tuple(_ROTOR_OUTPUTS) == comm.ROTOR_OUTPUTS
_NO_START_DEPENDENCE = ("rotor_angle", "cage_angle", "x_p2p", "y_p2p", "displacement_rms", "acceleration_rms",
                        "friction_torque", "power_loss", "energy_loss", "l10_life", "l10m_life")


def _output(name, unit, description, short):
    deps = () if short in _NO_START_DEPENDENCE else _EVERYTHING
    return Variable(name, OUTPUT, unit, description, integer=short == "n_loaded_balls", initial_dependencies=deps)


def _outputs():
    rotor = tuple(_output(n, *_ROTOR_OUTPUTS[n], n) for n in comm.ROTOR_OUTPUTS)
    bearings = tuple(_output(f"{b}.{n}", _BEARING_OUTPUTS[n][0], f"{b.replace('_', ' ')}: {_BEARING_OUTPUTS[n][1]}", n)
                     for b in BEARINGS for n in comm.BEARING_OUTPUTS)
    return rotor + bearings


def _bearing_envelope_outputs(b):
    label = b.replace("_", " ")
    geometry = tuple(f"{b}.{n}" for n in ("n_balls", "ball_diameter", "inner_race_radius", "outer_race_radius"))
    return (
        Variable(f"{b}.operating_clearance", OUTPUT, "m", f"{label}: radial clearance at its ring temperatures of the "
                 "last step (negative: a preload)", initial_dependencies=_EVERYTHING),
        Variable(f"{b}.operating_viscosity", OUTPUT, "m2/s", f"{label}: kinematic viscosity of its oil over the last "
                 "step", initial_dependencies=_EVERYTHING),
        Variable(f"{b}.dynamic_load_rating_used", CALCULATED, "N", f"{label}: basic dynamic load rating C its life "
                 "uses", initial_dependencies=geometry + (f"{b}.dynamic_load_rating",)),
        Variable(f"{b}.static_load_rating_used", CALCULATED, "N", f"{label}: basic static load rating C0 its "
                 "friction and fatigue load limit use", initial_dependencies=geometry + (f"{b}.static_load_rating",)),
        Variable(f"{b}.fatigue_load_limit_used", CALCULATED, "N", f"{label}: fatigue load limit C_u of its a_ISO",
                 initial_dependencies=geometry + (f"{b}.static_load_rating", f"{b}.fatigue_load_limit")),
    )


VARIABLES = _ROTOR_PARAMETERS + sum((_bearing_parameters(b) for b in BEARINGS), ()) + (
    Variable("omega", INPUT, "rad/s", "rotor speed at the start of the step (each cage follows at "
             "omega*R_in/(R_in+R_out) of its bearing)", tbp.default_omega(), bounds=fv.SPEED_BOUNDS),
    Variable("alpha", INPUT, "rad/s2", "angular acceleration: over a step the speed is omega + alpha*t", 0.0,
             bounds=fv.ACCELERATION_BOUNDS),
    Variable("F_ext_x", INPUT, "N", "external force fixed in space at load_position, x component", 0.0,
             bounds=fv.FORCE_BOUNDS),
    Variable("F_ext_y", INPUT, "N", "external force fixed in space at load_position, y component", 0.0,
             bounds=fv.FORCE_BOUNDS),
    Variable("F_rot", INPUT, "N", "external force fixed in the rotor at unbalance_position, amplitude (the "
             "Unbalance FMU's static unbalance)", 0.0, bounds=fv.FORCE_BOUNDS),
    Variable("F_rot_phase", INPUT, "rad", "direction of F_rot relative to the rotor angle", 0.0,
             bounds=fv.ANGLE_BOUNDS),
    Variable("M_rot", INPUT, "N.m", "external moment fixed in the rotor, amplitude (the Unbalance FMU's couple "
             "unbalance): a moment vector My = M cos(rotor_angle + M_rot_phase), Mx = -M sin(...)", 0.0,
             bounds=fv.FORCE_BOUNDS),
    Variable("M_rot_phase", INPUT, "rad", "direction of M_rot relative to the rotor angle", 0.0,
             bounds=fv.ANGLE_BOUNDS),
) + sum((_bearing_inputs(b) for b in BEARINGS), ()) + _outputs() + sum(
    (_bearing_envelope_outputs(b) for b in BEARINGS), ())

#: what FMI 3.0 can say and 2.0 cannot (the native FMI 3.0 FMU has it)
ARRAY_OUTPUTS = tuple(
    Variable(f"{b}.ball_loads", OUTPUT, "N", f"{b.replace('_', ' ')}: contact load of each ball (ball 1 first, 0 out "
             "of contact)", initial_dependencies=_EVERYTHING, dimension=f"{b}.n_balls") for b in BEARINGS)

_read_inputs = operator.itemgetter(*_INPUT_NAMES)
_read_conditions = tuple(operator.itemgetter(*(f"{b}.{c}" for c in _CONDITIONS)) for b in BEARINGS)
_RATIO_AT = tuple(comm.W_OUTPUTS + comm.OUTPUTS.index(f"{b}.minimum_load_ratio") for b in BEARINGS)
#: the outputs at the communication point (the others are the interval's)
_STATE_OUTPUTS = frozenset(core.two_bearing.kernel.ROTOR_COLUMNS) | {f"{b}.{n}" for b in BEARINGS
                                                              for n in core.two_bearing.kernel.BEARING_COLUMNS + ("f_vc",)}
_MODEL_STATE_FIELDS = ("state", "solver_steps", "extra_time", "speed", "totals", "clearances", "viscosities",
                       "inputs")
restored_floats = core.fmi_slave.restored_floats


class TwoBearingRotor(core.fmi_slave.SolverSteppedSlave):
    VARIABLES = VARIABLES
    ARRAY_OUTPUTS = ARRAY_OUTPUTS
    description = ("Rigid rotor (4 degrees of freedom: tilts and gyroscopic coupling) on two deep-groove ball "
                   "bearings (NSK 6002): Hertzian contact, clearance and varying compliance at each; static and "
                   "couple unbalance; fixed-step RK4 inside each doStep")
    default_experiment = core.fmi_slave.DefaultExperiment(start_time=0.0, stop_time=0.1, step_size=1e-4)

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
