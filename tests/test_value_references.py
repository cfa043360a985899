"""Released value references hold: every FMU the build writes declares each variable of the lock
(fmu_src/value_references.json) with the reference it was released with, gives no reference
twice, and declares no variable the lock does not hold yet."""
from __future__ import annotations

import copy
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "fmu_src" / "build_machinery"))
import value_reference_lock as vrl  # noqa: E402
from conftest import MODELS  # noqa: E402


def test_every_built_fmu_keeps_its_released_value_references(fmu_dir):
    fmus = vrl.released_fmus(fmu_dir)
    # the pythonfmu FMUs and, where a C compiler built them, the native FMI 2.0 and 3.0 ones and the system FMU
    assert {name for name, path in fmus if path.parent == fmu_dir} == set(MODELS)
    lock = vrl.read_lock()
    said = [p for name, fmu in fmus for p in vrl.problems(lock, name, *vrl.declared(fmu))]
    assert said == []


def test_the_lock_holds_every_model_and_gives_no_reference_twice():
    lock = vrl.read_lock()
    assert set(MODELS) <= set(lock)
    for name, entry in lock.items():
        references = list(entry["variables"].values()) + list(entry.get("fmi3_only", {}).values())
        assert len(references) == len(set(references)), name


@pytest.fixture(scope="module")
def rotor_bearing():
    lock = vrl.read_lock()
    return lock, list(lock["RotorBearing"]["variables"].items())


def test_a_moved_reference_is_caught(rotor_bearing):
    lock, variables = rotor_bearing
    (a, ra), (b, rb) = variables[3], variables[4]
    swapped = variables[:3] + [(a, rb), (b, ra)] + variables[5:]       # two declarations swapped places
    assert vrl.problems(lock, "RotorBearing", 2, swapped) == [
        f"RotorBearing (FMI 2.0): {a!r} has value reference {rb}, released as {ra}",
        f"RotorBearing (FMI 2.0): {b!r} has value reference {ra}, released as {rb}"]


def test_a_new_variable_in_the_middle_of_a_table_is_caught_with_the_reference_it_took(rotor_bearing):
    lock, variables = rotor_bearing
    # inserted before the last, it takes that one's reference when references are positions
    shifted = variables[:-1] + [("shiny_new_output", variables[-1][1]), (variables[-1][0], variables[-1][1] + 1)]
    said = vrl.problems(lock, "RotorBearing", 2, shifted)
    assert f"RotorBearing (FMI 2.0): the new variable 'shiny_new_output' takes value reference " \
           f"{variables[-1][1]}, released for {variables[-1][0]!r}: give it a new one" in said
    assert any("has value reference" in s for s in said)


def test_a_gone_variable_and_a_reference_given_twice_are_caught(rotor_bearing):
    lock, variables = rotor_bearing
    twice = variables[:-1] + [(variables[-1][0], variables[0][1])]
    said = vrl.problems(lock, "RotorBearing", 2, twice)
    assert f"RotorBearing (FMI 2.0): value reference {variables[0][1]} is given to both {variables[0][0]!r} and " \
           f"{variables[-1][0]!r}" in said
    gone = vrl.problems(lock, "RotorBearing", 2, variables[:-1])
    assert gone == [f"RotorBearing (FMI 2.0): the released variable {variables[-1][0]!r} (value reference "
                    f"{variables[-1][1]}) is gone"]
    fmi3 = vrl.problems(lock, "RotorBearing", 3, variables)          # FMI 3.0 must have its arrays and time too
    assert {s.split("'")[1] for s in fmi3} == set(lock["RotorBearing"]["fmi3_only"])


def test_the_lock_tool_adds_new_variables_and_never_changes_a_released_one(tmp_path, fmu_dir, monkeypatch):
    lock = vrl.read_lock()
    smaller = copy.deepcopy(lock)
    dropped = smaller["Unbalance"]["variables"].popitem()           # as if the variable were new
    path = tmp_path / "value_references.json"
    path.write_text(json.dumps(smaller))
    monkeypatch.setattr(vrl, "LOCK", path)
    assert vrl.main([str(fmu_dir)]) == 0
    assert json.loads(path.read_text()) == lock and dropped[0] in lock["Unbalance"]["variables"]
    moved = copy.deepcopy(lock)
    name = next(iter(moved["MotorLoad"]["variables"]))
    moved["MotorLoad"]["variables"][name] += 1000                   # the build now disagrees with the release
    path.write_text(json.dumps(moved))
    assert vrl.main([str(fmu_dir)]) == 1
    assert json.loads(path.read_text()) == moved                    # refused: nothing written


def test_the_lock_tool_runs_as_a_script(fmu_dir):
    run = subprocess.run([sys.executable, str(ROOT / "fmu_src" / "build_machinery" / "value_reference_lock.py")],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 2 and run.stderr.startswith("usage:")
