"""The built-in EV e-compressor system: MotorLoad -> Unbalance -> RotorBearing,
and the bearing's friction back to the drive.

    MotorLoad ──omega, alpha────────────────────────────► RotorBearing
      ▲  │                                                   ▲  │
      │  └──omega, alpha, rotor_angle──► Unbalance ──F_rot, F_rot_phase
      └──bearing_torque ◄─────────────── friction_torque ───────┘

The one description of the system, written into an SSP by the build
(``build_fmu.py``) for the pythonfmu and the native FMUs alike.
"""
from __future__ import annotations

import importlib
import sys
from pathlib import Path

from harness.engine.ssp import Component, Connection, Connector, System

ROOT = Path(__file__).resolve().parents[2]
FMU_SRC = ROOT / "fmu_src"
SSP_NAME = "EVCompressor.ssp"
COMPONENTS = ("MotorLoad", "Unbalance", "RotorBearing")

CONNECTIONS = [
    Connection("MotorLoad", "omega", "Unbalance", "omega"),
    Connection("MotorLoad", "alpha", "Unbalance", "alpha"),
    Connection("MotorLoad", "rotor_angle", "Unbalance", "rotor_angle"),
    Connection("MotorLoad", "omega", "RotorBearing", "omega"),
    Connection("MotorLoad", "alpha", "RotorBearing", "alpha"),
    Connection("Unbalance", "F_rot", "RotorBearing", "F_rot"),
    Connection("Unbalance", "F_rot_phase", "RotorBearing", "F_rot_phase"),
    # two-way: the bearing's friction loads the drive
    Connection("RotorBearing", "friction_torque", "MotorLoad", "bearing_torque"),
]
#: the input the friction feedback ends at (a run may leave it out)
FRICTION_INPUT = ("MotorLoad", "bearing_torque")
#: values the system sets (beyond each FMU's own defaults)
PARAMETERS = {
    "RotorBearing": {"unbalance": 0.0},     # the unbalance is the Unbalance FMU's
    "Unbalance": {"unbalance": 0.0, "rotor_mass": 1.2},
}
DEFAULT_STOP_TIME = 0.5


def variable_table(name: str):
    """The variable table of FMU ``name``, from its slave script in fmu_src/."""
    sys.path.insert(0, str(FMU_SRC))
    try:
        return importlib.import_module(name).VARIABLES
    finally:
        sys.path.remove(str(FMU_SRC))


def units_table() -> dict:
    sys.path.insert(0, str(FMU_SRC))
    try:
        return importlib.import_module("rotorbearing_fmi.fmi_variables").UNITS
    finally:
        sys.path.remove(str(FMU_SRC))


def builtin_system(fmu_dir: Path) -> System:
    """The system description, with connectors typed from the FMUs' own tables."""
    components = []
    for name in COMPONENTS:
        connected = {c.start_connector for c in CONNECTIONS if c.start_element == name} | \
                    {c.end_connector for c in CONNECTIONS if c.end_element == name}
        connectors = [Connector(v.name, v.causality, "Integer" if v.integer else "Real", v.unit or None)
                      for v in variable_table(name) if v.name in connected]
        components.append(Component(name, f"resources/{name}.fmu", connectors, dict(PARAMETERS.get(name, {})),
                                    fmu_path=Path(fmu_dir) / f"{name}.fmu"))
    all_units = units_table()
    units = {c.unit for comp in components for c in comp.connectors if c.unit}
    return System("EVCompressor", components, list(CONNECTIONS), 0.0, DEFAULT_STOP_TIME,
                  {u: all_units[u] for u in units})
