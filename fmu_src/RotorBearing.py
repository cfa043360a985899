"""RotorBearing FMU: a rigid rotor on a deep-groove ball bearing (NSK 6002).

A thin adapter over the model core's run (rotorbearing/one_bearing/fmu_run.py): the core's RK4
kernel runs inside each doStep, in substeps of ``solver_step``, the last one shortened to land on
the communication point.  Inputs are held over the step.
"""
from rotorbearing_fmu_loader import load_core

core = load_core(__file__)


class RotorBearing(core.fmi_slave.RunSlave):
    INTERFACE = core.interface.rotor_bearing
    RUN = core.one_bearing.fmu_run.RotorBearingRun
