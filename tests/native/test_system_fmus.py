"""EVCompressor.fmu and EVCompressor2B.fmu, each built-in system as one FMI 2.0 FMU (the project's composite over
the native FMUs): bit for bit the harness's run of the native system at its coupling step, at whatever step a
host takes, with the interval outputs over the host's whole step; a clean validation; runs in the project's C
host where there is no Python, on Linux and under Wine."""
import math
import os
import shutil
import subprocess
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from fmu_src.build_machinery import system_build
import harness
from harness.engine.builtin_system import SYSTEMS
from test_native_hosts import HEADERS, HOST_SOURCE, MINGW, WINE, extract, missing, parse   # the native FMUs' hosts

STEP = 1e-4              # s, the default coupling step and the harness's step
STOP = 0.2               # s
#: a state, the friction the drive takes, and interval outputs of every kind: a mean, a spread, a peak, the
#: friction mean, the envelope's film and minimum-load ratio, a total
RECORDED = {"EVCompressor": ("x", "y", "friction_torque_step", "x_mean", "x_p2p", "displacement_rms",
                             "max_ball_load_peak", "friction_torque", "power_loss", "film_thickness",
                             "viscosity_ratio", "minimum_load_ratio", "energy_loss", "l10_life"),
            "EVCompressor2B": ("x", "tilt_y", "friction_torque_step", "friction_torque", "bearing_a.x_p2p",
                               "bearing_b.displacement_rms", "bearing_a.max_ball_load_peak",
                               "bearing_b.film_thickness", "bearing_a.minimum_load_ratio", "energy_loss",
                               "bearing_b.l10_life")}
#: the interval outputs among them
GATHERED = ("x_mean", "x_p2p", "displacement_rms", "max_ball_load_peak", "friction_torque", "power_loss",
            "film_thickness", "viscosity_ratio", "minimum_load_ratio")
#: the drive in a speed ramp with an unbalance: the unbalance force and the friction change every step
RAMP = {"use_speed_command": 1}


def command(t):
    return 300.0 + 1500.0 * t      # rad/s


@pytest.fixture(scope="module", params=list(SYSTEMS))
def system(request):
    return request.param


def fmu_of(fmu_dir, name):
    return fmu_dir / "native" / f"{name}.fmu"


def harness_run(fmu_dir, name, every, monkeypatch):
    """``python -m harness simulate --native --output-interval`` at STEP: its rotor's steps gathered into
    intervals of ``every`` steps, one row per interval, the host's speed command held over each."""
    monkeypatch.setenv("ROTORBEARING_DIST", str(fmu_dir))
    rotor = SYSTEMS[name].rotor
    return harness.simulate(native=True, model=SYSTEMS[name].model, stop_time=STOP, step=STEP,
                            parameters={f"MotorLoad.{k}": v for k, v in RAMP.items()},
                            outputs=[f"{rotor}.{n}" for n in RECORDED[name]], output_interval=every * STEP,
                            inputs={"MotorLoad.speed_command": lambda t: held(round(t / STEP), STEP, every * STEP)})


def held(k, step, hold):
    """The speed command at the communication point k * step, as a host sets it when it samples the command
    every ``hold`` [s] and holds it between."""
    return command(math.floor(k * step / hold + 1e-9) * hold)


