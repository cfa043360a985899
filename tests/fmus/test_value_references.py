"""Released value references hold: every FMU the build writes declares each variable of the lock
(rotorbearing/interface/value_references.json) with the reference it was released with, gives no reference
twice, and declares no variable the lock does not hold yet."""
from __future__ import annotations

import copy
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
from fmu_src.build_machinery import value_reference_lock as vrl  # noqa: E402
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
    run = subprocess.run([sys.executable, "-m", "fmu_src.build_machinery.value_reference_lock"], cwd=ROOT,
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 2 and run.stderr.startswith("usage:")


# -- explicit references: where a variable stands in its table does not matter ----------------------
from rotorbearing.interface import references, registry  # noqa: E402


def test_a_new_variable_takes_a_new_reference_wherever_it_stands():
    lock = vrl.read_lock()
    entry = lock["RotorBearing"]
    table = list(entry["variables"])
    table.insert(3, "preload")                     # a new parameter among the first ones
    given = references.assign("RotorBearing", table, ["ball_loads", "contact_angles", "outer_contact_angles"], lock)
    assert {n: given.scalars[n] for n in entry["variables"]} == entry["variables"]     # none moved
    past = max(list(entry["variables"].values()) + list(entry["fmi3_only"].values()))
    assert given.scalars["preload"] == past + 1                   # past FMI 3.0's arrays and time: the same in both
    assert given.of("ball_loads") == entry["fmi3_only"]["ball_loads"] and given.of("time") == entry["fmi3_only"]["time"]
    assert given.of("contact_angles") == entry["fmi3_only"]["contact_angles"]
    assert given.of("outer_contact_angles") == past + 2          # a new array: past the new scalars
    assert given.size == past + 2                                 # FMI 2.0 rows, with the arrays' and time's as gaps


def test_a_model_not_released_yet_numbers_its_table_then_its_arrays_then_time():
    given = references.assign("BearingThermal", ["a", "b", "c"], ["d"], lock={})
    assert given.scalars == {"a": 0, "b": 1, "c": 2} and given.fmi3_only == {"d": 3, "time": 4}


def test_a_name_declared_twice_or_a_released_array_as_a_scalar_is_refused():
    with pytest.raises(ValueError, match="'x' is declared twice"):
        references.assign("RotorBearing", ["x", "y", "x"], lock={})
    with pytest.raises(ValueError, match="'ball_loads' was released as an FMI 3.0 array"):
        references.assign("RotorBearing", ["x", "ball_loads"], lock=vrl.read_lock())


@pytest.mark.parametrize("name", MODELS)
def test_each_interface_lists_its_variables_in_reference_order(name):
    interface = registry.interface_of(name)
    order = [interface.REFERENCES.of(v.name) for v in interface.VARIABLES]
    assert order == sorted(order) and len(set(order)) == len(order)


@pytest.mark.slow
def test_a_native_fmu_with_a_new_variable_mid_table_keeps_every_released_reference(tmp_path, monkeypatch):
    """The C table has a row per reference: the gap where FMI 3.0's arrays are is no variable, the new
    parameter is one, and every released variable still answers at its reference."""
    import dataclasses
    import fmpy
    from fmpy.fmi2 import FMU2Slave
    from fmu_src.build_machinery import native_build
    from rotorbearing.interface.variables import PARAMETER, Variable
    if not native_build.compilers()["linux"]:
        pytest.skip("no C compiler")
    real = native_build.interface_of

    def with_new_variable(name, version):
        interface = real(name, version)
        new = Variable("new_parameter", PARAMETER, "m", "a parameter no release had", 0.25)
        table = list(interface.variables)
        table.insert(5, new)
        given = references.assign(name, [v.name for v in table], [a.name for a in interface.arrays])
        return dataclasses.replace(interface, variables=references.in_reference_order(table, given),
                                   references=given)
    monkeypatch.setattr(native_build, "interface_of", with_new_variable)
    fmu, _ = native_build.build_native("RotorBearing", 2, tmp_path, {"linux": native_build.compilers()["linux"]})
    declared = {v.name: v.valueReference for v in fmpy.read_model_description(str(fmu)).modelVariables}
    lock = vrl.read_lock()["RotorBearing"]
    assert {n: declared[n] for n in lock["variables"]} == lock["variables"]
    gap = lock["fmi3_only"]["ball_loads"]
    past = max(list(lock["variables"].values()) + list(lock["fmi3_only"].values()))
    assert declared["new_parameter"] == past + 1 and gap not in declared.values()
    slave = FMU2Slave(guid=fmpy.read_model_description(str(fmu)).guid, unzipDirectory=fmpy.extract(str(fmu)),
                      modelIdentifier="RotorBearing", instanceName="gap")
    slave.instantiate()
    try:
        assert slave.getReal([declared["new_parameter"]]) == [0.25]
        assert slave.getReal([declared["radial_load"]]) == [6.0]
        with pytest.raises(Exception):
            slave.getReal([gap])                  # the gap is no variable: refused, not read
    finally:
        slave.freeInstance()
