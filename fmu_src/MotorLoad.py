"""MotorLoad FMU: the e-compressor drive that sets the rotor's speed.

Inertia, a PI speed controller with a torque limit following a speed
profile (constant, or a ramp), and the compressor's load torque; see the
core's ``motor`` module for the equations and the defaults (which start at,
and hold, 5500 rpm).
"""
from rotorbearing_fmu_loader import load_core

core = load_core(__file__)
motor = core.drive.motor
_PARAMETER_NAMES = core.interface.motor_load.PARAMETER_NAMES


class MotorLoad(core.fmi_slave.GuardedSlave):
    INTERFACE = core.interface.motor_load

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._model = None

    def _initialize(self):
        params = motor.MotorParameters(**{name: self._values[name] for name in _PARAMETER_NAMES})
        self._model = motor.MotorLoadModel(params, start_time=self.time, command=self._command())
        self._update_outputs(self.time)

    def _command(self):
        return self._values["speed_command"]      # checked (finite, in bounds) when it was set

    def _step_problem(self, step_size):
        p = self._model.params
        return core.stepping.step_count_problem(step_size, p.solver_step, p.max_solver_steps_per_step,
                                             "communicationStepSize")

    def _step(self, step_size):
        t0 = self.time
        command = self._command()
        self._model.advance(t0, step_size, command, self._values["bearing_torque"])
        self._update_outputs(t0 + step_size, command)

    def _update_outputs(self, t, command=None):
        command = self._command() if command is None else command
        omega, angle, alpha, torque, load = self._model.outputs(t, command, self._values["bearing_torque"])
        self._set_outputs(omega=omega, rotor_angle=angle, alpha=alpha, torque=torque, load_torque=load,
                          speed_rpm_out=omega / core.RPM)

    def _model_state(self):
        return None if self._model is None else [float(v) for v in self._model.state]

    def _restore_model_state(self, data):
        """Checked as motor_load.c's model_restored checks it (ValueError)."""
        self._check_model_presence(data is not None)
        if data is None:
            self._model = None
            return
        self._initialize()   # parameters come from the restored values, checked as at initialization
        state = core.stepping.restored_floats(data, len(self._model.state), "the drive's state is not valid")
        if abs(state[0]) > motor.DIVERGED_SPEED:
            raise ValueError("the drive's state is not valid")
        self._model.state[:] = state
        self._update_outputs(self.time)
