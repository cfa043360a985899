"""Unbalance FMU: the rotor's unbalance as a force for the RotorBearing FMU.

Given directly (kg.m) or as an ISO 21940-11 balance grade.  The force is
handed over in the rotor frame (F_rot, F_rot_phase: a slowly varying
amplitude and direction relative to the rotor angle, so the coupling error
does not grow with the rotation per communication step) and, for hosts that
wire fixed-frame forces, in the bearing's axes (F_x, F_y).  A couple
unbalance (kg.m2) is handed over the same way, as a moment in the rotor
frame (M_rot, M_rot_phase), for a rotor that tilts.  Outputs follow the
inputs at once (direct feedthrough).
"""
from rotorbearing_fmu_loader import load_core

core = load_core(__file__)
Variable = core.fmi_variables.Variable
INPUT, OUTPUT = core.fmi_variables.INPUT, core.fmi_variables.OUTPUT
unbalance = core.drive.unbalance

#: the couple's parameters: after the first outputs, so that no earlier value reference moves
_COUPLE = ("couple_unbalance", "couple_phase")
_PARAMETERS = core.fmi_variables.parameters_of(unbalance.UnbalanceParameters, exclude=_COUPLE)
_COUPLE_PARAMETERS = core.fmi_variables.parameters_of(unbalance.UnbalanceParameters, only=_COUPLE)
_FORCE_PARAMETERS = tuple(v.name for v in _PARAMETERS)    # what the force is computed from
_PARAMETER_NAMES = [v.name for v in _PARAMETERS + _COUPLE_PARAMETERS]
_ROTOR_FRAME = ("omega", "alpha")
_FIXED_FRAME = ("omega", "alpha", "rotor_angle")

VARIABLES = _PARAMETERS + (
    Variable("omega", INPUT, "rad/s", "rotor speed", 5500 * core.RPM, bounds=core.fmi_variables.SPEED_BOUNDS),
    Variable("alpha", INPUT, "rad/s2", "angular acceleration", 0.0, bounds=core.fmi_variables.ACCELERATION_BOUNDS),
    Variable("rotor_angle", INPUT, "rad", "rotor angle", 0.0, bounds=core.fmi_variables.ANGLE_BOUNDS),
    Variable("F_rot", OUTPUT, "N", "unbalance force amplitude, unbalance*sqrt(omega^4 + alpha^2)",
             initial_dependencies=_FORCE_PARAMETERS + _ROTOR_FRAME, output_dependencies=_ROTOR_FRAME),
    Variable("F_rot_phase", OUTPUT, "rad",
             "direction of the force relative to the rotor angle, phase - atan2(alpha, omega^2)",
             initial_dependencies=("phase",) + _ROTOR_FRAME, output_dependencies=_ROTOR_FRAME),
    Variable("F_x", OUTPUT, "N", "unbalance force in the bearing's x axis",
             initial_dependencies=_FORCE_PARAMETERS + _FIXED_FRAME, output_dependencies=_FIXED_FRAME),
    Variable("F_y", OUTPUT, "N", "unbalance force in the bearing's y axis",
             initial_dependencies=_FORCE_PARAMETERS + _FIXED_FRAME, output_dependencies=_FIXED_FRAME),
    Variable("unbalance_used", OUTPUT, "kg.m", "the unbalance in effect (given, or from the balance grade)",
             initial_dependencies=_FORCE_PARAMETERS),
) + _COUPLE_PARAMETERS + (
    Variable("M_rot", OUTPUT, "N.m", "couple unbalance moment amplitude, couple_unbalance*sqrt(omega^4 + alpha^2)",
             initial_dependencies=("couple_unbalance",) + _ROTOR_FRAME, output_dependencies=_ROTOR_FRAME),
    Variable("M_rot_phase", OUTPUT, "rad",
             "direction of the couple's force pair relative to the rotor angle, couple_phase - atan2(alpha, omega^2) "
             "(about the fixed axes My = M_rot*cos(rotor_angle + M_rot_phase), Mx = -M_rot*sin(...))",
             initial_dependencies=("couple_phase",) + _ROTOR_FRAME, output_dependencies=_ROTOR_FRAME),
)


class Unbalance(core.fmi_slave.GuardedSlave):
    VARIABLES = VARIABLES
    description = ("Rotor unbalance (kg.m, or an ISO 21940-11 balance grade) as a force in the rotor frame "
                   "(F_rot, F_rot_phase) and in the fixed frame (F_x, F_y), and a couple unbalance (kg.m2) as a "
                   "moment in the rotor frame (M_rot, M_rot_phase)")
    default_experiment = core.fmi_slave.DefaultExperiment(start_time=0.0, stop_time=0.01, step_size=1e-4)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._params = None

    def _initialize(self):
        self._params = unbalance.UnbalanceParameters(**{name: self._values[name] for name in _PARAMETER_NAMES})
        self._u = self._values["unbalance_used"] = self._params.effective_unbalance
        self._inputs_changed()

    def _inputs_changed(self):
        v = self._values
        amplitude, direction = unbalance.rotor_frame_force(self._u, self._params.phase, v["omega"], v["alpha"])
        v["F_rot"], v["F_rot_phase"] = amplitude, direction
        v["F_x"], v["F_y"] = unbalance.to_fixed_frame(amplitude, direction, v["rotor_angle"])
        v["M_rot"], v["M_rot_phase"] = unbalance.rotor_frame_moment(
            self._params.couple_unbalance, self._params.couple_phase, v["omega"], v["alpha"])

    def _step(self, step_size):
        pass    # algebraic: the outputs were updated when the inputs were set

    def _restore_model_state(self, data):
        if self._phase == "stepping" and self._fault is None:
            self._initialize()
