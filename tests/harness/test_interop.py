"""The FMUs in other masters: libcosim (C++, through libcosimpy) and a plain
C program, as a non-Python simulation tool would load them."""
import json
import os
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest
from numpy.testing import assert_allclose

import harness
import rotorbearing as rb

HERE = Path(__file__).resolve().parents[1]    # tests/: the helpers, c_host/


@pytest.fixture(scope="module")
def libcosim(fmu_dir):
    run = subprocess.run([sys.executable, str(HERE / "interop_libcosim.py"), str(fmu_dir / "EVCompressor.ssp"),
                          str(fmu_dir), "100000"], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr[-3000:]
    return {k: (np.array(t), np.array(v)) for k, (t, v) in json.loads(run.stdout.splitlines()[-1]).items()}


def on_common_times(result, column, times, values):
    t = np.round(result["time"], 9)
    mine, theirs = np.isin(t, np.round(times, 9)), np.isin(np.round(times, 9), t)
    assert mine.sum() >= len(times) - 2
    return result[column][mine], values[theirs]


def test_ssp_system_in_libcosim_equals_the_harness_at_constant_speed(libcosim, fmu_dir):
    # balanced at 5500 rpm the inputs never change: both masters must give the same numbers
    times, values = libcosim["system_default"]
    ours = harness.simulate(fmu_dir / "EVCompressor.ssp", stop_time=0.05, outputs=["RotorBearing.x"])
    a, b = on_common_times(ours, "RotorBearing.x", times, values)
    assert np.array_equal(a, b)


#: the run-up that interop_libcosim.py runs: 3000 -> 6000 rpm from 0.15 s to 0.25 s,
#: after the start transient (settled from 0.15 s, see test_coupling.SETTLED), to 0.3 s
RUN_UP = {"MotorLoad.speed_start_rpm": 3000.0, "MotorLoad.speed_end_rpm": 6000.0, "MotorLoad.ramp_start": 0.15,
          "MotorLoad.ramp_time": 0.1}
UNBALANCE = 2e-6


@pytest.fixture(scope="module")
def run_up_reference():
    from rotorbearing.reference.coupled import simulate_coupled
    from rotorbearing.drive.motor import MotorParameters
    from rotorbearing.drive.unbalance import UnbalanceParameters
    motor = MotorParameters(**{k.split(".")[1]: v for k, v in RUN_UP.items()})
    return simulate_coupled(rb.RotorBearingParameters(unbalance=0.0), motor, UnbalanceParameters(unbalance=UNBALANCE),
                            stop_time=0.3, output_interval=1e-4)


def settled_rms(times, values, reference):
    """RMS of values - reference x on the settled run-up, over the reference's peak-to-peak there."""
    from test_coupling import SETTLED
    a, b = on_common_times(reference, "x", times, values)
    settled = reference["time"][np.isin(np.round(reference["time"], 9), np.round(times, 9))] >= SETTLED
    return np.sqrt(np.mean((a - b)[settled] ** 2)) / np.ptp(a[settled])


def test_ssp_run_up_in_libcosim_agrees_with_the_monolithic_reference(libcosim, run_up_reference):
    # the same check as the harness's (test_coupling): settled RMS error within 1 % of the
    # settled peak-to-peak at 1e-4 s, and an unbalance 10 % too large fails it
    right = settled_rms(*libcosim["system_runup"], run_up_reference)
    wrong = settled_rms(*libcosim["system_runup_wrong_unbalance"], run_up_reference)
    print(f"libcosim, settled rms error / p2p: {right:.3g}; with 10 % too much unbalance {wrong:.3g}")
    assert right <= 0.01 < wrong


def test_ssp_run_up_in_libcosim_agrees_with_the_harness(libcosim, fmu_dir, run_up_reference):
    # libcosim's fixed-step algorithm passes a feedthrough output (the Unbalance
    # force) on one step late; the harness propagates it within the step.  The
    # difference is first order in the step: 0.12 % of the settled peak-to-peak
    # at 1e-4 s, 0.06 % at 5e-5 s.
    from test_coupling import SETTLED
    differences = []
    for key, step in (("system_runup", 1e-4), ("system_runup_half_step", 5e-5)):
        times, values = libcosim[key]
        ours = harness.simulate(fmu_dir / "EVCompressor.ssp", stop_time=0.3, step=step, outputs=["RotorBearing.x"],
                                parameters={**RUN_UP, "Unbalance.unbalance": UNBALANCE})
        a, b = on_common_times(ours, "RotorBearing.x", times, values)
        settled = ours["time"][np.isin(np.round(ours["time"], 9), np.round(times, 9))] >= SETTLED
        differences.append(np.max(np.abs(a - b)[settled]) / np.ptp(a[settled]))
    print("libcosim against the harness, settled max difference / p2p at 1e-4 and 5e-5 s:", differences)
    assert 0.0 < differences[0] <= 0.01
    assert 1.8 < differences[0] / differences[1] < 2.2        # first order in the step


def test_each_fmu_alone_in_libcosim(libcosim):
    t, x = libcosim["alone_RotorBearing"]
    core = rb.simulate(rb.RotorBearingParameters(), stop_time=0.02, output_interval=1e-4)
    a, b = on_common_times(core, "x", t, x)
    assert_allclose(b, a, rtol=0, atol=1e-12 * np.abs(a).max())
    assert_allclose(libcosim["alone_MotorLoad"][1], 5500 * rb.RPM, rtol=1e-12)
    assert_allclose(libcosim["alone_Unbalance"][1], 1e-6 * (5500 * rb.RPM) ** 2, rtol=1e-12)


@pytest.mark.parametrize("name, variable", [("EVCompressor", "x_p2p"), ("EVCompressor2B", "bearing_a.x_p2p")])
def test_the_system_fmus_in_libcosim_at_10_ms_are_fmpys_run(libcosim, fmu_dir, name, variable):
    """Another master steps the composite at a system tool's step: the interval output over each 10 ms is
    fmpy's, bit for bit (the same binaries, the same calls)."""
    t, values = libcosim[f"system_fmu_{name}"]
    fmu = fmpy.simulate_fmu(str(fmu_dir / "native" / f"{name}.fmu"), stop_time=0.2, step_size=1e-2,
                            output_interval=1e-2, output=[variable])
    a, b = on_common_times(fmu, variable, t, values)
    assert len(a) >= 19 and np.array_equal(a, b)
    assert np.all(a[1:] > 0.0)


@pytest.fixture(scope="module")
def c_host(tmp_path_factory):
    headers = Path(fmpy.__file__).parent / "c-code"       # the FMI 2.0 headers fmpy ships
    exe = tmp_path_factory.mktemp("c_host") / "fmu_host"
    run = subprocess.run(["gcc", "-O1", "-Wall", "-Werror", f"-I{headers}", "-o", str(exe),
                          str(HERE / "c_host" / "fmu_host.c"), "-ldl"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return exe


def libpython():
    return str(Path(sysconfig.get_config_var("LIBDIR")) / sysconfig.get_config_var("LDLIBRARY"))


def run_c_host(exe, fmu, tmp_path, output, stop, step, starts=(), env=None):
    unzipped = tmp_path / fmu.stem
    with zipfile.ZipFile(fmu) as z:
        z.extractall(unzipped)
    md = fmpy.read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    args = [str(exe), str(unzipped), md.coSimulation.modelIdentifier, md.guid, str(vr[output]), repr(stop), repr(step)]
    args += [f"{vr[name]}={value!r}" for name, value in starts]
    return subprocess.run(args, capture_output=True, text=True, timeout=300,
                          env={**os.environ, "FMU_HOST_LIBPYTHON": libpython(), **(env or {})})


def test_rotor_bearing_fmu_in_a_c_host_agrees_with_fmpy(c_host, fmu_dir, tmp_path):
    fmu = fmu_dir / "RotorBearing.fmu"
    run = run_c_host(c_host, fmu, tmp_path, "x", 0.05, 1e-4, [("radial_load", 8.0)])
    assert run.returncode == 0, run.stderr[-2000:]
    rows = np.array([[float(v) for v in line.split(",")] for line in run.stdout.split()])
    ref = fmpy.simulate_fmu(str(fmu), stop_time=0.05, output_interval=1e-4, start_values={"radial_load": 8.0})
    assert len(rows) == len(ref) == 501
    assert_allclose(rows[:, 0], ref["time"], atol=1e-12)
    assert np.array_equal(rows[:, 1], ref["x"])       # the same code on the same inputs: bit for bit


def test_c_host_that_preloads_libpython_with_a_broken_numba_is_told_why(c_host, fmu_dir, tmp_path):
    # a host that loads libpython itself (as pythonfmu's plain binary needs): the FMU starts that Python;
    # here PYTHONPATH puts a numba first that cannot be imported (a host without libpython: test_any_host.py)
    fmu = fmu_dir / "RotorBearing.fmu"
    fake = tmp_path / "no_numba" / "numba"
    fake.mkdir(parents=True)
    (fake / "__init__.py").write_text('raise ImportError("No module named numba (simulated)")\n')
    run = run_c_host(c_host, fmu, tmp_path, "x", 0.001, 1e-4, env={"PYTHONPATH": str(fake.parent)})
    assert run.returncode != 0 and "fmi2Instantiate failed" in run.stderr
    assert "numba cannot be imported (ImportError: No module named numba (simulated))" in run.stderr
    assert "ROTORBEARING_PYTHON" in run.stderr
