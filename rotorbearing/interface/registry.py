"""The models the project builds into FMUs, one entry each: the one list that the build
(build_fmu.py), the native build, the C variable tables, the variable reference (docs/variables.md),
the harness and the tests read.  A model is its own files (its core package in rotorbearing/, its
interface module here, its slave fmu_src/<name>.py, its C model fmu_src/native/<native>.c and .h)
and its entry here; see docs/architecture.md."""
from __future__ import annotations

import importlib
from dataclasses import dataclass
from pathlib import Path

#: where the slave scripts are, in a source checkout
FMU_SRC = Path(__file__).resolve().parents[2] / "fmu_src"


@dataclass(frozen=True)
class Model:
    name: str                       # the FMU's model identifier, and the slave class in fmu_src/<name>.py
    interface_module: str           # its variables: rotorbearing/interface/<interface_module>.py
    native: str | None              # the C model's file stem in fmu_src/native/ (None: no native FMU)
    native_extras: tuple = ()       # what its C file needs beyond the files every native model has

    @property
    def slave_script(self) -> Path:
        return FMU_SRC / f"{self.name}.py"

    @property
    def interface(self):
        """The model's interface module: NAME, DESCRIPTION, DEFAULT_EXPERIMENT, VARIABLES, ARRAY_OUTPUTS,
        REFERENCES."""
        return importlib.import_module(f"{__package__}.{self.interface_module}")


def c_pair(*stems: str) -> tuple[str, ...]:
    """Each C stem's source and header, in fmu_src/native/'s rooms."""
    return tuple(f"{stem}.{ext}" for stem in stems for ext in "ch")


#: one ball bearing in C: its contact, faults and kinematics, its envelope, its run and interval outputs
BEARING_C = c_pair("contact", "faults", "kinematics", "envelope", "bearing_run", "interval_outputs")

MODELS = (
    Model("RotorBearing", "rotor_bearing", "rotor_bearing", BEARING_C + c_pair("contact_3d", "one_bearing_kernel",
                                                                            "one_bearing_kernel_3d", "static_contact")),
    Model("MotorLoad", "motor_load", "motor_load", c_pair("drive")),
    Model("Unbalance", "unbalance", "unbalance", c_pair("drive")),
    Model("TwoBearingRotor", "two_bearing_rotor", "two_bearing", BEARING_C + c_pair("two_bearing_kernel")),
)
NAMES = tuple(m.name for m in MODELS)
BY_NAME = {m.name: m for m in MODELS}
#: the models with a native (C) FMU
NATIVE = tuple(m for m in MODELS if m.native is not None)


def interface_of(name: str):
    """The interface module of model ``name``."""
    return BY_NAME[name].interface
