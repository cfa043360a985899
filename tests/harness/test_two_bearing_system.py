"""The harness around TwoBearingRotor: the built-in system EVCompressor2B, ``simulate --model``,
``analyze`` per bearing station, ``sweep --model two-bearing``, and their refusals."""
from __future__ import annotations

import csv
import dataclasses
import subprocess
import sys
import zipfile

import numpy as np
import pytest
from numpy.testing import assert_allclose

import harness
from harness.engine.builtin_system import BY_MODEL, CONNECTIONS, SYSTEMS, builtin_system, variable_table
from harness.engine.ssp import Connection
from harness.errors import UserError
from harness.methods.sweep_models import MODELS
from harness.methods.sweep_store import parse_set, parse_vary
from harness.studies.analyze import analyze_file, stations
from harness.studies.sweep import SweepSettings, evaluate_point, run_sweep

T = "TwoBearingRotor."
BEARINGS = ("bearing_a", "bearing_b")
FAST = SweepSettings(transient=0.3, window=0.3, revolutions=20, lyapunov=False)


def cli(*args, env=None):
    return subprocess.run([sys.executable, "-m", "harness", *map(str, args)], capture_output=True, text=True,
                          timeout=900, env=env)


@pytest.fixture(scope="module")
def ssp_2b(fmu_dir):
    return fmu_dir / "EVCompressor2B.ssp"


@pytest.fixture(scope="module")
def off_centre(ssp_2b):
    """The system with the load 20 mm towards bearing b and an unbalance: the two stations differ."""
    return harness.simulate(ssp_2b, stop_time=0.6, parameters={f"{T}load_position": 0.02,
                                                                "Unbalance.unbalance": 1e-6})


# -- the system ------------------------------------------------------------------------------
def test_the_one_bearing_system_is_described_as_it_always_was():
    assert SYSTEMS["EVCompressor"].ssp_name == "EVCompressor.ssp"
    assert CONNECTIONS == [
        Connection("MotorLoad", "omega", "Unbalance", "omega"), Connection("MotorLoad", "alpha", "Unbalance", "alpha"),
        Connection("MotorLoad", "rotor_angle", "Unbalance", "rotor_angle"),
        Connection("MotorLoad", "omega", "RotorBearing", "omega"),
        Connection("MotorLoad", "alpha", "RotorBearing", "alpha"),
        Connection("Unbalance", "F_rot", "RotorBearing", "F_rot"),
        Connection("Unbalance", "F_rot_phase", "RotorBearing", "F_rot_phase"),
        Connection("RotorBearing", "friction_torque", "MotorLoad", "bearing_torque")]
    # simulate --model and sweep --model speak of the same models
    assert set(BY_MODEL) == set(MODELS) == {"rotor-bearing", "two-bearing"}


