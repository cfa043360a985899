"""The built-in EV e-compressor systems: MotorLoad -> Unbalance -> the rotor, and the bearings'
friction back to the drive.

    MotorLoad ──omega, alpha─────────────────────────────────► rotor
      ▲  │                                                      ▲  │
      │  └──omega, alpha, rotor_angle──► Unbalance ──F_rot, F_rot_phase (and M_rot, M_rot_phase)
      └──bearing_torque ◄──────────────── friction_torque ─────────┘

Two of them, the one drivetrain around two rotors (SYSTEMS):

- ``EVCompressor``: the rotor on one bearing, RotorBearing (the paper's model);
- ``EVCompressor2B``: the rigid rotor on two bearings, TwoBearingRotor; the Unbalance FMU's
  couple (``M_rot``, ``M_rot_phase``) goes to the rotor's moment inputs where the Unbalance
  FMU has those outputs.

The one description of each system, written into an SSP by the build (``build_fmu.py``)
for the pythonfmu and the native FMUs alike.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from rotorbearing.interface import registry
from rotorbearing.interface.variables import UNITS

from harness.errors import UserError
from harness.engine.ssp import Component, Connection, Connector, System

ROOT = Path(__file__).resolve().parents[2]
FMU_SRC = ROOT / "fmu_src"
DEFAULT_STOP_TIME = 0.5
#: the input the friction feedback ends at (a run may leave it out)
FRICTION_INPUT = ("MotorLoad", "bearing_torque")


@dataclass(frozen=True)
class BuiltinSystem:
    """One built-in system: the drivetrain around ``rotor`` (the FMU that carries the rotor)."""
    name: str                  # the system's (and its SSP's) name
    model: str                 # what the harness's options call its rotor model (``--model``)
    rotor: str                 # the rotor's FMU: takes omega, alpha and the rotor-fixed loads, gives friction_torque
    rotor_loads: tuple         # (Unbalance output, rotor input) of the rotor-fixed loads
    couple_loads: tuple = ()   # the same for the couple, made where both FMUs have the variables
    parameters: tuple = ()     # ((component, {name: value}), ...): values set beyond each FMU's defaults

    @property
    def ssp_name(self) -> str:
        return f"{self.name}.ssp"

    @property
    def components(self) -> tuple[str, ...]:
        return ("MotorLoad", "Unbalance", self.rotor)

    def connections(self, couple: bool = True) -> list[Connection]:
        """The connections (with ``couple``, the couple's too)."""
        loads = self.rotor_loads + (self.couple_loads if couple else ())
        return [
            Connection("MotorLoad", "omega", "Unbalance", "omega"),
            Connection("MotorLoad", "alpha", "Unbalance", "alpha"),
            Connection("MotorLoad", "rotor_angle", "Unbalance", "rotor_angle"),
            Connection("MotorLoad", "omega", self.rotor, "omega"),
            Connection("MotorLoad", "alpha", self.rotor, "alpha"),
        ] + [Connection("Unbalance", out, self.rotor, into) for out, into in loads] + [
            # two-way: the bearings' friction loads the drive
            Connection(self.rotor, "friction_torque", *FRICTION_INPUT),
        ]


_ROTOR_FORCE = (("F_rot", "F_rot"), ("F_rot_phase", "F_rot_phase"))
SYSTEMS = {s.name: s for s in (
    BuiltinSystem("EVCompressor", "rotor-bearing", "RotorBearing", _ROTOR_FORCE, parameters=(
        ("RotorBearing", {"unbalance": 0.0}),       # the unbalance is the Unbalance FMU's
        ("Unbalance", {"unbalance": 0.0, "rotor_mass": 1.2}))),
    BuiltinSystem("EVCompressor2B", "two-bearing", "TwoBearingRotor", _ROTOR_FORCE,
                  couple_loads=(("M_rot", "M_rot"), ("M_rot_phase", "M_rot_phase")), parameters=(
                      ("TwoBearingRotor", {"static_unbalance": 0.0, "couple_unbalance": 0.0}),   # the Unbalance FMU's
                      ("Unbalance", {"unbalance": 0.0, "rotor_mass": 1.2}))),
)}
#: the built-in system of each rotor model (``harness simulate --model``)
BY_MODEL = {s.model: s for s in SYSTEMS.values()}
DEFAULT_MODEL = "rotor-bearing"

# the first system's names, as the harness has always given them
EV_COMPRESSOR = SYSTEMS["EVCompressor"]
SSP_NAME = EV_COMPRESSOR.ssp_name
COMPONENTS = EV_COMPRESSOR.components
CONNECTIONS = EV_COMPRESSOR.connections()
PARAMETERS = dict(EV_COMPRESSOR.parameters)


def system_of(model: str) -> BuiltinSystem:
    """The built-in system around rotor model ``model`` (a key of BY_MODEL), or a UserError that lists them."""
    if model not in BY_MODEL:
        raise UserError(f"model = {model!r} is not allowed: must be one of {', '.join(BY_MODEL)}")
    return BY_MODEL[model]


def variable_table(name: str):
    """The variable table of FMU ``name`` (the registry's model), in value-reference order."""
    return registry.interface_of(name).VARIABLES


def units_table() -> dict:
    return UNITS


def builtin_system(fmu_dir: Path, name: str = "EVCompressor") -> System:
    """The system ``name`` (a key of SYSTEMS) on the FMUs in ``fmu_dir``, with connectors typed from the
    FMUs' own tables."""
    described = SYSTEMS[name]
    tables = {c: variable_table(c) for c in described.components}
    outputs = {v.name for v in tables["Unbalance"] if v.causality == "output"}
    inputs = {v.name for v in tables[described.rotor] if v.causality == "input"}
    couple = all(out in outputs and into in inputs for out, into in described.couple_loads)
    connections = described.connections(couple)
    values = dict(described.parameters)
    components = []
    for component in described.components:
        connected = {c.start_connector for c in connections if c.start_element == component} | \
                    {c.end_connector for c in connections if c.end_element == component}
        connectors = [Connector(v.name, v.causality, "Integer" if v.integer else "Real", v.unit or None)
                      for v in tables[component] if v.name in connected]
        components.append(Component(component, f"resources/{component}.fmu", connectors,
                                    dict(values.get(component, {})), fmu_path=Path(fmu_dir) / f"{component}.fmu"))
    all_units = units_table()
    units = {c.unit for comp in components for c in comp.connectors if c.unit}
    return System(described.name, components, connections, 0.0, DEFAULT_STOP_TIME,
                  {u: all_units[u] for u in units})
