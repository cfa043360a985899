"""RotorBearing's variables: the rigid rotor on one ball bearing.

The rotor's own are declared here; the bearing's come from ``bearing_variables`` (no prefix: this
model's one bearing).  Value references come from the lock (``references``), not from the order here.
"""
from __future__ import annotations

from ..one_bearing import fmu_run, parameters as _parameters
from ..one_bearing.parameters import ROTOR_LEVEL, RotorBearingParameters
from . import references
from .bearing import ACCUMULATE_INTERVAL, FORCE, ball_loads, bearing_variables
from .variables import ACCELERATION_BOUNDS, ANGLE_BOUNDS, FORCE_BOUNDS, INPUT, OUTPUT, SPEED_BOUNDS, Variable, \
    parameters_of

NAME = "RotorBearing"
DESCRIPTION = ("Rigid rotor on a deep-groove ball bearing (NSK 6002): Hertzian contact, radial clearance, varying "
               "compliance, unbalance; fixed-step RK4 inside each doStep")
DEFAULT_EXPERIMENT = (0.0, 0.1, 1e-4)        # start, stop, communication step [s]
#: what the FMU's reference results replay (harness/engine/reference_results.py): a speed ramp through the
#: clearance into contact, an unbalance and a load turning half way
REFERENCE_EXPERIMENT = {"stop_time": 0.04, "step": 2e-4, "starts": {"radial_load": 8.0, "unbalance": 2e-6},
                        "inputs": {"omega": ((0.0, 600.0), (0.04, 700.0)), "alpha": ((0.0, 2500.0), (0.04, 2500.0)),
                                   "F_ext_y": ((0.0, 0.0), (0.02, 0.0), (0.04, 4.0))}}
#: the inputs, in the order of the core's Inputs
INPUTS = fmu_run.INPUTS
_ACCELERATION = FORCE + ("vx_start", "vy_start", "rotor_mass", "damping", "radial_load", "unbalance") + INPUTS
#: what the three-dimensional contact's outputs depend on at the start (with FORCE)
_AXIAL = FORCE + ("contact_model", "z_start", "groove_conformity", "inner_groove_conformity",
                  "outer_groove_conformity")
_AXIAL_ACCELERATION = _ACCELERATION + _AXIAL + ("vz_start", "axial_load", "axial_preload", "preload_spring_stiffness")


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
    Variable("F_ext_z", INPUT, "N", "external axial force fixed in space, along +z (contact_model 1)", 0.0,
             bounds=FORCE_BOUNDS),
    ACCUMULATE_INTERVAL,
    Variable("x", OUTPUT, "m", "rotor displacement along the radial load", initial_dependencies=("x_start",)),
    Variable("y", OUTPUT, "m", "rotor displacement across the radial load", initial_dependencies=("y_start",)),
    Variable("vx", OUTPUT, "m/s", "rotor velocity along the radial load", initial_dependencies=("vx_start",)),
    Variable("vy", OUTPUT, "m/s", "rotor velocity across the radial load", initial_dependencies=("vy_start",)),
    Variable("rotor_angle", OUTPUT, "rad", "rotor angle, the integral of omega (unwrapped)"),
    Variable("ax", OUTPUT, "m/s2", "rotor acceleration along the radial load (what an accelerometer on the "
             "rotor reads), eqs. 11 at the communication point", initial_dependencies=_ACCELERATION),
    Variable("ay", OUTPUT, "m/s2", "rotor acceleration across the radial load, eqs. 11 at the communication point",
             initial_dependencies=_ACCELERATION),
    Variable("z", OUTPUT, "m", "rotor axial displacement, along +z (0 with contact_model 0)",
             initial_dependencies=("z_start", "contact_model")),
    Variable("vz", OUTPUT, "m/s", "rotor axial velocity (0 with contact_model 0)",
             initial_dependencies=("vz_start", "contact_model")),
    Variable("az", OUTPUT, "m/s2", "rotor axial acceleration at the communication point (0 with contact_model 0)",
             initial_dependencies=_AXIAL_ACCELERATION),
    Variable("bearing_force_z", OUTPUT, "N", "axial restoring force of the balls on the rotor (acting as -F; 0 "
             "with contact_model 0)", initial_dependencies=_AXIAL),
    Variable("bearing_moment_x", OUTPUT, "N.m", "moment of the balls' forces on the inner ring about x, the tilt "
             "held (acting as -M; 0 with contact_model 0)", initial_dependencies=_AXIAL),
    Variable("bearing_moment_y", OUTPUT, "N.m", "moment of the balls' forces on the inner ring about y, the tilt "
             "held (acting as -M; 0 with contact_model 0)", initial_dependencies=_AXIAL),
    Variable("contact_angle_min", OUTPUT, "rad", "smallest contact angle of the loaded balls (0 with "
             "contact_model 0, or with no ball loaded)", initial_dependencies=_AXIAL),
    Variable("contact_angle_max", OUTPUT, "rad", "largest contact angle of the loaded balls (0 with "
             "contact_model 0, or with no ball loaded)", initial_dependencies=_AXIAL),
) + bearing_variables("", RotorBearingParameters(), tuple)   # its own names
_ARRAYS = (ball_loads("", tuple), Variable(
    "contact_angles", OUTPUT, "rad", "contact angle of each ball's line of contact (ball 1 first; 0 with "
    "contact_model 0)", initial_dependencies=_AXIAL, dimension="n_balls"))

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

