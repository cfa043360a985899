"""One ball bearing's FMU variables, described once for every rotor model that carries bearings.

``bearing_variables(prefix, defaults, depends)`` gives a bearing's parameters, its envelope inputs,
its own outputs and its calculated parameters, each name with ``prefix`` (``""`` for RotorBearing's
one bearing, ``"bearing_a."`` for a station of TwoBearingRotor).  What a rotor model says of its
bearing's displacement (RotorBearing's x and y, a station's x_s and y_s) it declares itself.

Initial dependencies are written in RotorBearing's names (the bearing's parameters and inputs
unprefixed, plus ``x_start``, ``y_start`` and ``omega``); ``depends`` turns them into the model's.
"""
from __future__ import annotations

from ..bearing import limits, parameters as bearing, run
from .variables import CALCULATED_PARAMETER, INPUT, OUTPUT, PARAMETER, Variable

#: what the balls' forces depend on (the start displacement and the bearing's contact)
FORCE = ("x_start", "y_start", "radial_clearance", "contact_stiffness", "n_balls", "defect_location",
         "defect_width", "defect_depth", "defect_angle", "outer_waviness_order", "outer_waviness_amplitude",
         "inner_waviness_order", "inner_waviness_amplitude", "ball_diameter", "inner_race_radius",
         "outer_race_radius")
GEOMETRY = ("n_balls", "ball_diameter", "inner_race_radius", "outer_race_radius")
#: what sets a contact's Hertzian shape beside the geometry: the grooves and the materials
HERTZ = ("groove_conformity", "inner_groove_conformity", "outer_groove_conformity", "ball_modulus", "ball_poisson",
         "ring_modulus", "ring_poisson")
#: what the rings' fits depend on (fits.py)
FITS = ("bore_diameter", "outside_diameter", "shaft_fit_interference", "shaft_bore_diameter", "shaft_modulus",
        "shaft_poisson", "shaft_thermal_expansion", "housing_fit_interference", "housing_outer_diameter",
        "housing_modulus", "housing_poisson", "housing_thermal_expansion", "ring_modulus", "ring_poisson")
CLEARANCE = ("radial_clearance", "reference_temperature", "thermal_expansion", "inner_race_radius",
             "ball_diameter", "inner_ring_temperature", "outer_ring_temperature") + FITS
VISCOSITY = ("lubricant_viscosity", "viscosity_40", "viscosity_100", "oil_temperature", "viscosity_factor")
#: the envelope inputs, in the order the models read them
CONDITIONS = run.CONDITIONS


#: the rotor models' input that gathers communication steps into one interval of the interval outputs
ACCUMULATE_INTERVAL = Variable(
    "accumulate_interval", INPUT, "", "0: the interval outputs cover this communication step (the default); 1: they "
    "cover it and the steps before it back to the last one taken with 0, as one interval (a container that steps "
    "the model at an inner step sets it to 0 on the first inner step of its own interval and 1 on the others); the "
    "lives and the friction energy do not depend on it", 0, integer=True, bounds=(0, 1))


def _labelled(prefix: str, text: str) -> str:
    return f"{prefix[:-1].replace('_', ' ')}: {text}" if prefix else text


def bearing_parameters(prefix: str, defaults) -> tuple[Variable, ...]:
    """The bearing's parameters (BallBearingParameters' fields), their starts from ``defaults``."""
    return tuple(Variable(prefix + name, PARAMETER, bearing.unit_of(name),
                          _labelled(prefix, bearing.doc_of(name)), getattr(defaults, name),
                          integer=name in bearing.INTEGER_RANGES)
                 for name in bearing.FIELDS)


def bearing_inputs(prefix: str) -> tuple[Variable, ...]:
    """The bearing's operating conditions, inputs held over a step."""
    texts = {
        "inner_ring_temperature": "temperature of the inner ring (and, averaged with the outer's, of the balls): "
                                  "sets the operating clearance",
        "outer_ring_temperature": "temperature of the outer ring: sets the operating clearance",
        "oil_temperature": "temperature of the oil in the bearing: sets the viscosity when viscosity_40 and "
                           "viscosity_100 give its curve",
    }
    temperatures = tuple(Variable(prefix + name, INPUT, "K", _labelled(prefix, text), 293.15,
                                  bounds=limits.TEMPERATURE_RANGE) for name, text in texts.items())
    return temperatures + (
        Variable(prefix + "viscosity_factor", INPUT, "", _labelled(prefix, "the refrigerant's dilution: the "
                 "oil-refrigerant mixture's viscosity over the pure oil's (1: no refrigerant dissolved)"), 1.0,
                 bounds=limits.VISCOSITY_FACTOR_RANGE),)


