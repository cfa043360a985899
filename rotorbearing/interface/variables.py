"""How an FMU variable is declared (``Variable``), and the units the FMUs use.

Each model's table is a module beside this one; the pythonfmu slave registers its variables from
it, and the build writes every modelDescription (units, their definitions, ModelStructure) and the
C variable tables from it.  Nothing here imports pythonfmu.
"""
from __future__ import annotations

from dataclasses import dataclass

#: the author every modelDescription names
AUTHOR = "rotorbearing project"

PARAMETER = "parameter"
#: a parameter the FMU computes from the others (FMI's calculatedParameter): read, never set
CALCULATED_PARAMETER = "calculatedParameter"
INPUT = "input"
OUTPUT = "output"


@dataclass(frozen=True)
class Variable:
    name: str
    causality: str               # PARAMETER, CALCULATED_PARAMETER, INPUT or OUTPUT
    unit: str                    # "" for a dimensionless count
    description: str
    start: float | int = 0.0     # start value (parameters and inputs)
    integer: bool = False
    #: the parameters and inputs an output's initial value is computed from
    initial_dependencies: tuple[str, ...] = ()
    #: the inputs an output depends on directly (feedthrough); none for most
    output_dependencies: tuple[str, ...] = ()
    #: (min, max) an input accepts; parameters are checked by their dataclass
    bounds: tuple[float, float] | None = None
    #: an array output (FMI 3.0 only): the structural parameter that gives its size
    dimension: str | None = None


#: SI base-unit exponents of every unit the FMUs use (kg, m, s, rad).
UNITS = {
    "kg": {"kg": 1},
    "N": {"kg": 1, "m": 1, "s": -2},
    "N.s/m": {"kg": 1, "s": -1},
    "N/m": {"kg": 1, "s": -2},
    "N/m1.5": {"kg": 1, "m": -0.5, "s": -2},
    "N.m": {"kg": 1, "m": 2, "s": -2},
    "N.m.s": {"kg": 1, "m": 2, "s": -1},
    "N.m.s2": {"kg": 1, "m": 2},
    "kg.m": {"kg": 1, "m": 1},
    "kg.m2": {"kg": 1, "m": 2},
    "m": {"m": 1},
    "m/s": {"m": 1, "s": -1},
    "mm/s": {"m": 1, "s": -1, "factor": 1e-3},
    "s": {"s": 1},
    "rad": {"rad": 1},
    "rad/s": {"rad": 1, "s": -1},
    "rad/s2": {"rad": 1, "s": -2},
    "Hz": {"s": -1},
    "Pa": {"kg": 1, "m": -1, "s": -2},
    "W": {"kg": 1, "m": 2, "s": -3},
    "J": {"kg": 1, "m": 2, "s": -2},
    "h": {"s": 1, "factor": 3600.0},
    "m/s2": {"m": 1, "s": -2},
    "m2/s": {"m": 2, "s": -1},
    "1/s": {"s": -1},
    "rpm": {"rad": 1, "s": -1, "factor": 0.10471975511965977},
    "K": {"K": 1},
    "1/K": {"K": -1},
    "1/Pa": {"kg": -1, "m": 1, "s": 2},
    "kg/m3": {"kg": 1, "m": -3},
}


def by_name(table) -> dict[str, Variable]:
    return {v.name: v for v in table}


FORCE_BOUNDS = (-1e6, 1e6)        # N
ANGLE_BOUNDS = (-1e12, 1e12)      # rad: an unwrapped angle grows without bound, but stays finite
SPEED_BOUNDS = (-1e5, 1e5)        # rad/s (about 955,000 rpm)
ACCELERATION_BOUNDS = (-1e7, 1e7)  # rad/s2


def parameters_of(dataclass_type, exclude=(), only=None) -> tuple[Variable, ...]:
    """FMU parameters from a parameter dataclass: its defaults, units and docs (those named in
    ``only``, in the dataclass's order, when it is given)."""
    import dataclasses
    defaults = dataclass_type()
    return tuple(
        Variable(f.name, PARAMETER, f.metadata["unit"], f.metadata["doc"], getattr(defaults, f.name),
                 integer=(f.type in (int, "int")))
        for f in dataclasses.fields(dataclass_type)
        if f.name not in exclude and (only is None or f.name in only))
