"""The value references every released FMU declares, held by a lock file.

A host stores a model's variables by value reference (a Dymola or Simulink model that uses the
FMU, an SSP's connections, a saved FMU state), so a released reference must never change, nor
be given to another variable, nor disappear. ``rotorbearing/interface/value_references.json``
(read by the build: ``rotorbearing/interface/references.py``) records, for each
FMU of dist/ (the pythonfmu and the native FMI 2.0 ones share their references; FMI 3.0 adds
its arrays and ``time``), every variable's reference. ``tests/fmus/test_value_references.py`` holds
each built FMU to it; a new variable is added to it, with the reference the build gave it, by

    python -m fmu_src.build_machinery.value_reference_lock dist/

which never changes what the lock holds: it refuses (exit status 1, each problem named) when a
locked reference moved or a new variable took one.
"""
from __future__ import annotations

import json
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

from rotorbearing.interface.references import LOCK
COMMAND = "python -m fmu_src.build_machinery.value_reference_lock"
#: where each released FMU is found in dist/, and its FMI version
FLAVOURS = (("", 2), ("native/fmi2/", 2), ("native/fmi3/", 3))
#: the FMUs that are one system, apart from the models (dist/native/EVCompressor.fmu, EVCompressor2B.fmu)
SYSTEM_FMUS = ("native/EVCompressor.fmu", "native/EVCompressor2B.fmu")


def declared(fmu: Path) -> tuple[int, list[tuple[str, int]]]:
    """(FMI major version, [(name, value reference)] in the order the modelDescription lists them)."""
    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    version = int(root.get("fmiVersion").split(".")[0])
    return version, [(v.get("name"), int(v.get("valueReference"))) for v in root.find("ModelVariables")]


def released_fmus(dist: Path) -> list[tuple[str, Path]]:
    """(lock key, path) of every FMU of ``dist`` the lock covers."""
    found = []
    for folder, _ in FLAVOURS:
        found += [(fmu.stem, fmu) for fmu in sorted((dist / folder).glob("*.fmu")) if folder or fmu.parent == dist]
    found += [(Path(path).stem, dist / path) for path in SYSTEM_FMUS if (dist / path).is_file()]
    return found


def problems(locked: dict, name: str, version: int, variables: list[tuple[str, int]]) -> list[str]:
    """What breaks the lock in one FMU's declared ``variables`` (``breaks``), and each variable the lock
    does not hold yet."""
    if name not in locked:
        return [f"{name}: an FMU the lock does not hold (add it: {COMMAND} DIST)"]
    said, new = breaks(locked[name], name, version, variables)
    return said + [f"{name} (FMI {version}.0): the new variable {variable!r} (value reference {reference}) is not in "
                   f"{LOCK.name} (add it: {COMMAND} DIST)" for variable, reference in new]


def breaks(entry: dict, name: str, version: int, variables: list[tuple[str, int]]):
    """(what breaks lock ``entry`` in one FMU's declared ``variables``: a reference moved, one given twice,
    a released variable gone, a new variable on a released reference; the new variables that keep to it)."""
    expected = dict(entry["variables"])
    if version == 3:
        expected.update(entry.get("fmi3_only", {}))
    found, by_reference, said = {}, {}, []
    for variable, reference in variables:
        found[variable] = reference
        other = by_reference.setdefault(reference, variable)
        if other != variable:
            said.append(f"{name} (FMI {version}.0): value reference {reference} is given to both {other!r} and "
                        f"{variable!r}")
    for variable, reference in expected.items():
        if variable not in found:
            said.append(f"{name} (FMI {version}.0): the released variable {variable!r} (value reference {reference}) "
                        f"is gone")
        elif found[variable] != reference:
            said.append(f"{name} (FMI {version}.0): {variable!r} has value reference {found[variable]}, released as "
                        f"{reference}")
    taken = {reference: variable for variable, reference in expected.items()}
    new = []
    for variable, reference in found.items():
        if variable in expected:
            continue
        if reference in taken:
            said.append(f"{name} (FMI {version}.0): the new variable {variable!r} takes value reference {reference}, "
                        f"released for {taken[reference]!r}: give it a new one")
        else:
            new.append((variable, reference))
    return said, new


def extended(locked: dict, dist: Path) -> tuple[dict, list[str]]:
    """The lock with the new variables of ``dist``'s FMUs added, and what refuses that (a moved or
    reused reference); nothing the lock holds is changed."""
    lock = json.loads(json.dumps(locked))
    refusals = []
    for name, fmu in released_fmus(dist):
        version, variables = declared(fmu)
        entry = lock.setdefault(name, {"variables": {}})
        said, new = breaks(entry, name, version, variables)
        refusals += said
        if said:
            continue
        if version == 3:
            entry.setdefault("fmi3_only", {}).update(new)
        else:
            entry["variables"].update(new)
    return lock, sorted(set(refusals))


def read_lock(path: Path | None = None) -> dict:
    path = path if path is not None else LOCK
    return json.loads(path.read_text(encoding="utf-8")) if path.is_file() else {}


def write_lock(lock: dict, path: Path | None = None) -> None:
    path = path if path is not None else LOCK
    text = json.dumps(lock, indent=1, sort_keys=False) + "\n"
    partial = path.with_name(f".{path.name}.partial")
    partial.write_text(text, encoding="utf-8")
    partial.replace(path)


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1 or not Path(argv[0]).is_dir():
        print(f"usage: {COMMAND} DIST   (a folder the build wrote: dist/)", file=sys.stderr)
        return 2
    lock, refusals = extended(read_lock(), Path(argv[0]))
    if refusals:
        print("\n".join(refusals), file=sys.stderr)
        return 1
    write_lock(lock)
    print(f"wrote {LOCK}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
