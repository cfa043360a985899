"""RotorBearing FMU: a rigid rotor on a deep-groove ball bearing (NSK 6002).

A thin adapter over the model core: the core's RK4 kernel runs inside each
doStep, in substeps of ``solver_step``, the last one shortened to land on
the communication point.  Inputs are held over the step.
"""
import math
import operator

from rotorbearing_fmu_loader import load_core

core = load_core(__file__)
fv = core.fmi_variables
Variable = fv.Variable
INPUT, OUTPUT = fv.INPUT, fv.OUTPUT
_parameters = core.one_bearing.parameters
_limits = core.bearing.limits

#: the operating envelope's parameters (and the step limit): after the first outputs, so that no earlier
#: value reference moves
_ENVELOPE = ("reference_temperature", "thermal_expansion", "viscosity_40", "viscosity_100", "surface_roughness",
             "pressure_viscosity_coefficient", "lubricant_density", "contamination_factor", "fatigue_load_limit")
#: the model parameters, as the core's dataclass defines them (the speed is an input)
_LATER = _ENVELOPE + ("max_solver_steps_per_step",)
_PARAMETERS = core.fmi_variables.parameters_of(core.RotorBearingParameters, exclude=("omega",) + _LATER)
_ENVELOPE_PARAMETERS = core.fmi_variables.parameters_of(core.RotorBearingParameters, only=_LATER)
_PARAMETER_NAMES = [v.name for v in _PARAMETERS + _ENVELOPE_PARAMETERS]
CALCULATED = fv.CALCULATED_PARAMETER
_FORCE_DEPS = ("x_start", "y_start", "radial_clearance", "contact_stiffness", "n_balls", "defect_location",
               "defect_width", "defect_depth", "defect_angle", "outer_waviness_order", "outer_waviness_amplitude",
               "inner_waviness_order", "inner_waviness_amplitude", "ball_diameter", "inner_race_radius",
               "outer_race_radius")
_GEOMETRY = ("n_balls", "ball_diameter", "inner_race_radius", "outer_race_radius")
_CLEARANCE_DEPS = ("radial_clearance", "reference_temperature", "thermal_expansion", "inner_race_radius",
                   "ball_diameter", "inner_ring_temperature", "outer_ring_temperature")
_VISCOSITY_DEPS = ("lubricant_viscosity", "viscosity_40", "viscosity_100", "oil_temperature", "viscosity_factor")
_ACCEL_DEPS = _FORCE_DEPS + ("vx_start", "vy_start", "rotor_mass", "damping", "radial_load", "unbalance", "omega",
                             "alpha", "F_ext_x", "F_ext_y", "F_rot", "F_rot_phase")

