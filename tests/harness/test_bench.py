"""The benchmark suite runs and writes every figure (no assertion on times)."""
import json
import os
import shutil
import subprocess
import sys

import pytest

pytestmark = pytest.mark.slow     # long: left out of the quick run (python -m pytest --all runs it)

KEYS = {"kernel_steps_per_s", "scipy_ratio", "fmu_rtf_dostep_1e-05", "fmu_rtf_dostep_0.0001", "fmu_rtf_dostep_0.001",
        "fmu_rtf_simulate_fmu_0.0001", "coupled_rtf", "coupled_fmu_share", "coupled_master_share", "paper_study_s",
        "sweep_points_per_s_1", "sweep_points_per_s_2", "sweep_scaling_efficiency", "fmu_start_cold_s",
        "fmu_start_warm_s", "evcompressor_fmu_rtf", "machine", "native_coupled_rtf", "native_coupled_rtf_0.01",
        "two_bearing_kernel_steps_per_s", "two_bearing_kernel_ratio_to_rotorbearing", "kernel_3d_ratio",
        "kernel_3d_preloaded_ratio", "kernel_3d_steps_per_s", "quasi_static_rtf", "quasi_static_speedup_0.1"}


def test_quick_bench_writes_every_figure(tmp_path, fmu_dir):
    out = tmp_path / "bench.json"
    run = subprocess.run([sys.executable, "-m", "harness", "bench", "--quick", "--quiet", "--json", str(out)],
                         capture_output=True, text=True, timeout=900, env={**os.environ, "ROTORBEARING_DIST": str(fmu_dir)})
    assert run.returncode == 0, run.stderr
    figures = json.loads(out.read_text())
    assert KEYS <= set(figures), KEYS - set(figures)
    assert figures["scipy_agreement_rel_p2p"] < 1e-3        # both integrators gave the same trajectory
    robustness = {"robustness_points_per_s_1", "robustness_points_per_s_2", "robustness_scaling_efficiency"}
    assert robustness <= set(figures), robustness - set(figures)
    if shutil.which("gcc"):          # the plain C host's figure, skipped without a compiler
        assert figures["native_dostep_ratio_1e-4_to_1e-2"] > 0.0, figures


@pytest.mark.parametrize("label", ["sweep", "robustness"])
def test_a_points_time_is_split_into_its_parts_and_dasks(label):
    # the parts are timed inside the tasks of the 1-worker run; what they do not cover of its wall
    # time per point is Dask's: every share is a fraction and they add up to 1
    from harness import bench
    figures = (bench.bench_sweep if label == "sweep" else bench.bench_robustness)(quick=True)
    parts = [f"{label}_share_{part}" for part in (*bench.PARTS, "overhead")]
    assert set(parts) <= set(figures), set(parts) - set(figures)
    assert sum(figures[k] for k in parts) == pytest.approx(1.0, abs=1e-9)
    for key in parts[:3]:
        assert 0.0 < figures[key] < 1.0, (key, figures[key])
    assert figures[f"{label}_point_s_1"] == pytest.approx(1.0 / figures[f"{label}_points_per_s_1"])
    assert 0.0 < figures[f"{label}_point_cpu_s"] < 10.0
