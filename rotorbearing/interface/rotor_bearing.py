"""RotorBearing's variables: the rigid rotor on one ball bearing.

The rotor's own are declared here; the bearing's come from ``bearing_variables`` (no prefix: this
model's one bearing).  Value references come from the lock (``references``), not from the order here.
"""
from __future__ import annotations

from ..one_bearing import fmu_run, parameters as _parameters
from ..one_bearing.parameters import ROTOR_LEVEL, RotorBearingParameters
from . import references
from .bearing import FORCE, ball_loads, bearing_variables
from .variables import ACCELERATION_BOUNDS, ANGLE_BOUNDS, FORCE_BOUNDS, INPUT, OUTPUT, SPEED_BOUNDS, Variable, \
    parameters_of

NAME = "RotorBearing"
DESCRIPTION = ("Rigid rotor on a deep-groove ball bearing (NSK 6002): Hertzian contact, radial clearance, varying "
               "compliance, unbalance; fixed-step RK4 inside each doStep")
DEFAULT_EXPERIMENT = (0.0, 0.1, 1e-4)        # start, stop, communication step [s]
#: the inputs, in the order of the core's Inputs
INPUTS = fmu_run.INPUTS
_ACCELERATION = FORCE + ("vx_start", "vy_start", "rotor_mass", "damping", "radial_load", "unbalance") + INPUTS


ROTOR_PARAMETERS = parameters_of(RotorBearingParameters, only=tuple(n for n in ROTOR_LEVEL if n != "omega"))
_TABLE = ROTOR_PARAMETERS + (
    Variable("omega", INPUT, "rad/s", "rotor speed at the start of the step (the cage follows at "
             "omega*R_in/(R_in+R_out))", RotorBearingParameters().omega, bounds=SPEED_BOUNDS),
    Variable("alpha", INPUT, "rad/s2", "angular acceleration: over a step the speed is omega + alpha*t "
             "(0 holds the speed; a motor's alpha makes a ramp exact)", 0.0, bounds=ACCELERATION_BOUNDS),
    Variable("F_ext_x", INPUT, "N", "external force fixed in space, x component", 0.0, bounds=FORCE_BOUNDS),
    Variable("F_ext_y", INPUT, "N", "external force fixed in space, y component", 0.0, bounds=FORCE_BOUNDS),
    Variable("F_rot", INPUT, "N", "external force fixed in the rotor, amplitude", 0.0, bounds=FORCE_BOUNDS),
    Variable("F_rot_phase", INPUT, "rad",
             "direction of F_rot relative to the rotor angle (it acts along rotor_angle + F_rot_phase)", 0.0,
             bounds=ANGLE_BOUNDS),
    Variable("x", OUTPUT, "m", "rotor displacement along the radial load", initial_dependencies=("x_start",)),
    Variable("y", OUTPUT, "m", "rotor displacement across the radial load", initial_dependencies=("y_start",)),
    Variable("vx", OUTPUT, "m/s", "rotor velocity along the radial load", initial_dependencies=("vx_start",)),
    Variable("vy", OUTPUT, "m/s", "rotor velocity across the radial load", initial_dependencies=("vy_start",)),
    Variable("rotor_angle", OUTPUT, "rad", "rotor angle, the integral of omega (unwrapped)"),
    Variable("ax", OUTPUT, "m/s2", "rotor acceleration along the radial load (what an accelerometer on the "
             "rotor reads), eqs. 11 at the communication point", initial_dependencies=_ACCELERATION),
    Variable("ay", OUTPUT, "m/s2", "rotor acceleration across the radial load, eqs. 11 at the communication point",
             initial_dependencies=_ACCELERATION),
) + bearing_variables("", RotorBearingParameters(), tuple)   # its own names
_ARRAYS = (ball_loads("", tuple),)

#: its bearings' name prefixes: one, unprefixed
BEARING_PREFIXES = ("",)
REFERENCES = references.assign(NAME, [v.name for v in _TABLE], [a.name for a in _ARRAYS])
VARIABLES = references.in_reference_order(_TABLE, REFERENCES)
#: what FMI 3.0 can say and 2.0 cannot (the native FMI 3.0 FMU has it)
ARRAY_OUTPUTS = _ARRAYS
#: the model's parameters, as the core's dataclass names them (the speed is an input)
PARAMETER_NAMES = tuple(v.name for v in VARIABLES if v.causality == "parameter")
#: the parameters' ranges, as the model validates them: (lower, inclusive, upper, inclusive); (lowest, highest)
PARAMETER_RANGES = _parameters.RANGES
INTEGER_RANGES = _parameters.INTEGER_RANGES