def system_run(fmu, name, step, start_values=None, hold=None):
    """The system FMU stepped by a host at ``step``, the speed command set at each communication point and
    held over ``hold`` (the step by default: what fmpy's input does, without its interpolation's rounding)."""
    hold = step if hold is None else hold
    md = fmpy.read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    integers = {v.name for v in md.modelVariables if v.type == "Integer"}
    slave = FMU2Slave(guid=md.guid, unzipDirectory=fmpy.extract(str(fmu)),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    for key, value in {**RAMP, **(start_values or {})}.items():
        (slave.setInteger if key in integers else slave.setReal)([vr[key]], [value])
    slave.enterInitializationMode()
    slave.setReal([vr["speed_command"]], [command(0.0)])
    slave.exitInitializationMode()
    names = list(RECORDED[name])
    real = [n for n in names if n not in integers]
    n_steps = int(round(STOP / step))
    rows = []
    for k in range(n_steps + 1):
        rows.append((k * step, *slave.getReal([vr[n] for n in real])))
        if k < n_steps:
            slave.setReal([vr["speed_command"]], [held(k, step, hold)])
            slave.doStep(k * step, step)
    slave.terminate()
    slave.freeInstance()
    return np.array(rows, dtype=[("time", "f8")] + [(n, "f8") for n in real])


@pytest.mark.parametrize("every", [1, 10, 100])
def test_at_any_host_step_it_is_the_harness_bit_for_bit_interval_outputs_over_the_hosts_step(fmu_dir, system, every,
                                                                                             monkeypatch):
    rotor = SYSTEMS[system].rotor
    reference = harness_run(fmu_dir, system, every, monkeypatch)
    result = system_run(fmu_of(fmu_dir, system), system, every * STEP)
    assert len(result) == len(reference) == int(round(STOP / (every * STEP))) + 1
    np.testing.assert_allclose(result["time"], reference["time"], rtol=0, atol=1e-12)
    for name in RECORDED[system]:
        np.testing.assert_array_equal(result[name], reference[f"{rotor}.{name}"], err_msg=name)


def test_the_host_step_changes_the_interval_outputs_and_nothing_else(fmu_dir, system):
    """At 1e-2 s the states, the friction the drive takes and the totals are the 1e-4 s run's samples; the
    interval outputs are those of the whole 1e-2 s (its peak-to-peak is larger than any of its last 1e-4 s')."""
    fmu = fmu_of(fmu_dir, system)
    fine, coarse = system_run(fmu, system, STEP, hold=100 * STEP), system_run(fmu, system, 100 * STEP)
    same = [n for n in RECORDED[system] if n.rsplit(".", 1)[-1] not in GATHERED]
    for name in same:
        np.testing.assert_array_equal(coarse[name], fine[name][::100], err_msg=name)
    p2p = next(n for n in RECORDED[system] if n.endswith("x_p2p"))
    assert np.all(coarse[p2p][1:] > 2.0 * fine[p2p][::100][1:])
    # the friction mean over the host's step: the mean of the inner steps' own, to rounding
    mean = fine["friction_torque_step"][1:].reshape(-1, 100).mean(axis=1)
    np.testing.assert_allclose(coarse["friction_torque"][1:], mean, rtol=1e-12)


def test_a_host_step_of_no_whole_number_of_coupling_steps_ends_with_a_shorter_one(fmu_dir, system):
    fmu = fmu_of(fmu_dir, system)
    result = system_run(fmu, system, 2.5 * STEP, hold=10 * STEP)
    fine = system_run(fmu, system, 0.5 * STEP, start_values={"coupling_step": 0.5 * STEP}, hold=10 * STEP)
    # coupling at 0.5e-4 s: five inner steps per host step either way
    np.testing.assert_allclose(result["x"][-1], fine["x"][-1], rtol=0, atol=1e-3 * np.ptp(fine["x"]))
    assert np.isfinite(result["x"]).all() and result["time"][-1] == pytest.approx(STOP)


def test_a_larger_coupling_step_is_a_parameter_and_bad_values_are_refused(fmu_dir, system, tmp_path):
    fmu = fmu_of(fmu_dir, system)
    coarse = system_run(fmu, system, 1e-2, start_values={"coupling_step": 5e-4})
    fine = system_run(fmu, system, 1e-2)
    assert not np.array_equal(coarse["x"], fine["x"])
    assert np.max(np.abs(coarse["x"] - fine["x"])) < 5e-3 * np.ptp(fine["x"])     # 2e-4 and 8e-4 of it measured
    with pytest.raises(Exception):
        system_run(fmu, system, 1e-2, start_values={"coupling_step": 0.0})


def test_the_quasi_static_fidelity_at_a_long_host_step_keeps_the_friction(fmu_dir):
    """EVCompressor.fmu stepped at 0.1 s with the rotor's fidelity 1 (the bearing's equilibrium each
    inner step): the friction energy over 0.2 s is the dynamic run's at the same host step to 1e-3."""
    fmu = fmu_of(fmu_dir, "EVCompressor")
    dynamic = system_run(fmu, "EVCompressor", 0.1)
    static = system_run(fmu, "EVCompressor", 0.1, start_values={"fidelity": 1})
    assert static["energy_loss"][-1] == pytest.approx(dynamic["energy_loss"][-1], rel=1e-3)
    assert static["friction_torque"][-1] == pytest.approx(dynamic["friction_torque"][-1], rel=1e-3)
    assert not np.array_equal(static["x_p2p"], dynamic["x_p2p"])


def test_it_validates_clean_with_the_drives_input_and_the_rotors_outputs(fmu_dir, system):
    fmu = fmu_of(fmu_dir, system)
    assert validate_fmu(str(fmu)) == []
    md = fmpy.read_model_description(str(fmu))
    assert md.fmiVersion == "2.0" and md.coSimulation is not None and md.modelExchange is None
    assert md.coSimulation.canHandleVariableCommunicationStepSize
    by_causality = {}
    for v in md.modelVariables:
        by_causality.setdefault(v.causality, []).append(v.name)
    assert by_causality["input"] == ["speed_command"]
    rotor_parameters = ["fidelity"] if system == "EVCompressor" else []
    assert sorted(by_causality["parameter"]) == sorted(["coupling_step", "load_torque_coefficient",
                                                        "load_torque_constant", "use_speed_command",
                                                        *rotor_parameters])
    rotor_name = SYSTEMS[system].rotor
    rotor = fmpy.read_model_description(str(fmu_dir / "native" / "fmi2" / f"{rotor_name}.fmu"))
    outputs = [v.name for v in rotor.modelVariables if v.causality == "output"
               and v.name not in system_build.THREE_DIMENSIONAL_OUTPUTS * (rotor_name == "RotorBearing")]
    assert sorted(by_causality["output"]) == sorted(outputs)
    units = {v.name: v.unit for v in md.modelVariables}
    expected = {v.name: v.unit for v in rotor.modelVariables if v.name in outputs}
    assert {n: units[n] for n in outputs} == expected and units["coupling_step"] == "s"


# -- hosts without Python -----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def unzipped(fmu_dir, system, tmp_path_factory):
    return extract(fmu_of(fmu_dir, system), tmp_path_factory.mktemp(system))


def host_args(exe, fmu, folder, stop, step):
    md = fmpy.read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}["x"]
    return [str(exe), str(folder), md.coSimulation.modelIdentifier, md.guid, str(vr), repr(stop), repr(step)]