def test_the_two_bearing_ssp_connects_the_drive_the_unbalance_and_both_bearings_friction(ssp_2b, fmu_dir):
    from fmpy.ssp.ssd import read_ssd
    ssd = read_ssd(str(ssp_2b), validate=True)          # against the SSP 1.0 schema
    assert [e.name for e in ssd.system.elements] == ["MotorLoad", "Unbalance", "TwoBearingRotor"]
    pairs = {(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections}
    assert {("MotorLoad", "omega", "TwoBearingRotor", "omega"), ("MotorLoad", "alpha", "TwoBearingRotor", "alpha"),
            ("Unbalance", "F_rot", "TwoBearingRotor", "F_rot"),
            ("Unbalance", "F_rot_phase", "TwoBearingRotor", "F_rot_phase"),
            ("TwoBearingRotor", "friction_torque", "MotorLoad", "bearing_torque")} <= pairs
    # the couple goes over where the Unbalance FMU gives one
    couple = "M_rot" in {v.name for v in variable_table("Unbalance")}
    assert (("Unbalance", "M_rot", "TwoBearingRotor", "M_rot") in pairs) == couple
    assert (("Unbalance", "M_rot_phase", "TwoBearingRotor", "M_rot_phase") in pairs) == couple
    with zipfile.ZipFile(ssp_2b) as z:
        assert {f"resources/{n}.fmu" for n in ("MotorLoad", "Unbalance", "TwoBearingRotor")} <= set(z.namelist())
    # the native system is built where the native TwoBearingRotor is
    native = fmu_dir / "native" / "fmi2" / "TwoBearingRotor.fmu"
    assert (fmu_dir / "native" / "EVCompressor2B.ssp").is_file() == native.is_file()
    assert builtin_system(fmu_dir, "EVCompressor2B").name == "EVCompressor2B"


def test_the_system_runs_and_the_drive_takes_both_bearings_friction(off_centre, ssp_2b):
    r = off_centre
    total, a, b = (r[f"{T}{p}friction_torque"] for p in ("", "bearing_a.", "bearing_b."))
    # the FMU's total is the sum of its bearings' interval means: the same two numbers added
    assert_allclose(total, a + b, rtol=1e-15, atol=0)
    assert np.all(total[1:] > 0) and np.all(a[1:] > 0) and np.all(b[1:] > 0)
    # the load off the centre towards b: b carries more and turns more friction
    assert b[-1] > a[-1]
    # the drive feels it: the motor's torque beyond the load is the friction, once the speed loop has
    # settled (0.5 s after the start: within 1 %), and nothing without the feedback
    free = harness.simulate(ssp_2b, stop_time=0.6, friction_feedback=False,
                            parameters={f"{T}load_position": 0.02, "Unbalance.unbalance": 1e-6})
    drive = lambda run: run["MotorLoad.torque"][-1] - run["MotorLoad.load_torque"][-1]
    assert_allclose(drive(r), total[-1], rtol=1e-2)
    assert abs(drive(free)) < 1e-3 * total[-1]


def test_symmetric_system_moves_each_station_as_the_one_bearing_system_with_half_the_rotor(ssp_2b, fmu_dir):
    """Identical bearings 40 mm either side of the centre, the load and the unbalance at the centre: each
    station moves as RotorBearing with half the mass, load, damping and unbalance (the drive holds its speed:
    without the friction feedback, which differs, a bearing's friction at half the load not being half)."""
    two = harness.simulate(ssp_2b, stop_time=0.1, friction_feedback=False, parameters={"Unbalance.unbalance": 2e-6})
    one = harness.simulate(fmu_dir / "EVCompressor.ssp", stop_time=0.1, friction_feedback=False,
                           parameters={"Unbalance.unbalance": 1e-6, "RotorBearing.rotor_mass": 0.6,
                                       "RotorBearing.radial_load": 3.0, "RotorBearing.damping": 100.0})
    for axis in ("x", "y"):
        reference = one[f"RotorBearing.{axis}"]
        for bearing in BEARINGS:    # the bound, 1e-9 of the peak-to-peak (measured: 3e-15)
            assert np.max(np.abs(two[f"{T}{bearing}.{axis}"] - reference)) <= 1e-9 * np.ptp(reference)
    assert not np.any(two[f"{T}tilt_x"]) and not np.any(two[f"{T}tilt_y"])


def test_the_unbalance_fmu_s_static_and_couple_unbalance_act_as_the_rotor_s_own(ssp_2b):
    """At constant speed (the drive holding it: no friction feedback) the Unbalance FMU's F_rot and M_rot
    are the rotor's own static and couple unbalance's reactions: the same run, bit for bit."""
    if "M_rot" not in {v.name for v in variable_table("Unbalance")}:
        pytest.skip("the Unbalance FMU has no couple")
    from rotorbearing.two_bearing.model import simulate
    from rotorbearing.two_bearing.parameters import TwoBearingRotorParameters
    system = harness.simulate(ssp_2b, stop_time=0.05, friction_feedback=False, parameters={
        "Unbalance.unbalance": 1e-6, "Unbalance.couple_unbalance": 4e-8, "Unbalance.couple_phase": 0.5,
        f"{T}load_position": 0.01})
    own = {"static_unbalance": 1e-6, "couple_unbalance_phase": 0.5, "load_position": 0.01}
    core = simulate(TwoBearingRotorParameters.from_flat({**own, "couple_unbalance": 4e-8}), stop_time=0.05)
    static_only = simulate(TwoBearingRotorParameters.from_flat(own), stop_time=0.05)
    for name in ("x", "y", "tilt_x", "tilt_y", "bearing_a.x", "bearing_b.y"):
        assert np.array_equal(system[f"{T}{name}"], core[name]), name
    assert not np.array_equal(system[f"{T}tilt_y"], static_only["tilt_y"])       # the couple is in it


def test_simulate_model_two_bearing_runs_the_built_in_system(fmu_dir, ssp_2b, tmp_path, monkeypatch):
    monkeypatch.setenv("ROTORBEARING_DIST", str(fmu_dir))
    api = harness.simulate(model="two-bearing", stop_time=0.01)
    assert np.array_equal(api[f"{T}bearing_b.x"], harness.simulate(ssp_2b, stop_time=0.01)[f"{T}bearing_b.x"])
    run = cli("simulate", "--model", "two-bearing", "--stop-time", "0.01", "--out", tmp_path / "o")
    assert run.returncode == 0, run.stderr
    with np.load(tmp_path / "o" / "result.npz", allow_pickle=False) as data:
        assert np.array_equal(data["result"][f"{T}bearing_a.y"], api[f"{T}bearing_a.y"])
    assert (tmp_path / "o" / "result.csv").is_file()


def test_native_two_bearing_system_is_the_pythonfmu_one_bit_for_bit(fmu_dir, ssp_2b, monkeypatch):
    if not (fmu_dir / "native" / "EVCompressor2B.ssp").is_file():
        pytest.skip("no native TwoBearingRotor FMU: no native EVCompressor2B.ssp")
    monkeypatch.setenv("ROTORBEARING_DIST", str(fmu_dir))
    parameters = {f"{T}load_position": 0.02, "Unbalance.unbalance": 1e-6}
    native = harness.simulate(model="two-bearing", native=True, stop_time=0.05, parameters=parameters)
    python = harness.simulate(ssp_2b, stop_time=0.05, parameters=parameters)
    for name in (f"{T}x", f"{T}tilt_y", f"{T}bearing_a.x", f"{T}bearing_b.y", f"{T}friction_torque"):
        assert np.array_equal(native[name], python[name]), name


# -- analyze -------------------------------------------------------------------------------------
def test_stations_are_the_groups_with_x_and_y_that_hold_no_other():
    assert stations(["time", "x", "y", "vx"]) == [""]
    assert stations(["time", "MotorLoad.omega", "RotorBearing.x", "RotorBearing.y"]) == ["RotorBearing"]
    assert stations(["time", f"{T}x", f"{T}y", f"{T}bearing_a.x", f"{T}bearing_a.y", f"{T}bearing_b.x",
                     f"{T}bearing_b.y"]) == [f"{T}bearing_a", f"{T}bearing_b"]
    assert stations(["time", "x", "y", "bearing_a.x", "bearing_a.y", "bearing_b.x", "bearing_b.y"]) == \
        ["bearing_a", "bearing_b"]                    # the core's recorded run
    assert stations(["time", "A.x", "B.y"]) == []     # analysed as before: the first x and the first y


def test_analyze_reports_each_station_on_its_own_columns(off_centre, tmp_path):
    from harness.engine.results import write_npz
    report = analyze_file(write_npz(off_centre, tmp_path / "result.npz"), tmp_path / "a", transient=0.2)
    assert list(report["stations"]) == [f"{T}{b}" for b in BEARINGS]
    assert all((tmp_path / "a" / f"analysis_{b}.png").is_file() for b in BEARINGS)
    a, b = (report["stations"][f"{T}{s}"] for s in BEARINGS)
    assert b["mean_x_um"] > a["mean_x_um"]        # the load is nearer b
    # bearing b's report is the analysis of a file with only its columns, under plain names
    names = {"x": "bearing_b.x", "y": "bearing_b.y", "cage_angle": "bearing_b.cage_angle", "f_vc": "bearing_b.f_vc",
             "ax": "bearing_b.ax"}
    plain = np.empty(len(off_centre), dtype=[(n, "f8") for n in ["time", *names, "rotor_angle", "omega"]])
    plain["time"] = off_centre["time"]
    for name, column in names.items():
        plain[name] = off_centre[f"{T}{column}"]
    plain["rotor_angle"], plain["omega"] = off_centre["MotorLoad.rotor_angle"], off_centre["MotorLoad.omega"]
    alone = analyze_file(write_npz(plain, tmp_path / "plain.npz"), tmp_path / "b", transient=0.2, figure=False)
    assert alone == b
    run = cli("analyze", tmp_path / "result.npz", "--out", tmp_path / "c", "--transient", "0.2")
    assert run.returncode == 0, run.stderr
    assert run.stdout.count("TwoBearingRotor.bearing_") == 2 and "analysis_*.png" in run.stdout


# -- sweep ------------------------------------------------------------------------------------
def test_two_bearing_parameters_parse_by_flat_name():
    assert parse_vary("bearing_b.n_balls=9:11:3", "two-bearing") == ("bearing_b.n_balls", [9, 10, 11])
    assert parse_set("bearing_a.contact_stiffness=geometry", "two-bearing") == \
        ("bearing_a.contact_stiffness", "geometry")
    assert parse_set("load_position=0.01", "two-bearing") == ("load_position", 0.01)
    for bad, message in (("radial_clearance=0:1e-6:2", "unknown parameter 'radial_clearance'; known: speed_rpm, "
                                                       "the rotor's"),
                         ("bearing_a.n_balls=9:10:3", "bearing_a.n_balls takes whole numbers")):
        with pytest.raises(UserError, match=message):
            parse_vary(bad, "two-bearing")
    with pytest.raises(UserError, match="bearing_c.n_balls"):
        parse_set("bearing_c.n_balls=9", "two-bearing")


def test_a_per_bearing_clearance_moves_that_bearing_and_hardly_the_other():
    """In the paper's contact, delta = x cos(psi) + y sin(psi) - clearance: a station sits lower by
    about the clearance added to its bearing; the other station, whose bearing is unchanged, stays."""
    clearances = (0.0, 2e-6, 4e-6)
    rows = []
    for c in clearances:
        point, metrics, error = evaluate_point({"bearing_a.radial_clearance": c}, FAST, model="two-bearing")
        assert error is None, error
        rows.append(metrics)
    a = np.array([r["bearing_a.mean_x_um"] for r in rows])
    b = np.array([r["bearing_b.mean_x_um"] for r in rows])
    step_um = np.diff(clearances) * 1e6
    assert np.all(np.diff(a) > 0.8 * step_um) and np.all(np.diff(a) < 1.2 * step_um), a   # measured 1.05, 1.00
    assert np.all(np.abs(np.diff(b)) < 0.05 * step_um), b                                 # measured < 0.016
    assert set(rows[0]) == set(MODELS["two-bearing"].metrics)


def test_a_two_bearing_point_through_the_fmu_is_the_kernel_s(fmu_dir):
    settings = dataclasses.replace(FAST, fmu_path=str(fmu_dir / "TwoBearingRotor.fmu"))
    point = {"speed_rpm": 6000.0, "bearing_b.radial_clearance": 3e-6, "load_position": -0.01}
    _, kernel, error = evaluate_point(point, FAST, model="two-bearing")
    assert error is None, error
    _, fmu, error = evaluate_point(point, dataclasses.replace(settings, via_fmu=True), model="two-bearing")
    assert error is None, error
    assert np.isnan(fmu.pop("lyapunov")) and np.isnan(kernel.pop("lyapunov"))       # not asked for
    assert fmu == kernel            # the FMU steps the same kernel with the same inputs: bit for bit


@pytest.mark.slow
def test_two_bearing_sweep_on_dask_stores_each_bearing_s_figures(tmp_path):
    out = tmp_path / "sweep"
    counts = run_sweep([parse_vary("bearing_a.radial_clearance=0:4e-6:3", "two-bearing")],
                       {"bearing_a.n_balls": 9, "bearing_b.n_balls": 9}, out, workers=2,
                       settings=SweepSettings(transient=0.3, window=0.3, revolutions=20, lyapunov_time=0.3),
                       progress=False, model="two-bearing")
    assert counts == {"points": 3, "computed": 3, "failed": 0, "skipped": 0}
    with open(out / "sweep.csv") as f:
        rows = sorted(csv.DictReader(f), key=lambda r: float(r["bearing_a.radial_clearance"]))
    assert list(rows[0])[:3] == ["bearing_a.radial_clearance", "bearing_a.n_balls", "bearing_b.n_balls"]
    assert list(rows[0])[3:] == list(MODELS["two-bearing"].metrics)
    mean_a = [float(r["bearing_a.mean_x_um"]) for r in rows]
    assert mean_a == sorted(mean_a)
    assert all(float(r["lyapunov"]) < 0 for r in rows)          # balanced: regular motion
    assert (out / "sweep.png").is_file()
    again = run_sweep([parse_vary("bearing_a.radial_clearance=0:4e-6:3", "two-bearing")],
                      {"bearing_a.n_balls": 9, "bearing_b.n_balls": 9}, out, workers=2,
                      settings=SweepSettings(transient=0.3, window=0.3, revolutions=20, lyapunov_time=0.3),
                      progress=False, model="two-bearing")
    assert again["skipped"] == 3 and again["computed"] == 0
    # the same folder holds a two-bearing sweep: a rotor-bearing one with the same grid is refused
    with pytest.raises(UserError, match="holds a different sweep"):
        run_sweep([], {}, out, settings=SweepSettings(transient=0.3, window=0.3, revolutions=20, lyapunov_time=0.3))


# -- refusals ---------------------------------------------------------------------------------
@pytest.mark.parametrize("args,words", [
    (["simulate", "--model", "three-bearing"], ["--model", "'three-bearing'", "rotor-bearing", "two-bearing"]),
    (["simulate", "some.ssp", "--model", "two-bearing"], ["give a system or model, not both"]),
    (["sweep", "--model", "two-bearing", "--vary", "radial_clearance=0:1e-6:2"],
     ["unknown parameter 'radial_clearance'", "bearing_a.<name>"]),
    (["sweep", "--model", "two-bearing", "--vary", "speed_rpm=5000:6000:2", "--set", "bearing_a.n_balls=9.5"],
     ["bearing_a.n_balls = '9.5' is not allowed: must be an integer"]),
    (["sweep", "--model", "two-bearing", "--vary", "speed_rpm=5000:6000:2", "--set", "bearing_b.damping=-1"],
     ["bearing_b.damping = -1.0 is not allowed"]),
    (["sweep", "--model", "one-bearing", "--vary", "speed_rpm=5000:6000:2"],
     ["--model", "'one-bearing'", "rotor-bearing", "two-bearing"]),
    (["analyze", "result.npz", "--n-balls", "many"], ["--n-balls", "'many'"]),
    (["simulate", "--output-interval", "1.5e-4"], ["output_interval = 0.00015 is not allowed",
                                                   "whole number of steps (step = 0.0001 s)"]),
    (["simulate", "--output-interval", "1e-3", "--engine", "libcosim"], ["output_interval is not allowed with "
                                                                        "engine = 'libcosim'"]),
])
def test_bad_options_are_one_line_naming_the_option_the_value_and_what_is_allowed(args, words, tmp_path):
    run = cli(*args, "--out", tmp_path / "o")
    assert run.returncode == 2, run.stderr
    assert all(w in run.stderr for w in words), run.stderr
    assert len(run.stderr.strip().splitlines()) == 1 and "Traceback" not in run.stderr, run.stderr
    assert not (tmp_path / "o").exists()


def test_a_bad_model_is_refused_in_python_too():
    with pytest.raises(UserError, match="model = 'x' is not allowed: must be one of rotor-bearing, two-bearing"):
        harness.simulate(model="x")
    with pytest.raises(UserError, match="model = 'x' is not allowed"):
        run_sweep([], {}, "unused", model="x")
