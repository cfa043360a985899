"""TwoBearingRotor's variables: the rigid rotor (four degrees of freedom) on two ball bearings.

The rotor's own are declared here; each bearing's come from ``bearing_variables`` with its prefix,
``bearing_a.`` or ``bearing_b.``, plus its station's displacement and acceleration.  Value references
come from the lock (``references``), not from the order here.
"""
from __future__ import annotations

from ..bearing import parameters as _bearing
from ..two_bearing import fmu_run, parameters as _parameters
from ..two_bearing.parameters import BEARING_FIELDS, BEARINGS, TwoBearingRotorParameters, default_bearing, \
    default_omega
from . import references
from .bearing import ACCUMULATE_INTERVAL, CONDITIONS, ball_loads, bearing_variables
from .variables import ACCELERATION_BOUNDS, ANGLE_BOUNDS, FORCE_BOUNDS, INPUT, OUTPUT, SPEED_BOUNDS, Variable, \
    parameters_of

NAME = "TwoBearingRotor"
DESCRIPTION = ("Rigid rotor (4 degrees of freedom: tilts and gyroscopic coupling) on two deep-groove ball bearings "
               "(NSK 6002): Hertzian contact, clearance and varying compliance at each; static and couple "
               "unbalance; fixed-step RK4 inside each doStep")
DEFAULT_EXPERIMENT = (0.0, 0.1, 1e-4)        # start, stop, communication step [s]
#: what the FMU's reference results replay (harness/engine/reference_results.py): a speed ramp, the load off
#: the centre, a couple unbalance
REFERENCE_EXPERIMENT = {"stop_time": 0.04, "step": 2e-4,
                        "starts": {"radial_load": 8.0, "load_position": 0.01, "couple_unbalance": 1e-7},
                        "inputs": {"omega": ((0.0, 600.0), (0.04, 700.0)), "alpha": ((0.0, 2500.0), (0.04, 2500.0))}}
#: the inputs, in the order the model reads them
INPUTS = fmu_run.INPUTS

ROTOR_PARAMETERS = parameters_of(TwoBearingRotorParameters, exclude=BEARINGS)
PARAMETER_NAMES = tuple(v.name for v in ROTOR_PARAMETERS) + tuple(f"{b}.{n}" for b in BEARINGS
                                                                   for n in BEARING_FIELDS)
#: an output at the start depends on the parameters and inputs (a coarse but true list: every one of them)
_EVERYTHING = PARAMETER_NAMES + INPUTS + tuple(f"{b}.{c}" for b in BEARINGS for c in CONDITIONS)


def _depends(bearing: str):
    """A bearing's dependencies in this model's names: its own parameters exactly, anything more coarsely."""
    def depends(names):
        if not names:
            return ()
        if all(n in BEARING_FIELDS for n in names):
            return tuple(f"{bearing}.{n}" for n in names)
        return _EVERYTHING
    return depends


def _everything(names):
    return _EVERYTHING if names else ()


def _station(bearing: str) -> tuple[Variable, ...]:
    """Where a bearing's station is and how it accelerates (x_s = x + z tilt_y, y_s = y - z tilt_x)."""
    label = bearing.replace("_", " ")
    texts = {
        "x": ("m", "displacement of the bearing's station along the radial load (x + z*tilt_y)"),
        "y": ("m", "displacement of the bearing's station across the radial load (y - z*tilt_x)"),
        "ax": ("m/s2", "acceleration of its station along the radial load (an accelerometer at the bearing)"),
        "ay": ("m/s2", "acceleration of its station across the radial load"),
    }
    return tuple(Variable(f"{bearing}.{name}", OUTPUT, unit, f"{label}: {text}", initial_dependencies=_EVERYTHING)
                 for name, (unit, text) in texts.items())


_ROTOR_OUTPUTS = {
    "x": ("m", "displacement of the rotor's centre of mass along the radial load", _EVERYTHING),
    "y": ("m", "displacement of the rotor's centre of mass across the radial load", _EVERYTHING),
    "vx": ("m/s", "velocity of the centre along the radial load", _EVERYTHING),
    "vy": ("m/s", "velocity of the centre across the radial load", _EVERYTHING),
    "tilt_x": ("rad", "tilt of the rotor about x", _EVERYTHING),
    "tilt_y": ("rad", "tilt of the rotor about y", _EVERYTHING),
    "tilt_rate_x": ("rad/s", "tilt rate about x", _EVERYTHING),
    "tilt_rate_y": ("rad/s", "tilt rate about y", _EVERYTHING),
    "rotor_angle": ("rad", "rotor angle, the integral of omega (unwrapped)", ()),
    "ax": ("m/s2", "acceleration of the centre along the radial load", _EVERYTHING),
    "ay": ("m/s2", "acceleration of the centre across the radial load", _EVERYTHING),
    "friction_torque": ("N.m", "the rotor's friction torque: both bearings', mean over the last interval (what "
                               "MotorLoad takes as bearing_torque)", ()),
    "power_loss": ("W", "both bearings' friction power over the last interval", ()),
    "energy_loss": ("J", "both bearings' friction energy since the start", ()),
    "friction_torque_step": ("N.m", "both bearings' friction torque over the last communication step alone, "
                                    "whatever accumulate_interval (friction_torque when it is 0): the load a drive "
                                    "coupled at this step takes", ()),
}