#: the bearing's own outputs: name -> (unit, description, initial dependencies in RotorBearing's names)
OUTPUTS = {
    "bearing_force_x": ("N", "restoring force of the balls on the rotor (acting as -F), x", FORCE),
    "bearing_force_y": ("N", "restoring force of the balls on the rotor (acting as -F), y", FORCE),
    "n_loaded_balls": ("", "number of balls in the load zone", FORCE),
    "max_ball_load": ("N", "largest single-ball contact load", FORCE),
    "cage_angle": ("rad", "cage angle, the integral of the cage speed (unwrapped)", ()),
    "f_vc": ("Hz", "varying-compliance (ball-passage) frequency at the current speed", ("omega", "n_balls",
             "inner_race_radius", "outer_race_radius")),
}
#: over the last communication interval, from every solver step of it
INTERVAL_OUTPUTS = {
    "x_mean": ("m", "mean of x over the last communication interval", ("x_start",)),
    "y_mean": ("m", "mean of y over the last communication interval", ("y_start",)),
    "x_p2p": ("m", "peak-to-peak of x over the last communication interval", ()),
    "y_p2p": ("m", "peak-to-peak of y over the last communication interval", ()),
    "displacement_rms": ("m", "vibration level: sqrt(mean((x - x_mean)^2 + (y - y_mean)^2)) over the last "
                              "communication interval", ()),
    "acceleration_rms": ("m/s2", "the same of the acceleration (what an accelerometer reads) over the last "
                                 "interval", ()),
    "max_ball_load_peak": ("N", "largest ball load in the last communication interval", FORCE),
    "max_contact_pressure": ("Pa", "largest Hertzian contact pressure in the last interval (most loaded ball, more "
                                   "stressed race)", FORCE + HERTZ),
    "friction_torque": ("N.m", "bearing friction torque (Palmgren: viscous + load terms), mean over the last "
                               "interval", ()),
    "power_loss": ("W", "friction power, mean of torque x speed over the last interval", ()),
    "energy_loss": ("J", "friction energy since the start", ()),
    "l10_life": ("h", "ISO 281 basic rating life from the load history so far (cube mean per revolution of the "
                      "radial load, or of ISO 281's P = X Fr + Y Fa where the contact carries an axial force) and "
                      "the mean speed", ()),
    "friction_torque_step": ("N.m", "friction torque, mean over the last communication step alone, whatever "
                                    "accumulate_interval (friction_torque when it is 0): the load a drive coupled at "
                                    "this step takes", ()),
}
ENVELOPE_OUTPUTS = {
    "operating_clearance": ("m", "radial clearance gamma at the ring temperatures of the last step (negative: a "
                                 "preload, every ball in contact)", CLEARANCE),
    "fit_clearance_reduction": ("m", "what the rings' interference fits take from the radial clearance at the ring "
                                     "temperatures of the last step (Lame: the inner raceway's growth and the outer's "
                                     "shrinking, halved; operating_clearance includes it)", CLEARANCE),
    "shaft_fit_pressure": ("Pa", "contact pressure of the inner ring's fit on the shaft at the inner ring's temperature "
                                 "of the last step (0: no fit)", CLEARANCE),
    "housing_fit_pressure": ("Pa", "contact pressure of the outer ring's fit in the housing at the outer ring's "
                                   "temperature of the last step (0: no fit, or the fit is lost and the ring may "
                                   "creep)", CLEARANCE),
    "operating_viscosity": ("m2/s", "kinematic viscosity of the oil in the bearing over the last step (ASTM D341 "
                                    "at oil_temperature, or lubricant_viscosity; times viscosity_factor)", VISCOSITY),
    "film_thickness": ("m", "smallest Hamrock-Dowson minimum film thickness of the last interval, at the most "
                            "loaded ball's inner-race contact", FORCE + VISCOSITY + HERTZ),
    "lambda_ratio": ("", "film_thickness over surface_roughness (below 1: boundary lubrication, 1 to 3: mixed, "
                         "above 3: full film)", FORCE + VISCOSITY + HERTZ),
    "viscosity_ratio": ("", "ISO 281's kappa = nu/nu1 at the last interval's mean speed", VISCOSITY + ("omega",)),
    "life_modification_factor": ("", "ISO 281's a_ISO of the last interval (kappa limited to [0.1, 4], a_ISO to "
                                     "50)", FORCE + VISCOSITY + ("omega",)),
    "l10m_life": ("h", "ISO 281 modified rating life L10m from the history so far: each interval's a_ISO and load, "
                       "summed by Palmgren-Miner", ()),
    "minimum_load_ratio": ("", "the last interval's mean radial bearing load over the minimum load F_rm = 0.025 "
                               "(nu n/1000)^(2/3) (d_m/100)^2 kN; below 1 the balls risk skidding",
                           FORCE + VISCOSITY + ("omega",)),
    "l10r_life": ("h", "ISO/TS 16281 reference rating life L10r from the balls' loads and contact angles at every "
                       "solver step so far: each race's damage per revolution averaged (Palmgren-Miner), the "
                       "races combined by Lundberg-Palmgren", ()),
    "l10rm_life": ("h", "modified reference rating life L10rm: l10r_life with each interval's a_ISO "
                        "(life_modification_factor), summed by Palmgren-Miner", ()),
}
#: what the bearing computes from its parameters once (FMI's calculated parameters)
CALCULATED = {
    "dynamic_load_rating_used": ("N", "basic dynamic load rating C the life uses: dynamic_load_rating, or by ISO 281 "
                                      "from the geometry when that is 0", GEOMETRY + ("dynamic_load_rating",)),
    "static_load_rating_used": ("N", "basic static load rating C0 the friction and the fatigue load limit use: "
                                     "static_load_rating, or by ISO 76 from the geometry when that is 0",
                                GEOMETRY + ("static_load_rating",)),
    "fatigue_load_limit_used": ("N", "fatigue load limit C_u of a_ISO: fatigue_load_limit, or C0/22 (ISO 281 "
                                     "Annex B) when that is 0",
                                GEOMETRY + ("static_load_rating", "fatigue_load_limit")),
}


