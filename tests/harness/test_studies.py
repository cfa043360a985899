"""Sweeps, continuation, run-up and the stiffness from geometry."""
import csv
import math
import subprocess
import sys

import numpy as np
import pytest
from numpy.testing import assert_allclose

import rotorbearing as rb
from harness.errors import UserError
from harness.methods.sweep_store import grid, parse_set, parse_vary
from harness.studies.sweep import SweepSettings, evaluate_point, run_sweep
from rotorbearing.bearing.hertz import _ellipse, bearing_stiffness, stribeck_ratio

FAST = SweepSettings(transient=0.3, window=0.3, revolutions=20, lyapunov=False)


def cli(*args):
    return subprocess.run([sys.executable, "-m", "harness", *map(str, args)], capture_output=True, text=True,
                          timeout=900)


def test_grid_and_parsing():
    name, values = parse_vary("speed_rpm=1000:3000:3")
    assert (name, values) == ("speed_rpm", [1000.0, 2000.0, 3000.0])
    assert parse_vary("n_balls=9:11:3") == ("n_balls", [9, 10, 11])
    points = grid([parse_vary("speed_rpm=1000:2000:2"), parse_vary("n_balls=9:10:2")], {"damping": 150.0})
    assert len(points) == 4 and all(p["damping"] == 150.0 for p in points)
    for bad, message in (("speed=1:2:3", "unknown parameter 'speed'"), ("speed_rpm=1:2", "NAME=START:STOP:COUNT"),
                         ("n_balls=9:10:3", "whole numbers"), ("speed_rpm=a:2:3", "is not a number")):
        with pytest.raises(UserError, match=message):
            parse_vary(bad)
    assert parse_set("contact_stiffness=geometry") == ("contact_stiffness", "geometry")


def test_point_metrics_match_a_direct_run():
    point, metrics, error = evaluate_point({"speed_rpm": 5500.0, "n_balls": 9}, SweepSettings(lyapunov=True))
    assert error is None
    r = rb.simulate(rb.RotorBearingParameters(n_balls=9), stop_time=SweepSettings().stop_time(5500.0))
    settled = r["time"] >= 1.0
    assert_allclose(metrics["p2p_x_um"], np.ptp(r["x"][settled]) * 1e6, rtol=1e-12)
    assert_allclose(metrics["dominant_f_hz"], 324.8, atol=0.5)
    assert metrics["motion_class"] == "quasi-periodic"
    assert -100 < metrics["lyapunov"] < -60          # about -c/2m = -83 /s
    _, none, error = evaluate_point({"speed_rpm": 5500.0, "rotor_mass": -1.0}, FAST)
    assert none is None and "rotor_mass = -1.0 is not allowed" in error


@pytest.mark.slow
def test_sweep_stores_each_point_resumes_and_reports_failures(tmp_path):
    out = tmp_path / "sweep"
    varies = [parse_vary("speed_rpm=2000:8000:4"), parse_vary("radial_clearance=-3e-5:2e-6:2")]
    counts = run_sweep(varies, {"n_balls": 10}, out, workers=2, settings=FAST, progress=False)
    # a clearance below -20 um is refused by the parameters: those 4 points fail, the others are stored
    assert counts == {"points": 8, "computed": 4, "failed": 4, "skipped": 0}
    with open(out / "sweep.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 4 and list(rows[0])[:3] == ["speed_rpm", "radial_clearance", "n_balls"]
    assert set(rows[0]) >= {"mean_x_um", "p2p_x_um", "p2p_y_um", "dominant_f_hz", "motion_class", "lyapunov"}
    errors = (out / "sweep_errors.csv").read_text()
    assert errors.count("radial_clearance = -3e-05 is not allowed") == 4
    again = run_sweep(varies, {"n_balls": 10}, out, workers=1, settings=FAST, progress=False)
    assert again["computed"] == 0 and again["skipped"] == 4 and again["failed"] == 4
    with pytest.raises(UserError, match="holds a different sweep"):
        run_sweep(varies, {"n_balls": 11}, out, workers=1, settings=FAST, progress=False)


@pytest.fixture(scope="module")
def scheduler():
    """One Dask cluster for the store tests (a rerun then costs a connection, not a cluster)."""
    from dask.distributed import LocalCluster
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None,
                      scheduler_kwargs={"dashboard": False}) as cluster:
        yield cluster.scheduler_address