@pytest.mark.parametrize("step", [STEP, 100 * STEP])
def test_in_the_c_host_with_no_python_it_exits_0_with_fmpys_results(fmu_dir, system, unzipped, step, tmp_path):
    fmu = fmu_of(fmu_dir, system)
    libraries = set()
    for binary in unzipped.rglob("binaries/linux64/*.so"):   # the composite's and every embedded FMU's
        dynamic = subprocess.run(["readelf", "-d", str(binary)], capture_output=True, text=True).stdout
        libraries |= {line.split("[")[1].rstrip("]") for line in dynamic.splitlines() if "(NEEDED)" in line}
    assert libraries <= {"libc.so.6", "libm.so.6", "libdl.so.2"}, libraries    # no libpython, nothing but libc
    exe = tmp_path / "fmu_host"
    build = subprocess.run(["gcc", "-O1", "-Wall", "-Werror", f"-I{HEADERS}", "-o", str(exe), str(HOST_SOURCE),
                            "-ldl"], capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    empty = tmp_path / "bin"
    empty.mkdir()                                                        # a PATH with no python on it
    stop = 0.05
    run = subprocess.run(host_args(exe, fmu, unzipped, stop, step), capture_output=True, text=True,
                         timeout=120, env={"PATH": str(empty), "HOME": str(tmp_path)}, stdin=subprocess.DEVNULL)
    assert run.returncode == 0, run.stderr[-2000:]
    rows = parse(run.stdout)
    reference = fmpy.simulate_fmu(str(fmu), step_size=step, stop_time=stop, output_interval=step, output=["x"])
    assert len(rows) == len(reference) == int(round(stop / step)) + 1
    assert np.array_equal(rows[:, 1], reference["x"])


@pytest.mark.slow
def test_the_win64_binary_in_the_windows_c_host_under_wine(fmu_dir, system, unzipped, tmp_path):
    if shutil.which(MINGW) is None:
        missing(MINGW, "gcc-mingw-w64-x86-64")
    if not Path(WINE).is_file():
        missing(WINE, "wine64")
    fmu = fmu_of(fmu_dir, system)
    assert (unzipped / "binaries" / "win64" / f"{system}.dll").is_file()
    exe = tmp_path / "fmu_host.exe"
    build = subprocess.run([MINGW, "-O1", "-Wall", f"-I{HEADERS}", "-o", str(exe), str(HOST_SOURCE), "-static"],
                           capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    stop, step = 0.05, 10 * STEP
    run = subprocess.run([WINE, *host_args(exe, fmu, "Z:" + str(unzipped).replace("/", "\\"), stop, step)],
                         capture_output=True, text=True, timeout=300, stdin=subprocess.DEVNULL,
                         env={**os.environ, "WINEDEBUG": "-all", "WINEPREFIX": str(tmp_path / "prefix")})
    assert run.returncode == 0, run.stderr[-2000:]
    rows = parse(run.stdout)
    reference = fmpy.simulate_fmu(str(fmu), step_size=step, stop_time=stop, output_interval=step, output=["x"])["x"]
    assert len(rows) == len(reference)
    # Windows' C library has its own sin and cos (test_native_hosts.py): equal to the last bits
    assert np.max(np.abs(rows[:, 1] - reference)) <= 1e-12 * np.ptp(reference)
