"""Each FMU variable's value reference, from the lock of released ones (``value_references.json``).

A host keeps a model's variables by value reference (a Dymola model that uses the FMU, an SSP's
connections, a saved FMU state), so a released reference never changes and is never given to
another variable.  The lock holds, per model, the references its scalars were released with
(``variables``: the pythonfmu FMUs and the native FMI 2.0 and 3.0 ones share them) and those only
FMI 3.0 declares (``fmi3_only``: the arrays and ``time``).  Where a variable stands in its table does
not matter: a locked one keeps its reference, a new one takes the next free reference of its model
(past every locked one, FMI 3.0's too, so that it is the same in both versions), in table order.
A model the lock does not hold yet numbers its scalars in table order, then its arrays, then time.
The lock is extended from the built FMUs by fmu_src/build_machinery/value_reference_lock.py.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

LOCK = Path(__file__).resolve().with_name("value_references.json")
#: FMI 3.0's independent variable
INDEPENDENT = "time"


def read_lock(path: Path | None = None) -> dict:
    return json.loads((path or LOCK).read_text(encoding="utf-8"))


@dataclass(frozen=True)
class References:
    """One model's value references: the scalars' (both FMI versions) and FMI 3.0's own."""
    scalars: dict            # name -> value reference, FMI 2.0 and 3.0
    fmi3_only: dict          # the arrays' and time's, FMI 3.0

    def of(self, name: str) -> int:
        return self.scalars[name] if name in self.scalars else self.fmi3_only[name]

    @property
    def size(self) -> int:
        """One past the largest scalar reference (a table indexed by reference has this many rows)."""
        return max(self.scalars.values(), default=-1) + 1


def assign(model: str, scalars, arrays=(), lock: dict | None = None) -> References:
    """The references of ``model``'s scalar variables and arrays (names, in table order)."""
    scalars, arrays = list(scalars), list(arrays)
    for names in (scalars, arrays + [INDEPENDENT]):
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise ValueError(f"{model}: the variable {twice[0]!r} is declared twice")
    entry = (read_lock() if lock is None else lock).get(model, {"variables": {}, "fmi3_only": {}})
    locked, locked3 = entry["variables"], entry.get("fmi3_only", {})
    for name in scalars:
        if name in locked3:
            raise ValueError(f"{model}: {name!r} was released as an FMI 3.0 array or time, not as a scalar")
    taken = list(locked.values()) + list(locked3.values())
    following = iter(range(max(taken, default=-1) + 1, 1 << 31))
    given = {n: locked[n] if n in locked else next(following) for n in scalars}   # unreleased: from 0
    given3 = {n: locked3[n] if n in locked3 else next(following) for n in arrays + [INDEPENDENT]}
    return References(given, given3)


def in_reference_order(variables, references: References) -> tuple:
    """``variables`` sorted by their value references (the order the modelDescription lists them)."""
    return tuple(sorted(variables, key=lambda v: references.of(v.name)))