STORE_VARIES = "speed_rpm=3000:6000:3"


def store_sweep(out, scheduler):
    return run_sweep([parse_vary(STORE_VARIES)], {"n_balls": 9}, out, scheduler=scheduler, settings=FAST,
                     progress=False)


def stored_rows(out):
    """sweep.csv as csv.DictReader reads it; every row whole."""
    with open(out / "sweep.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert all(None not in r and None not in r.values() for r in rows), rows
    return rows


@pytest.fixture(scope="module")
def clean_sweep(tmp_path_factory, scheduler):
    out = tmp_path_factory.mktemp("clean") / "sweep"
    assert store_sweep(out, scheduler)["computed"] == 3
    return out, (out / "sweep.csv").read_bytes()


def assert_same_points(out, clean):
    """Each point stored exactly once, with the figures of the uncut run."""
    rows = stored_rows(out)
    expected = {r["speed_rpm"]: r for r in csv.DictReader(clean.decode().splitlines())}
    assert sorted(r["speed_rpm"] for r in rows) == sorted(expected), rows
    for r in rows:
        assert r == expected[r["speed_rpm"]]


@pytest.mark.slow
def test_a_cut_short_only_copy_of_a_point_is_recomputed_and_stored_once(tmp_path, clean_sweep, scheduler):
    # the last line is the only copy of its point: cut it at several bytes,
    # as a process killed while writing it would; rerun, twice
    clean_out, clean = clean_sweep
    last = clean.rindex(b"\n", 0, len(clean) - 1) + 1
    cuts = sorted({last, last + 1, last + 5, (last + len(clean)) // 2, len(clean) - 2, len(clean) - 1})
    for cut in cuts:
        out = tmp_path / f"cut{cut}"
        out.mkdir()
        (out / "sweep.json").write_bytes((clean_out / "sweep.json").read_bytes())
        (out / "sweep.csv").write_bytes(clean[:cut])
        counts = store_sweep(out, scheduler)
        assert counts["computed"] == 1 and counts["skipped"] == 2, (cut, counts)
        assert (out / "sweep.csv").read_bytes().endswith(b"\n")
        assert_same_points(out, clean)
    assert store_sweep(out, scheduler)["computed"] == 0                    # and a further rerun has nothing to do
    assert_same_points(out, clean)
    # a cut inside the header (no row whole yet): every point is computed
    out = tmp_path / "header"
    out.mkdir()
    (out / "sweep.json").write_bytes((clean_out / "sweep.json").read_bytes())
    (out / "sweep.csv").write_bytes(clean[:7])
    assert store_sweep(out, scheduler)["computed"] == 3
    assert_same_points(out, clean)


KILL_MID_WRITE = """
import os, signal, sys
sys.path.insert(0, {root!r})
real_write = os.write
rows = []
def write(fd, data):
    # the second row of sweep.csv: half of it reaches the file, then the process dies
    if os.readlink(f"/proc/self/fd/{{fd}}").endswith("sweep.csv"):
        rows.append(data)
        if len(rows) == 2:
            real_write(fd, data[:len(data) // 2])
            os.kill(os.getpid(), signal.SIGKILL)
    return real_write(fd, data)
os.write = write
from harness.methods.sweep_store import parse_vary
from harness.studies.sweep import SweepSettings, run_sweep
run_sweep([parse_vary({varies!r})], {{"n_balls": 9}}, {out!r}, scheduler={scheduler!r},
          settings=SweepSettings(transient=0.3, window=0.3, revolutions=20, lyapunov=False), progress=False)
"""


def test_a_sweep_killed_while_writing_a_row_loses_no_point(tmp_path, clean_sweep, scheduler):
    from conftest import ROOT
    out = tmp_path / "sweep"
    script = KILL_MID_WRITE.format(root=str(ROOT), varies=STORE_VARIES, out=str(out), scheduler=scheduler)
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert run.returncode == -9, run.stderr[-2000:]         # killed, in the middle of the second row
    torn = (out / "sweep.csv").read_bytes()
    assert not torn.endswith(b"\n") and torn.count(b"\n") == 2, torn
    counts = store_sweep(out, scheduler)
    assert counts["computed"] == 2 and counts["skipped"] == 1, counts
    assert_same_points(out, clean_sweep[1])


def test_a_second_sweep_into_the_same_folder_is_refused_while_one_runs(tmp_path):
    from harness.methods.sweep_store import SweepStore
    with SweepStore(tmp_path, ["speed_rpm"], {"vary": {}}):
        with pytest.raises(UserError, match="in use by another sweep"):
            SweepStore(tmp_path, ["speed_rpm"], {"vary": {}})
    SweepStore(tmp_path, ["speed_rpm"], {"vary": {}}).close()      # free again


@pytest.mark.slow
def test_sweep_cli_and_via_fmu_agree(tmp_path, fmu_dir):
    common = ["--vary", "speed_rpm=4000:6000:2", "--set", "n_balls=11", "--transient", "0.3", "--window", "0.3",
              "--revolutions", "20", "--no-lyapunov", "--workers", "1", "--quiet"]
    a = cli("sweep", *common, "--out", tmp_path / "a")
    assert a.returncode == 0, a.stderr
    import os
    env = {**os.environ, "ROTORBEARING_DIST": str(fmu_dir)}
    b = subprocess.run([sys.executable, "-m", "harness", "sweep", *common, "--via-fmu", "--out", str(tmp_path / "b")],
                       capture_output=True, text=True, timeout=900, env=env)
    assert b.returncode == 0, b.stderr
    ra, rb_ = (list(csv.DictReader(open(tmp_path / d / "sweep.csv"))) for d in ("a", "b"))
    key = lambda r: float(r["speed_rpm"])
    for x, y in zip(sorted(ra, key=key), sorted(rb_, key=key)):
        assert_allclose(float(x["p2p_x_um"]), float(y["p2p_x_um"]), rtol=1e-9)
        assert x["motion_class"] == y["motion_class"]
    bad = cli("sweep", "--vary", "speed=1:2:2", "--out", tmp_path / "c")
    assert bad.returncode == 2 and "unknown parameter 'speed'" in bad.stderr and "Traceback" not in bad.stderr


def test_bifurcation_continuation_shows_the_jumps_and_hysteresis_near_8900_rpm(tmp_path):
    # 9 balls: two responses coexist between about 8850 and 8950 rpm; going up the
    # response stays on the lower one and jumps to the upper one after 8900 rpm, coming
    # down it stays on the upper one and drops after 8900 (checked with 2 s of settling:
    # the same figures)
    run = cli("bifurcation", "--vary", "speed_rpm=8700:9100:5", "--n-balls", "9", "--settle", "0.3",
              "--revolutions", "20", "--workers", "2", "--quiet", "--out", tmp_path)
    assert run.returncode == 0, run.stderr
    rows = list(csv.DictReader(open(tmp_path / "response.csv")))
    assert len(rows) == 10 and {r["direction"] for r in rows} == {"up", "down"}
    p2p = {(r["direction"], float(r["speed_rpm"])): float(r["p2p_x_um"]) for r in rows}
    print(sorted(p2p.items()))
    assert p2p["down", 8900.0] > 1.4 * p2p["up", 8900.0]                 # hysteresis: two responses
    for speed in (8700.0, 9000.0, 9100.0):                              # one response
        assert_allclose(p2p["up", speed], p2p["down", speed], rtol=0.02, err_msg=str(speed))
    assert p2p["up", 9000.0] > 1.3 * p2p["up", 8900.0] and p2p["up", 8900.0] < 1.2 * p2p["up", 8800.0]   # jump up
    assert p2p["down", 8900.0] > 1.5 * p2p["down", 8800.0]              # jump down
    # the Poincaré samples of the two coexisting responses at 8900 rpm do not overlap
    samples = list(csv.DictReader(open(tmp_path / "bifurcation.csv")))
    at = {d: [float(r["poincare_x_um"]) for r in samples if r["direction"] == d and float(r["speed_rpm"]) == 8900.0]
          for d in ("up", "down")}
    assert len(at["up"]) >= 19 and len(at["down"]) >= 19
    assert np.ptp(at["down"]) > 1.4 * np.ptp(at["up"])
    assert (tmp_path / "bifurcation.png").read_bytes()[:4] == b"\x89PNG"


def test_the_response_falls_steeply_near_13400_rpm_the_same_both_ways():
    # 9 balls: the resonance band ends in a fall of the peak-to-peak by 4x within
    # 100 rpm, without hysteresis (up and down agree once settled for 1 s)
    from harness.methods.continuation import BranchSettings, run_branch
    values = [13200.0, 13300.0, 13400.0, 13500.0]
    settings = BranchSettings(settle=1.0, revolutions=60)
    up, down = (run_branch("speed_rpm", values, {"n_balls": 9}, d, settings) for d in ("up", "down"))
    p2p_up = np.array([row[2] for row in up])
    p2p_down = np.array([row[2] for row in down])[::-1]
    print("p2p x [µm] up", p2p_up * 1e6, "down", p2p_down * 1e6)
    assert_allclose(p2p_up, p2p_down, rtol=0.02)
    assert p2p_up[1] > 3.0 * p2p_up[2] and p2p_up[0] > p2p_up[1] and abs(p2p_up[3] / p2p_up[2] - 1) < 0.1


def test_runup_spectrogram_follows_the_order_lines(tmp_path):
    run = cli("runup", "--start-rpm", "2000", "--end-rpm", "8000", "--duration", "1.0", "--unbalance", "5e-6",
              "--quiet", "--out", tmp_path)
    assert run.returncode == 0, run.stderr
    data = np.load(tmp_path / "runup.npz")
    f, speed, amp = data["frequency_hz"], data["speed_rpm"], data["amplitude_m"]
    # the 1x line carries the unbalance response: at each speed the strongest line below 1.5x is at 1x
    for j in range(2, len(speed) - 2, 5):
        below = f < 1.5 * speed[j] / 60
        assert abs(f[below][np.argmax(amp[below, j])] - speed[j] / 60) <= 2 * (f[1] - f[0]) + speed[j] / 60 * 0.05
    assert (tmp_path / "runup.png").is_file() and (tmp_path / "result.csv").is_file()


def test_hertz_stiffness_of_a_6002_gives_the_papers_value():
    k = bearing_stiffness(4.762e-3, 9.37e-3 + 14.43e-3, 0.52, 0.52, 208e9, 0.3)
    assert_allclose(k.total, 7.055e9, rtol=0.03)
    approx = bearing_stiffness(4.762e-3, 23.8e-3, exact=False)
    assert_allclose(approx.total, k.total, rtol=0.02)     # Hamrock-Brewe is good to a few per cent
    # the exact ellipse: a circle for equal radii, and Hamrock-Brewe's curve fit elsewhere
    assert _ellipse(1.0 + 1e-6, True)[0] == pytest.approx(1.0, abs=1e-3)
    for alpha in (2.0, 10.0, 50.0):
        assert_allclose(_ellipse(alpha, True)[0], alpha ** (2 / math.pi), rtol=0.04)


def test_static_load_distribution_against_stribeck():
    assert_allclose(stribeck_ratio(200), 4.37, rtol=0.01)      # Stribeck's continuous limit
    for n in (9, 11):
        p = rb.RotorBearingParameters(n_balls=n, radial_clearance=0.0, omega=0.0, y_start=0.0, x_start=1e-6)
        model = rb.RotorBearingModel(p)
        model.advance(1.0, rb.Inputs(omega=0.0))
        _, _, _, q_max = model.bearing_outputs()
        assert_allclose(n * q_max / p.radial_load, stribeck_ratio(n), rtol=1e-9)
        assert 4.0 < n * q_max / p.radial_load < 4.8


def same(a, b):
    """Equal sweep figures (the Lyapunov exponent, NaN when not computed, left out)."""
    drop = lambda m: {k: v for k, v in m.items() if k != "lyapunov"}
    return drop(a) == drop(b)


def test_contact_stiffness_from_geometry_in_a_sweep_point():
    # "geometry" is the Hertz stiffness of the point's own ball and races (conformity 0.52,
    # E = 208 GPa, nu = 0.3): the same point as with that number given
    from rotorbearing.bearing.hertz import stiffness_for
    k = bearing_stiffness(4.762e-3, 9.37e-3 + 14.43e-3, 0.52, 0.52, 208e9, 0.3).total
    assert_allclose(stiffness_for(4.762e-3, 9.37e-3, 14.43e-3), k, rtol=1e-12)
    _, geometry, error = evaluate_point({"speed_rpm": 5500.0, "contact_stiffness": "geometry"}, FAST)
    assert error is None, error
    _, given, _ = evaluate_point({"speed_rpm": 5500.0, "contact_stiffness": stiffness_for(4.762e-3, 9.37e-3, 14.43e-3)},
                                 FAST)
    _, paper, _ = evaluate_point({"speed_rpm": 5500.0}, FAST)
    assert same(geometry, given)
    # 2 % stiffer than the paper's 7.055e9: the balls deflect less, (k/7.055e9)^(-2/3) at rest
    assert geometry["mean_x_um"] < paper["mean_x_um"]
    # the point's own ball diameter is used
    small = {"speed_rpm": 5500.0, "ball_diameter": 4.0e-3}
    assert same(evaluate_point({**small, "contact_stiffness": "geometry"}, FAST)[1],
                evaluate_point({**small, "contact_stiffness": stiffness_for(4.0e-3, 9.37e-3, 14.43e-3)}, FAST)[1])


def test_a_rotor_turning_backwards_is_the_mirror_image():
    # -5500 rpm with y_start mirrored is the +5500 rpm run mirrored in x (y -> -y): the
    # same figures and the same motion class, the Poincaré section included
    forward = evaluate_point({"speed_rpm": 5500.0, "n_balls": 9}, FAST)[1]
    backward = evaluate_point({"speed_rpm": -5500.0, "n_balls": 9, "y_start": -1e-6}, FAST)[1]
    assert forward["motion_class"] == backward["motion_class"] != "undetermined (too few revolutions)"
    for key in ("mean_x_um", "p2p_x_um", "p2p_y_um", "dominant_f_hz"):
        assert_allclose(backward[key], forward[key], rtol=1e-9)
    from harness.analysis import signals as an
    runs = [rb.simulate(rb.RotorBearingParameters(n_balls=9, omega=sign * 5500 * rb.RPM, y_start=sign * 1e-6),
                        stop_time=0.5, output_interval=1e-4) for sign in (1, -1)]
    a, b = (an.poincare_section(r["time"], r["x"], r["y"], r["vx"], r["vy"], r["rotor_angle"], 2 * math.pi,
                                np.full(len(r), sign * 5500 * rb.RPM), 0.2) for r, sign in zip(runs, (1, -1)))
    assert len(a.x) == len(b.x) == 27             # 0.3 s at 91.7 rev/s
    assert_allclose(b.time, a.time, rtol=1e-12)
    assert_allclose(b.x, a.x, rtol=1e-9)
    assert_allclose(b.y, -a.y, rtol=1e-9, atol=1e-9 * np.abs(a.y).max())


def test_a_standing_rotor_in_a_sweep_is_sized_in_time_and_settles_statically(tmp_path):
    from static_solutions import static_root
    point, metrics, error = evaluate_point({"speed_rpm": 0.0, "n_balls": 9}, FAST)
    assert error is None, error
    p = rb.RotorBearingParameters(n_balls=9, omega=0.0)
    assert_allclose(metrics["mean_x_um"], static_root(p, 0.0) * 1e6, rtol=1e-9)   # the static equilibrium
    assert metrics["p2p_x_um"] < 1e-6 and metrics["motion_class"] == "undetermined (too few revolutions)"
    assert_allclose(FAST.stop_time(0.0), FAST.transient + FAST.window, rtol=1e-12)
    # a speed whose revolutions would take years is refused before any cluster starts
    with pytest.raises(UserError, match=r"speed_rpm = 1e-06: .* more than 1e\+07"):
        run_sweep([parse_vary("speed_rpm=0:1e-6:2")], {}, tmp_path / "s", settings=FAST, progress=False)
    assert not (tmp_path / "s" / "sweep.csv").exists()


def test_a_bifurcation_diagram_refuses_a_standing_rotor(tmp_path):
    from harness.studies.bifurcation import run_bifurcation
    with pytest.raises(UserError, match="speed_rpm = 0.0 is not allowed in a bifurcation diagram"):
        run_bifurcation("speed_rpm=0:1000:2", [9], {}, tmp_path, progress=False)
    with pytest.raises(UserError, match="more than 1e\\+07"):
        run_bifurcation("speed_rpm=1e-6:1000:2", [9], {}, tmp_path, progress=False)


@pytest.mark.slow
def test_sweep_runs_unchanged_on_an_existing_scheduler(tmp_path):
    from dask.distributed import LocalCluster
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None,
                      scheduler_kwargs={"dashboard": False}) as cluster:
        counts = run_sweep([parse_vary("speed_rpm=3000:6000:3")], {"n_balls": 9}, tmp_path / "s",
                           scheduler=cluster.scheduler_address, settings=FAST, progress=False)
    assert counts == {"points": 3, "computed": 3, "failed": 0, "skipped": 0}
    with pytest.raises(UserError, match="cannot reach the Dask scheduler"):
        run_sweep([parse_vary("speed_rpm=3000:6000:3")], {"n_balls": 9}, tmp_path / "t",
                  scheduler="tcp://127.0.0.1:9", settings=FAST, progress=False)


def test_stiffness_command_prints_the_hertz_figures():
    run = cli("stiffness")
    assert run.returncode == 0, run.stderr
    exact = bearing_stiffness(4.762e-3, 9.37e-3 + 14.43e-3, 0.52, 0.52, 208e9, 0.3)
    approx = bearing_stiffness(4.762e-3, 9.37e-3 + 14.43e-3, exact=False)
    assert f"exact {exact.total:.4g}" in run.stdout and f"Hamrock-Brewe {approx.total:.4g}" in run.stdout, run.stdout
    assert f"for 11 balls, zero clearance: {stribeck_ratio(11):.4g}" in run.stdout, run.stdout
    # the figures of docs/sweeps-and-dynamics.md: 7.21e9 exact, 7.24e9 Hamrock-Brewe, 2 % from the paper's 7.055e9, Stribeck 4.364
    assert (round(exact.total, -7), round(approx.total, -7), round(stribeck_ratio(11), 3)) == (7.21e9, 7.24e9, 4.364)
    assert_allclose(exact.total / 7.055e9, 1.02, atol=0.005)


def test_bearing_frequencies_against_a_published_bearing_and_the_papers_cage_ratio():
    from rotorbearing.bearing.frequencies import characteristic_frequencies
    # the Case Western Reserve bearing data centre's 6205-2RS (9 balls, D = 0.3126 in, pitch
    # 1.537 in), in multiples of the shaft speed: BPFI 5.4152, BPFO 3.5848, FTF 0.39828,
    # and 4.7135 for twice the ball spin
    f = characteristic_frequencies(1.0, 9, 0.3126, 1.537)
    assert_allclose([f.bpfi, f.bpfo, f.ftf, 2 * f.bsf], [5.4152, 3.5848, 0.39828, 4.7135], rtol=2e-4)
    # the 6002 at 5500 rpm: the paper's f_vc (cage ratio R_in/(R_in+R_out)) is 1.6 % below the BPFO
    p = rb.RotorBearingParameters(n_balls=9)
    f_vc = rb.varying_compliance_frequency(p.omega, 9, p.inner_race_radius, p.outer_race_radius)
    bpfo = characteristic_frequencies(p.omega / (2 * math.pi), 9, p.ball_diameter,
                                      p.inner_race_radius + p.outer_race_radius).bpfo
    assert_allclose(f_vc / bpfo - 1, -0.016, atol=0.0005)


@pytest.mark.parametrize("n_balls,speed_rpm", [(9, 12200.0), (9, 13000.0), (9, 12100.0), (11, 5400.0), (10, 11800.0)])
def test_the_balanced_rotor_stays_regular_where_its_exponent_is_largest(n_balls, speed_rpm):
    # the five points of the 453-point sweep in docs/sweeps-and-dynamics.md (1000-16000 rpm, 9-11 balls) with the
    # largest exponents: +0.87, +0.56, +0.56, +0.22, +0.04 /s, all below chaos (+1 /s)
    _, metrics, error = evaluate_point({"speed_rpm": speed_rpm, "n_balls": n_balls}, SweepSettings())
    assert error is None, error
    print(n_balls, speed_rpm, metrics["lyapunov"])
    assert metrics["lyapunov"] <= 0.9 and metrics["motion_class"] == "quasi-periodic", metrics
