"""Bad input, tried systematically: every parameter and input of every FMU
against NaN, +-inf, zero, negative, absurdly large and the wrong type, bad
communication steps, parameters set after initialization, unknown names;
through fmpy (in a process of its own, so a crash would show) and through
the harness."""
import json
import math
import re
import subprocess
import sys
from pathlib import Path

import fmpy
import pytest

import harness
from conftest import MODELS

HERE = Path(__file__).resolve().parents[1]    # tests/: the helpers, c_host/
FMUS = tuple(MODELS)
#: the components of the built-in system (dist/EVCompressor.ssp)
SYSTEM = ("RotorBearing", "MotorLoad", "Unbalance")


#: cases per FMU (bad_input_runner.py): per Real parameter 7 values + wrong type + set
#: after initialization, per Integer parameter 3 + 2, per input 7 values before and 7
#: while stepping + wrong type, per calculated parameter 1 (set), and 8 bad calls (5 bad
#: steps, 2 too long, the unknown reference) and a tiny step; a variable added without its
#: cases, or cases lost, changes these (docs/rotorbearing-fmu.md gives the total, 2299)
EXPECTED_CASES = {"RotorBearing": 740, "MotorLoad": 156, "Unbalance": 116, "TwoBearingRotor": 1287}
REAL_VALUES, INTEGER_VALUES = 7, 3


@pytest.fixture(scope="module", params=FMUS)
def cases(request, fmu_dir):
    run = subprocess.run([sys.executable, str(HERE / "bad_input_runner.py"), str(fmu_dir / f"{request.param}.fmu")],
                         capture_output=True, text=True, timeout=900,
                         env={**__import__("os").environ, "ROTORBEARING_FMU_QUIET": "1"})
    assert run.returncode == 0, f"the host process did not survive: {run.returncode}\n{run.stderr[-3000:]}"
    md = fmpy.read_model_description(str(fmu_dir / f"{request.param}.fmu"))
    return request.param, md, [json.loads(line) for line in run.stdout.splitlines()]


def declared_ranges(component, md):
    """name -> (lo, lo inclusive, hi, hi inclusive) of every parameter and input.

    Parameters: the ranges of the core's parameter dataclasses, which the FMU
    declares as min/max (checked here; FMI's min/max cannot say that an end is
    open, as 0 is for a mass); inputs: the declared min/max, both inclusive."""
    from rotorbearing.two_bearing import parameters as two
    from rotorbearing.drive.motor import MOTOR_RANGES
    from rotorbearing.one_bearing.parameters import INTEGER_RANGES, RANGES
    from rotorbearing.drive.unbalance import UNBALANCE_RANGES
    integers = {n: (lo, True, hi, True) for n, (lo, hi) in INTEGER_RANGES.items()}
    bearing = {n: r for n, r in {**RANGES, **integers}.items() if n in two.BEARING_FIELDS}
    tables = {"RotorBearing": {**RANGES, **integers},
              "MotorLoad": {**MOTOR_RANGES, "use_speed_command": (0, True, 1, True),
                            "max_solver_steps_per_step": integers["max_solver_steps_per_step"]},
              "Unbalance": dict(UNBALANCE_RANGES),
              "TwoBearingRotor": {**two.RANGES, **{n: (lo, True, hi, True) for n, (lo, hi) in two.INTEGER_RANGES.items()},
                                  **{f"{b}.{n}": r for b in two.BEARINGS for n, r in bearing.items()}}}
    ranges = {}
    for v in md.modelVariables:
        if v.causality == "parameter":
            assert v.name in tables[component], f"{component}.{v.name} has no declared range"
            ranges[v.name] = tables[component][v.name]
            lo, _, hi, _ = ranges[v.name]
            assert (float(v.min), float(v.max)) == (lo, hi), (component, v.name, v.min, v.max)
        elif v.causality == "input":
            assert v.min is not None and v.max is not None, f"{component}.{v.name} declares no min/max"
            ranges[v.name] = (float(v.min), True, float(v.max), True)
    return ranges


def in_range(value, lo, lo_inclusive, hi, hi_inclusive):
    return math.isfinite(value) and (value > lo or (lo_inclusive and value == lo)) and \
        (value < hi or (hi_inclusive and value == hi))


def names_the_refused_value(message, name, value):
    """Whether ``message`` refuses ``name`` = ``value`` ("NAME = VALUE is not allowed",
    the value as Python or C prints it), and is no divergence report (which also
    names parameters with their values)."""
    spellings = {repr(value), f"{value:.16g}", f"{value:g}"}
    if isinstance(value, float) and value.is_integer():
        spellings.add(str(int(value)))
    pattern = rf"(?<![\w]){re.escape(name)} = (?:{'|'.join(map(re.escape, spellings))}) is not allowed"
    return re.search(pattern, message, re.IGNORECASE) is not None and "diverged" not in message


