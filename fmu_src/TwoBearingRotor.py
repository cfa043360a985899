"""TwoBearingRotor FMU: a rigid rotor (4 degrees of freedom, tilts and gyroscopic coupling) on two
deep-groove ball bearings (NSK 6002 by default), each the paper's bearing at its own axial station.

A thin adapter over the model core's run (rotorbearing/two_bearing/fmu_run.py): the core's RK4
kernel runs inside each doStep in substeps of ``solver_step``, the last one shortened to land on the
communication point; inputs are held over the step.  Each bearing's parameters, envelope inputs and
outputs carry its prefix, ``bearing_a.`` or ``bearing_b.``.
"""
from rotorbearing_fmu_loader import load_core

core = load_core(__file__)


class TwoBearingRotor(core.fmi_slave.RunSlave):
    INTERFACE = core.interface.two_bearing_rotor
    RUN = core.two_bearing.fmu_run.TwoBearingRotorRun