def _declared(prefix, table, causality, depends):
    return tuple(Variable(prefix + name, causality, unit, _labelled(prefix, text), integer=name == "n_loaded_balls",
                          initial_dependencies=depends(names))
                 for name, (unit, text, names) in table.items())


def bearing_outputs(prefix: str, depends, only=None) -> tuple[Variable, ...]:
    """The bearing's outputs of ``only`` (OUTPUTS, INTERVAL_OUTPUTS, ENVELOPE_OUTPUTS; all by default)."""
    tables = only or (OUTPUTS, INTERVAL_OUTPUTS, ENVELOPE_OUTPUTS)
    return sum((_declared(prefix, table, OUTPUT, depends) for table in tables), ())


def bearing_calculated(prefix: str, depends) -> tuple[Variable, ...]:
    return _declared(prefix, CALCULATED, CALCULATED_PARAMETER, depends)


def ball_loads(prefix: str, depends) -> Variable:
    """FMI 3.0's array of every ball's load, sized by the bearing's n_balls."""
    return Variable(prefix + "ball_loads", OUTPUT, "N", _labelled(prefix, "contact load of each ball (ball 1 first, "
                    "0 out of contact)"), initial_dependencies=depends(FORCE), dimension=prefix + "n_balls")


def bearing_variables(prefix: str, defaults, depends) -> tuple[Variable, ...]:
    """Every scalar variable of one bearing: parameters, inputs, outputs, calculated parameters."""
    return (bearing_parameters(prefix, defaults) + bearing_inputs(prefix) + bearing_outputs(prefix, depends)
            + bearing_calculated(prefix, depends))
