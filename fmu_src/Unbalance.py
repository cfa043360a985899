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
unbalance = core.drive.unbalance
_PARAMETER_NAMES = core.interface.unbalance.PARAMETER_NAMES


class Unbalance(core.fmi_slave.GuardedSlave):
    INTERFACE = core.interface.unbalance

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
