"""Bad input, tried systematically: every parameter and input of every FMU
against NaN, +-inf, zero, negative, absurdly large and the wrong type, bad
communication steps, parameters set after initialization, unknown names;
through fmpy (in a process of its own, so a crash would show) and through
the harness."""
import json
import math
import subprocess
import sys
from pathlib import Path

import fmpy
import pytest

import harness

HERE = Path(__file__).resolve().parent
FMUS = ("RotorBearing", "MotorLoad", "Unbalance")


@pytest.fixture(scope="module", params=FMUS)
def cases(request, fmu_dir):
    run = subprocess.run([sys.executable, str(HERE / "bad_input_runner.py"), str(fmu_dir / f"{request.param}.fmu")],
                         capture_output=True, text=True, timeout=900,
                         env={**__import__("os").environ, "ROTORBEARING_FMU_QUIET": "1"})
    assert run.returncode == 0, f"the host process did not survive: {run.returncode}\n{run.stderr[-3000:]}"
    return request.param, [json.loads(line) for line in run.stdout.splitlines()]


def test_every_case_is_refused_clearly_or_runs_finite(cases):
    name, rows = cases
    refused = accepted = 0
    for r in rows:
        assert r["finite"], r                            # never a NaN output, whatever happened
        if r["refused_at"] is None:
            accepted += 1
            assert r["case"] == "value" or r["case"] == "input while stepping", r   # only a valid value passes
            continue
        refused += 1
        said = " ".join(r["messages"])
        if r["case"] in ("value", "input while stepping", "parameter after initialization"):
            assert f"{r['variable']} = " in said or f"{r['variable']} is a fixed parameter" in said, r
        elif r["case"] == "wrong type":
            assert f"({r['variable']}, a " in said, r
        elif r["case"] == "unknown variable":
            assert "value reference 987654 is not a variable" in said, r
        else:
            assert "doStep refused" in said, r
    print(f"{name}: {len(rows)} cases, {refused} refused with a message naming the variable and value, "
          f"{accepted} valid values accepted and run finite")
    assert refused > accepted


def test_non_finite_and_absurd_values_are_always_refused(cases):
    _, rows = cases
    for r in rows:
        if r["case"] in ("value", "input while stepping") and r["value"] in ("nan", "inf", "-inf", "1e+300", "1000000000"):
            assert r["refused_at"] is not None, r


def test_the_harness_refuses_bad_values_for_every_parameter(fmu_dir):
    ssp = fmu_dir / "EVCompressor.ssp"
    tried = 0
    for component in FMUS:
        md = fmpy.read_model_description(str(fmu_dir / f"{component}.fmu"))
        for v in md.modelVariables:
            if v.causality != "parameter":
                continue
            for value in (math.nan, math.inf, 1e300):
                tried += 1
                with pytest.raises(harness.HarnessError) as info:
                    harness.simulate(ssp, stop_time=0.001, parameters={f"{component}.{v.name}": value},
                                     outputs=["RotorBearing.x"])
                assert f"{v.name}" in str(info.value), (component, v.name, value, str(info.value))
    assert tried >= 3 * 30
