"""The paper study (the main job): its report, its figures, the paper's claims."""
import json
import subprocess
import sys

import numpy as np
import pytest

KEYS = {"f_vc_hz", "f_rot_hz", "mean_x_um", "p2p_x_um", "p2p_y_um", "amp_fvc_x_um", "amp_fvc_y_um",
        "peaks_x", "peaks_y", "motion_class", "motion_class_ball_passage", "indicators"}


@pytest.fixture(scope="module")
def study(fmu_dir, tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    run = subprocess.run([sys.executable, "-m", "harness", "paper", "--out", str(out)], capture_output=True,
                         text=True, timeout=900, env={**__import__("os").environ, "ROTORBEARING_DIST": str(fmu_dir)})
    assert run.returncode == 0, run.stderr
    return out, json.loads((out / "paper_report.json").read_text()), run.stdout


def test_report_keys_and_files(study):
    out, doc, stdout = study
    for n in ("9", "10", "11"):
        assert KEYS <= set(doc[n]), set(doc[n]) ^ KEYS
        assert 1 <= len(doc[n]["peaks_x"]) <= 5 and 1 <= len(doc[n]["peaks_y"]) <= 5
        assert all(set(p) == {"f_hz", "amp_um", "label"} for p in doc[n]["peaks_x"] + doc[n]["peaks_y"])
        assert set(doc[n]["indicators"]) == {"revolution", "ball_passage"}
        assert doc[n]["indicators"]["revolution"]["section_points"] >= 200
        png = (out / f"fig_n{n}.png").read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 50_000
    md = (out / "paper_report.md").read_text()
    assert "| amplitude at f_vc, vertical = x [µm] | 0.287 | 0.167 | 0.117 |" in md
    assert "vertical* is x" in md
    assert "wrote" in stdout and "quasi-periodic" in stdout


def test_frequencies_and_the_dominant_line(study):
    _, doc, _ = study
    for n, f_vc in (("9", 324.80), ("10", 360.89), ("11", 396.98)):
        assert doc[n]["f_vc_hz"] == pytest.approx(f_vc, abs=0.01)
        assert doc[n]["peaks_x"][0]["label"] == "f_vc" and doc[n]["peaks_y"][0]["label"] == "f_vc"
        assert doc[n]["peaks_x"][1]["label"] == "2 f_vc"


def test_papers_physical_claims(study):
    _, doc, _ = study
    amp = [doc[n]["amp_fvc_x_um"] for n in ("9", "10", "11")]
    mean = [doc[n]["mean_x_um"] for n in ("9", "10", "11")]
    assert amp[0] > amp[1] > amp[2]          # fewer balls, stronger varying compliance
    assert mean[0] > mean[1] > mean[2]       # more balls, stiffer: the centre moves toward zero
    assert 2.6 < mean[2] < mean[0] < 2.9


def test_balanced_rotor_is_periodic_at_the_ball_passage(study):
    _, doc, _ = study
    for n in ("9", "10", "11"):
        assert doc[n]["motion_class_ball_passage"] == "synchronous"
        assert doc[n]["motion_class"] == "quasi-periodic"      # a closed curve once per revolution
        assert abs(doc[n]["indicators"]["revolution"]["k_01"]) < 0.3


def test_analyze_reproduces_the_study_post_processing(tmp_path, fmu_dir):
    import harness
    from harness.analyze import analyze_file
    result = harness.simulate(fmu_dir / "EVCompressor.ssp", stop_time=3.0, parameters={"RotorBearing.n_balls": 10})
    from harness.results import write_csv
    # a foreign tool's file: plain names, no velocities, no angles
    names = ["time", "x", "y"]
    plain = np.empty(len(result), dtype=[(n, "f8") for n in names])
    plain["time"], plain["x"], plain["y"] = result["time"], result["RotorBearing.x"], result["RotorBearing.y"]
    write_csv(plain, tmp_path / "foreign.csv")
    run = subprocess.run([sys.executable, "-m", "harness", "analyze", str(tmp_path / "foreign.csv"), "--out",
                          str(tmp_path / "a"), "--n-balls", "10", "--speed-rpm", "5500"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    report = json.loads((tmp_path / "a" / "analysis_report.json").read_text())
    own = analyze_file(_npz(result, tmp_path), tmp_path / "b", n_balls=10)
    assert report["f_vc_hz"] == pytest.approx(360.89, abs=0.01)
    assert report["amp_fvc_x_um"] == pytest.approx(own["amp_fvc_x_um"], rel=1e-3)
    assert report["motion_class_ball_passage"] == own["motion_class_ball_passage"] == "synchronous"
    run = subprocess.run([sys.executable, "-m", "harness", "analyze", str(tmp_path / "foreign.csv"), "--out",
                          str(tmp_path / "c")], capture_output=True, text=True)
    assert run.returncode == 2 and "give --speed-rpm" in run.stderr


def _npz(result, tmp_path):
    from harness.results import write_npz
    return write_npz(result, tmp_path / "result.npz")