@pytest.mark.slow
def test_every_variable_has_all_its_cases(cases):
    name, md, rows = cases
    assert len(rows) == EXPECTED_CASES[name], (name, len(rows))
    tried = {}
    for r in rows:
        tried.setdefault((r["case"], r["variable"]), []).append(r["value"])
    for v in md.modelVariables:
        if v.causality not in ("parameter", "input"):
            continue
        n = INTEGER_VALUES if v.type == "Integer" else REAL_VALUES
        assert len(tried.get(("value", v.name), [])) == n, v.name
        assert len(tried.get(("wrong type", v.name), [])) == 1, v.name
        if v.causality == "input":
            assert len(tried.get(("input while stepping", v.name), [])) == n, v.name
        elif v.causality == "calculatedParameter":
            assert len(tried.get(("calculated parameter", v.name), [])) == 1, v.name
        else:
            assert len(tried.get(("parameter after initialization", v.name), [])) == 1, v.name


def test_every_case_is_refused_clearly_or_runs_finite(cases):
    check_every_case(*cases)


def check_every_case(name, md, rows):
    """Each case refused with a message naming the variable and value, or valid and run finite
    (also run on the native FMUs' battery)."""
    from bad_input_runner import LONG_STEPS
    ranges = declared_ranges(name, md)
    refused = accepted = 0
    for r in rows:
        assert r["finite"], r                            # never a NaN output, whatever happened
        said = " ".join(r["messages"])
        # valid steps: a tiny one anywhere, a long one where no solver steps are counted (Unbalance)
        if r["case"] == "tiny step" or (r["case"] in LONG_STEPS and "solver_step" not in ranges):
            assert r["refused_at"] is None, r
            accepted += 1
            continue
        if r["case"] in ("value", "input while stepping"):
            value = float(r["value"]) if "." in r["value"] or not r["value"].lstrip("-").isdigit() else int(r["value"])
            if r["refused_at"] is None:
                # only a value in the declared range may pass
                assert in_range(value, *ranges[r["variable"]]), r
                accepted += 1
            else:
                assert names_the_refused_value(said, r["variable"], value), r
                refused += 1
            continue
        assert r["refused_at"] is not None, r
        refused += 1
        if r["case"] == "parameter after initialization":
            assert f"{r['variable']} is a fixed parameter" in said, r
        elif r["case"] == "calculated parameter":
            assert f"{r['variable']} is a calculated parameter and cannot be set" in said, r
        elif r["case"] == "wrong type":
            assert f"({r['variable']}, a " in said, r
        elif r["case"] == "unknown variable":
            assert "value reference 987654 is not a variable" in said, r
        elif r["case"] in LONG_STEPS:
            assert f"communicationStepSize = {LONG_STEPS[r['case']]!r} s would take more than " \
                   f"max_solver_steps_per_step = 100000000 solver steps" in said, r
        else:
            assert "doStep refused" in said, r
    print(f"{name}: {len(rows)} cases, {refused} refused with a message naming the variable and value, "
          f"{accepted} valid values accepted and run finite")


def test_values_outside_the_declared_range_are_always_refused(cases):
    # NaN, +-inf, 1e300 and 1e9 everywhere; zero and negative values wherever the
    # declared range excludes them
    name, md, rows = cases
    ranges = declared_ranges(name, md)
    outside = 0
    for r in rows:
        if r["case"] in ("value", "input while stepping"):
            if not in_range(float(r["value"]), *ranges[r["variable"]]):
                outside += 1
                assert r["refused_at"] is not None, r
    assert outside > 0


@pytest.mark.slow
def test_the_harness_refuses_bad_values_for_every_parameter(fmu_dir):
    ssp = fmu_dir / "EVCompressor.ssp"
    tried = 0
    for component in SYSTEM:
        md = fmpy.read_model_description(str(fmu_dir / f"{component}.fmu"))
        ranges = declared_ranges(component, md)
        for v in md.modelVariables:
            if v.causality != "parameter":
                continue
            bad = [value for value in (math.nan, math.inf, 1e300, 0.0, -1.0) if not in_range(value, *ranges[v.name])]
            for value in bad:
                tried += 1
                with pytest.raises(harness.HarnessError) as info:
                    harness.simulate(ssp, stop_time=0.001, parameters={f"{component}.{v.name}": value},
                                     outputs=["RotorBearing.x"])
                assert names_the_refused_value(str(info.value), v.name, value), (component, v.name, value,
                                                                                 str(info.value))
    assert tried == 362, tried      # 3 non-finite or absurd values per parameter, plus 0 and -1 where excluded