VARIABLES = _PARAMETERS + (
    Variable("omega", INPUT, "rad/s", "rotor speed at the start of the step (the cage follows at "
             "omega*R_in/(R_in+R_out))", core.RotorBearingParameters().omega, bounds=fv.SPEED_BOUNDS),
    Variable("alpha", INPUT, "rad/s2", "angular acceleration: over a step the speed is omega + alpha*t "
             "(0 holds the speed; a motor's alpha makes a ramp exact)", 0.0, bounds=fv.ACCELERATION_BOUNDS),
    Variable("F_ext_x", INPUT, "N", "external force fixed in space, x component", 0.0, bounds=fv.FORCE_BOUNDS),
    Variable("F_ext_y", INPUT, "N", "external force fixed in space, y component", 0.0, bounds=fv.FORCE_BOUNDS),
    Variable("F_rot", INPUT, "N", "external force fixed in the rotor, amplitude", 0.0, bounds=fv.FORCE_BOUNDS),
    Variable("F_rot_phase", INPUT, "rad",
             "direction of F_rot relative to the rotor angle (it acts along rotor_angle + F_rot_phase)", 0.0,
             bounds=fv.ANGLE_BOUNDS),
    Variable("x", OUTPUT, "m", "rotor displacement along the radial load", initial_dependencies=("x_start",)),
    Variable("y", OUTPUT, "m", "rotor displacement across the radial load", initial_dependencies=("y_start",)),
    Variable("vx", OUTPUT, "m/s", "rotor velocity along the radial load", initial_dependencies=("vx_start",)),
    Variable("vy", OUTPUT, "m/s", "rotor velocity across the radial load", initial_dependencies=("vy_start",)),
    Variable("bearing_force_x", OUTPUT, "N", "restoring force of the balls on the rotor (acting as -F), x",
             initial_dependencies=_FORCE_DEPS),
    Variable("bearing_force_y", OUTPUT, "N", "restoring force of the balls on the rotor (acting as -F), y",
             initial_dependencies=_FORCE_DEPS),
    Variable("n_loaded_balls", OUTPUT, "", "number of balls in the load zone", integer=True,
             initial_dependencies=_FORCE_DEPS),
    Variable("max_ball_load", OUTPUT, "N", "largest single-ball contact load", initial_dependencies=_FORCE_DEPS),
    Variable("rotor_angle", OUTPUT, "rad", "rotor angle, the integral of omega (unwrapped)"),
    Variable("cage_angle", OUTPUT, "rad", "cage angle, the integral of the cage speed (unwrapped)"),
    Variable("f_vc", OUTPUT, "Hz", "varying-compliance (ball-passage) frequency at the current speed",
             initial_dependencies=("omega", "n_balls", "inner_race_radius", "outer_race_radius")),
    # over the last communication interval, from every solver step of it
    Variable("x_mean", OUTPUT, "m", "mean of x over the last communication interval", initial_dependencies=("x_start",)),
    Variable("y_mean", OUTPUT, "m", "mean of y over the last communication interval", initial_dependencies=("y_start",)),
    Variable("x_p2p", OUTPUT, "m", "peak-to-peak of x over the last communication interval"),
    Variable("y_p2p", OUTPUT, "m", "peak-to-peak of y over the last communication interval"),
    Variable("displacement_rms", OUTPUT, "m",
             "vibration level: sqrt(mean((x - x_mean)^2 + (y - y_mean)^2)) over the last communication interval"),
    Variable("acceleration_rms", OUTPUT, "m/s2",
             "the same of the rotor's acceleration (what an accelerometer reads) over the last interval"),
    Variable("max_ball_load_peak", OUTPUT, "N", "largest ball load in the last communication interval",
             initial_dependencies=_FORCE_DEPS),
    Variable("max_contact_pressure", OUTPUT, "Pa",
             "largest Hertzian contact pressure in the last interval (most loaded ball, more stressed race)",
             initial_dependencies=_FORCE_DEPS + ("groove_conformity",)),
    Variable("friction_torque", OUTPUT, "N.m",
             "bearing friction torque (Palmgren: viscous + load terms), mean over the last interval"),
    Variable("power_loss", OUTPUT, "W", "friction power, mean of torque x speed over the last interval"),
    Variable("energy_loss", OUTPUT, "J", "friction energy since the start"),
    Variable("l10_life", OUTPUT, "h",
             "ISO 281 basic rating life from the load history so far (cube mean per revolution) and the mean speed"),
    Variable("ax", OUTPUT, "m/s2", "rotor acceleration along the radial load (what an accelerometer on the "
             "rotor reads), eqs. 11 at the communication point", initial_dependencies=_ACCEL_DEPS),
    Variable("ay", OUTPUT, "m/s2", "rotor acceleration across the radial load, eqs. 11 at the communication point",
             initial_dependencies=_ACCEL_DEPS),
) + _ENVELOPE_PARAMETERS + (
    # -- the bearing in its operating envelope
    Variable("dynamic_load_rating_used", CALCULATED, "N", "basic dynamic load rating C the life uses: "
             "dynamic_load_rating, or by ISO 281 from the geometry when that is 0",
             initial_dependencies=_GEOMETRY + ("dynamic_load_rating",)),
    Variable("static_load_rating_used", CALCULATED, "N", "basic static load rating C0 the friction and the fatigue "
             "load limit use: static_load_rating, or by ISO 76 from the geometry when that is 0",
             initial_dependencies=_GEOMETRY + ("static_load_rating",)),
    Variable("fatigue_load_limit_used", CALCULATED, "N", "fatigue load limit C_u of a_ISO: fatigue_load_limit, or "
             "C0/22 (ISO 281 Annex B) when that is 0",
             initial_dependencies=_GEOMETRY + ("static_load_rating", "fatigue_load_limit")),
    Variable("inner_ring_temperature", INPUT, "K", "temperature of the inner ring (and, averaged with the outer's, "
             "of the balls): sets the operating clearance", 293.15, bounds=_limits.TEMPERATURE_RANGE),
    Variable("outer_ring_temperature", INPUT, "K", "temperature of the outer ring: sets the operating clearance",
             293.15, bounds=_limits.TEMPERATURE_RANGE),
    Variable("oil_temperature", INPUT, "K", "temperature of the oil in the bearing: sets the viscosity when "
             "viscosity_40 and viscosity_100 give its curve", 293.15, bounds=_limits.TEMPERATURE_RANGE),
    Variable("viscosity_factor", INPUT, "", "the refrigerant's dilution: the oil-refrigerant mixture's viscosity "
             "over the pure oil's (1: no refrigerant dissolved)", 1.0, bounds=_limits.VISCOSITY_FACTOR_RANGE),
    Variable("operating_clearance", OUTPUT, "m", "radial clearance gamma at the ring temperatures of the last step "
             "(negative: a preload, every ball in contact)", initial_dependencies=_CLEARANCE_DEPS),
    Variable("operating_viscosity", OUTPUT, "m2/s", "kinematic viscosity of the oil in the bearing over the last "
             "step (ASTM D341 at oil_temperature, or lubricant_viscosity; times viscosity_factor)",
             initial_dependencies=_VISCOSITY_DEPS),
    Variable("film_thickness", OUTPUT, "m", "smallest Hamrock-Dowson minimum film thickness of the last interval, "
             "at the most loaded ball's inner-race contact", initial_dependencies=_FORCE_DEPS + _VISCOSITY_DEPS),
    Variable("lambda_ratio", OUTPUT, "", "film_thickness over surface_roughness (below 1: boundary lubrication, "
             "1 to 3: mixed, above 3: full film)", initial_dependencies=_FORCE_DEPS + _VISCOSITY_DEPS),
    Variable("viscosity_ratio", OUTPUT, "", "ISO 281's kappa = nu/nu1 at the last interval's mean speed",
             initial_dependencies=_VISCOSITY_DEPS + ("omega",)),
    Variable("life_modification_factor", OUTPUT, "", "ISO 281's a_ISO of the last interval (kappa limited to "
             "[0.1, 4], a_ISO to 50)", initial_dependencies=_FORCE_DEPS + _VISCOSITY_DEPS + ("omega",)),
    Variable("l10m_life", OUTPUT, "h", "ISO 281 modified rating life L10m from the history so far: each interval's "
             "a_ISO and load, summed by Palmgren-Miner"),
    Variable("minimum_load_ratio", OUTPUT, "", "the last interval's mean radial bearing load over the minimum load "
             "F_rm = 0.025 (nu n/1000)^(2/3) (d_m/100)^2 kN; below 1 the balls risk skidding",
             initial_dependencies=_FORCE_DEPS + _VISCOSITY_DEPS + ("omega",)),
)


