"""What an axial preload does to the paper's study (harness/studies/preload.py): the preload above which
every ball stays loaded, from the calculator, is where the rotor's balls stop leaving contact in the
dynamics; past it the 11-ball case's jumps are gone."""
import json
import os
import subprocess
import sys

import numpy as np

import rotorbearing as rb
from harness.methods import continuation
from harness.methods.continuation import BranchSettings, branch_jumps, continuation_values, run_branch
from harness.studies.preload import closing_preload


def test_the_calculators_closing_preload_is_where_the_rotors_balls_stop_leaving_contact():
    """The quasi-static threshold (1.54 N for the 6002 under the paper's 6 N) against the RK4 run at
    5500 rpm: 3 % below it a ball leaves the load zone once per orbit, 3 % above it none does."""
    threshold = closing_preload(11)
    assert 1.0 < threshold < 2.0
    loaded = {}
    for factor in (0.97, 1.03):
        r = rb.simulate(rb.RotorBearingParameters(contact_model=1, axial_preload=factor * threshold), stop_time=0.6,
                        output_interval=1e-5)
        loaded[factor] = r["n_loaded_balls"][r["time"] > 0.3].min()
    assert loaded[0.97] < 11 and loaded[1.03] == 11


def test_a_preload_that_keeps_every_ball_loaded_removes_the_11_ball_jumps(monkeypatch, tmp_path):
    """The 11-ball case's response over 5200-5800 rpm: the radial contact jumps and holds two responses
    at 5500 rpm (the paper's study), the three-dimensional contact without an axial force jumps the same,
    and with a 2 N preload (above the closing 1.54 N) there is one smooth response, below 1 pm."""
    monkeypatch.setenv("ROTORBEARING_RESULT_CACHE", str(tmp_path))
    settings = BranchSettings()
    values = continuation_values(5500.0, 300.0, 25.0)

    def found(sets):
        base = {**sets, "n_balls": 11}
        branches = {d: run_branch("speed_rpm", values, base, d, settings) for d in ("up", "down")}
        return branches, branch_jumps(branches, 5500.0, 300.0, 25.0)

    _, radial = found({})
    _, three = found({"contact_model": 1})
    branches, preloaded = found({"contact_model": 1, "axial_preload": 2.0})
    assert radial["jumps"] and radial["coexisting"]
    assert sorted(j.at for j in three["jumps"]) == sorted(j.at for j in radial["jumps"])
    assert preloaded["jumps"] == [] and not preloaded["coexisting"]
    assert max(r[3] for rows in branches.values() for r in rows) < continuation.JUMP_FLOOR


def test_the_command_writes_its_report_and_refuses_a_bad_preload_in_one_line(tmp_path):
    env = {**os.environ, "ROTORBEARING_RESULT_CACHE": str(tmp_path / "cache")}
    bad = subprocess.run([sys.executable, "-m", "harness", "preload", "--preload", "1,-5", "--out",
                          str(tmp_path / "bad")], capture_output=True, text=True, env=env)
    assert bad.returncode != 0 and "preload = -5.0 is not allowed" in bad.stderr
    assert len(bad.stderr.strip().splitlines()) == 1 and not (tmp_path / "bad").exists()
    good = subprocess.run([sys.executable, "-m", "harness", "preload", "--preload", "2", "--n-balls", "9",
                           "--span-rpm", "100", "--step-rpm", "50", "--workers", "1", "--quiet", "--out",
                           str(tmp_path / "out")], capture_output=True, text=True, env=env, timeout=600)
    assert good.returncode == 0, good.stderr
    report = json.loads((tmp_path / "out" / "preload_report.json").read_text())
    case = report["cases"]["9"]
    assert case["preloads"]["2 N"]["jumps"] == 0
    assert case["preloads"]["2 N"]["p2p_y_at_5500_rpm_m"] < 1e-3 * case["radial"]["p2p_y_at_5500_rpm_m"]
    assert (tmp_path / "out" / "preload_response.png").stat().st_size > 10_000
    assert np.isclose(case["closing_preload_n"], closing_preload(9))