_TABLE = ROTOR_PARAMETERS + (
    Variable("omega", INPUT, "rad/s", "rotor speed at the start of the step (each cage follows at "
             "omega*R_in/(R_in+R_out) of its bearing)", default_omega(), bounds=SPEED_BOUNDS),
    Variable("alpha", INPUT, "rad/s2", "angular acceleration: over a step the speed is omega + alpha*t", 0.0,
             bounds=ACCELERATION_BOUNDS),
    Variable("F_ext_x", INPUT, "N", "external force fixed in space at load_position, x component", 0.0,
             bounds=FORCE_BOUNDS),
    Variable("F_ext_y", INPUT, "N", "external force fixed in space at load_position, y component", 0.0,
             bounds=FORCE_BOUNDS),
    Variable("F_rot", INPUT, "N", "external force fixed in the rotor at unbalance_position, amplitude (the "
             "Unbalance FMU's static unbalance)", 0.0, bounds=FORCE_BOUNDS),
    Variable("F_rot_phase", INPUT, "rad", "direction of F_rot relative to the rotor angle", 0.0,
             bounds=ANGLE_BOUNDS),
    Variable("M_rot", INPUT, "N.m", "external moment fixed in the rotor, amplitude (the Unbalance FMU's couple "
             "unbalance): a moment vector My = M cos(rotor_angle + M_rot_phase), Mx = -M sin(...)", 0.0,
             bounds=FORCE_BOUNDS),
    Variable("M_rot_phase", INPUT, "rad", "direction of M_rot relative to the rotor angle", 0.0,
             bounds=ANGLE_BOUNDS),
    ACCUMULATE_INTERVAL,
) + tuple(Variable(name, OUTPUT, unit, text, initial_dependencies=deps)
          for name, (unit, text, deps) in _ROTOR_OUTPUTS.items()) + sum(
    (bearing_variables(f"{b}.", default_bearing(), _depends(b)) + _station(b) for b in BEARINGS), ())
_ARRAYS = tuple(ball_loads(f"{b}.", _everything) for b in BEARINGS)

#: its bearings' name prefixes, one per station
BEARING_PREFIXES = tuple(f"{b}." for b in BEARINGS)
REFERENCES = references.assign(NAME, [v.name for v in _TABLE], [a.name for a in _ARRAYS])
VARIABLES = references.in_reference_order(_TABLE, REFERENCES)
#: what FMI 3.0 can say and 2.0 cannot (the native FMI 3.0 FMU has it)
ARRAY_OUTPUTS = _ARRAYS
#: the parameters' ranges, as the model validates them (each bearing's by its own fields'): (lower, inclusive,
#: upper, inclusive); (lowest, highest)
PARAMETER_RANGES = {**_parameters.RANGES, **{f"{b}.{n}": r for b in BEARINGS for n, r in _bearing.RANGES.items()}}
INTEGER_RANGES = {**_parameters.INTEGER_RANGES, **{f"{b}.{n}": r for b in BEARINGS
                                                  for n, r in _bearing.INTEGER_RANGES.items()}}

#: the FMU's documentation page: what it is, its equations in brief, its sources and its limits
NOTES = {
    "summary": "A rigid rotor on two deep-groove ball bearings (NSK 6002 by default) at the axial stations "
               "bearing_a_position and bearing_b_position, four degrees of freedom: the centre of mass x, y and "
               "the tilts about x and y, with the gyroscopic coupling of the polar inertia at speed. Each "
               "bearing is RotorBearing's (Hertzian contact, clearance, varying compliance with its own cage, "
               "faults, operating envelope) with its own parameters, prefixed bearing_a. and bearing_b.",
    "equations": [
        "station s at axial position z_s: x_s = x + z_s θ_y,  y_s = y − z_s θ_x",
        "m x'' = W + F_x(t) − Σ_s [c_s x_s' + Σ_j K_s (x_s cos θ_sj + y_s sin θ_sj − γ_s)_+^1.5 cos θ_sj]",
        "m y'' = F_y(t) − Σ_s [c_s y_s' + Σ_j K_s (x_s cos θ_sj + y_s sin θ_sj − γ_s)_+^1.5 sin θ_sj]",
        "I_t θ_x'' = M_x − I_p ω θ_y',   I_t θ_y'' = M_y + I_p ω θ_x'",
        "M_y = Σ z f_x,  M_x = −Σ z f_y over the forces f at their stations (bearings, load at "
        "load_position, static unbalance and F_rot at unbalance_position), plus the couple unbalance's "
        "moment couple_unbalance·ω² and M_rot, turning with the rotor",
        "interval outputs per bearing (over each communication step), as RotorBearing's; "
        "friction_torque, power_loss, energy_loss: the two bearings' sums",
    ],
    "sources": [
        "Dynamic analysis of rotor–ball bearing system of air conditioning motor of electric vehicle "
        "(each bearing: its equations 8–11)",
        "Genta, Dynamics of Rotating Systems (rigid rotor on two supports, gyroscopic moments)",
        "ISO 281:2007, ISO 76:2006, ASTM D341-09, Hamrock and Dowson (1977), as RotorBearing",
    ],
    "limits": [
        "Rigid rotor: no shaft bending; small tilts (linear kinematics of the stations).",
        "Each bearing carries radial load only: no axial load, no moment stiffness of a single bearing.",
        "No ball–cage or ball–race slip; each cage turns at its kinematic speed.",
        "Each doStep holds the inputs constant over the step (omega changes linearly with alpha).",
        "A communication step of more than max_solver_steps_per_step solver steps is refused.",
    ],
}