#: the FMU's documentation page: what it is, its equations in brief, its sources and its limits
NOTES = {
    "summary": "A rigid rotor on one deep-groove ball bearing (NSK 6002 by default), two degrees of "
               "freedom (x along the radial load, y across it), integrated by fixed-step RK4 inside each doStep. "
               "The balls orbit with the cage, so the bearing's stiffness varies at the ball-pass "
               "(varying-compliance) frequency; with the radial internal clearance and the Hertzian "
               "contact this makes the response nonlinear. With contact_model = 1 the contact is three-"
               "dimensional (contact angles, the axial degree of freedom z, an axial load and a wave-spring "
               "preload).",
    "equations": [
        "m x'' + c x' + Σ_j K (x cos θ_j + y sin θ_j − γ)_+^1.5 cos θ_j = W + F_x(t)",
        "m y'' + c y' + Σ_j K (x cos θ_j + y sin θ_j − γ)_+^1.5 sin θ_j = F_y(t)",
        "θ_j = ω_cage t + 2π (j − 1) / N,   ω_cage = ω r_inner / (r_inner + r_outer)",
        "F_x, F_y: the inputs F_ext_x, F_ext_y (fixed in space) plus F_rot (fixed in the rotor), "
        "and the unbalance force unbalance·ω² along the rotor angle; W: the constant radial load, along +x",
        "K: Hertzian contact stiffness of a ball on both races; γ: the radial clearance "
        "(radial_clearance at reference_temperature, changed by the rings' thermal expansion at "
        "their operating temperatures; a negative γ is a preload)",
        "contact_model 1, the contact in three dimensions: ball j compressed by δ_j = √((A − γ + u_j)² + z²) − A, "
        "u_j = x cos θ_j + y sin θ_j, A = (2f − 1) D the grooves' curvature centres' distance; its load K δ_j^1.5 "
        "acts along the contact angle α_j = atan2(z, A − γ + u_j), radially and axially",
        "m z'' + c z' + Σ_j K δ_j^1.5 sin α_j = axial_load + axial_preload − preload_spring_stiffness·z + F_ext_z "
        "(contact_model 1; the tilt held, the balls' moment an output)",
        "interval outputs (over each communication step): vibration levels, contact pressure, "
        "friction torque (Palmgren), basic and modified rating life (ISO 281, a_ISO with the "
        "lubricant's viscosity ratio κ from ASTM D341 and Hamrock–Dowson film thickness)",
    ],
    "sources": [
        "Dynamic analysis of rotor–ball bearing system of air conditioning motor of electric vehicle "
        "(the model's equations 8–11 and its study case: NSK 6002, 5500 rpm, 9–11 balls)",
        "ISO 281:2007 (dynamic load rating, life, a_ISO), ISO 76:2006 (static load rating)",
        "ASTM D341-09 (viscosity against temperature); Hamrock and Dowson (1977), minimum film thickness",
        "Harris and Kotzalas, Rolling Bearing Analysis (Hertz contact, kinematics; the groove curvature centres "
        "of the three-dimensional contact)",
    ],
    "limits": [
        "contact_model 0 (the default, the paper's): radial plane only, no axial load, no contact angle change. "
        "contact_model 1: the axial degree of freedom and the contact angles; the rotor's tilt is held (its "
        "moment is a reaction), the balls' centrifugal force is left out (docs/bearing-3d.md gives its size), "
        "and surface faults are refused with it.",
        "Rigid rotor and housing; the bearing's own damping is a viscous coefficient.",
        "No ball–cage or ball–race slip; the cage turns at its kinematic speed.",
        "Ring fits (interference on shaft and housing) are not modelled in the clearance.",
        "Each doStep holds the inputs constant over the step (omega changes linearly with alpha).",
        "A communication step of more than max_solver_steps_per_step solver steps is refused.",
    ],
}