#: what FMI 3.0 can say and 2.0 cannot (the native FMI 3.0 FMU has it)
ARRAY_OUTPUTS = (
    Variable("ball_loads", OUTPUT, "N", "contact load of each ball (ball 1 first, 0 out of contact)",
             initial_dependencies=_FORCE_DEPS, dimension="n_balls"),
)


_INPUT_NAMES = ("omega", "alpha", "F_ext_x", "F_ext_y", "F_rot", "F_rot_phase")   # as _model_state lists them
_read_inputs = operator.itemgetter(*_INPUT_NAMES)
_read_conditions = operator.itemgetter("inner_ring_temperature", "outer_ring_temperature", "oil_temperature",
                                       "viscosity_factor")
_MINIMUM_LOAD_RATIO_AT = core.one_bearing.fmu_step.W_OUTPUTS + core.one_bearing.fmu_step.OUTPUTS.index("minimum_load_ratio")
_MODEL_STATE_FIELDS = ("state", "solver_steps", "extra_time", "speed", "totals", "clearance", "viscosity", "inputs")
restored_floats = core.fmi_slave.restored_floats


class RotorBearing(core.fmi_slave.SolverSteppedSlave):
    VARIABLES = VARIABLES
    ARRAY_OUTPUTS = ARRAY_OUTPUTS
    description = ("Rigid rotor on a deep-groove ball bearing (NSK 6002): Hertzian contact, radial "
                   "clearance, varying compliance, unbalance; fixed-step RK4 inside each doStep")
    default_experiment = core.fmi_slave.DefaultExperiment(start_time=0.0, stop_time=0.1, step_size=1e-4)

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
