"""EVCompressor.fmu, the built-in system packed as one FMI 2.0 FMU by
fmu-manipulation-toolbox's container: bit for bit the harness's run of the
native system (its Jacobi coupling at 1e-4 s), a clean validation, and runs
in the project's C host where there is no Python, on Linux and under Wine."""
import os
import shutil
import subprocess
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy.validation import validate_fmu

import harness
from fmu_src.build_machinery import container_build
from test_native_hosts import HEADERS, HOST_SOURCE, MINGW, WINE, extract, missing, parse   # the native FMUs' hosts

STEP = 1e-4              # s, the container's inner step and the harness's step
STOP = 0.5               # s
RECORDED = ("x", "y", "friction_torque")
#: an unbalance in a speed ramp: the Unbalance force changes every step, so a coupling that
#: hands it to RotorBearing a step late (the container's plain parallel mode) is seen at once
RAMP = {"Unbalance": {"unbalance": 2e-5},
        "MotorLoad": {"speed_start_rpm": 3000.0, "speed_end_rpm": 6000.0, "ramp_start": 0.05, "ramp_time": 0.2}}


@pytest.fixture(scope="module")
def container(fmu_dir):
    return fmu_dir / "native" / "EVCompressor.fmu"


def harness_run(fmu_dir, monkeypatch, stop, parameters=None, algorithm="jacobi", inputs=None):
    monkeypatch.setenv("ROTORBEARING_DIST", str(fmu_dir))
    return harness.simulate(native=True, step=STEP, stop_time=stop, outputs=[f"RotorBearing.{n}" for n in RECORDED],
                            parameters=parameters, algorithm=algorithm, inputs=inputs)


def container_run(fmu, stop, step=STEP, **options):
    return fmpy.simulate_fmu(str(fmu), step_size=step, stop_time=stop, output_interval=step, output=list(RECORDED),
                             **options)


def assert_identical(reference, result):
    assert len(reference) == len(result)
    assert np.array_equal(reference["time"], result["time"])
    for name in RECORDED:
        np.testing.assert_array_equal(result[name], reference[f"RotorBearing.{name}"], err_msg=name)


def test_the_container_is_the_harness_bit_for_bit(fmu_dir, container, monkeypatch):
    reference = harness_run(fmu_dir, monkeypatch, STOP)
    assert_identical(reference, container_run(container, STOP))
    # a system tool's longer communication step: whole numbers of inner steps, the same samples
    for every in (10, 100):
        result = container_run(container, STOP, step=every * STEP)
        np.testing.assert_allclose(result["time"], reference["time"][::every], rtol=0, atol=1e-12)
        for name in RECORDED:
            np.testing.assert_array_equal(result[name], reference[f"RotorBearing.{name}"][::every], err_msg=name)


def test_with_an_unbalance_in_a_ramp_it_is_still_the_harness_and_not_gauss_seidel(fmu_dir, monkeypatch, tmp_path):
    import build_fmu      # the build's own packing, with start values added
    fmu = build_fmu.build_container(fmu_dir / "native" / "fmi2", tmp_path / "EVCompressor.fmu", starts=RAMP)
    parameters = {f"{c}.{n}": v for c, values in RAMP.items() for n, v in values.items()}
    result = container_run(fmu, STOP)
    assert_identical(harness_run(fmu_dir, monkeypatch, STOP, parameters), result)
    # the comparison tells coupling schemes apart: the harness's other one is not this run
    other = harness_run(fmu_dir, monkeypatch, STOP, parameters, algorithm="gauss-seidel")
    assert not np.array_equal(other["RotorBearing.x"], result["x"])


def test_the_speed_command_and_the_load_torque_drive_it_as_they_drive_the_harness(fmu_dir, container, monkeypatch):
    stop = 0.2

    def command(t):
        return 300.0 + 1500.0 * t      # rad/s

    t = np.arange(int(round(stop / STEP)) + 1) * STEP
    signal = np.array(list(zip(t, command(t))), dtype=[("time", "f8"), ("speed_command", "f8")])
    drive = {"use_speed_command": 1, "load_torque_coefficient": 2e-5}
    reference = harness_run(fmu_dir, monkeypatch, stop, {f"MotorLoad.{n}": v for n, v in drive.items()},
                            inputs={"MotorLoad.speed_command": command})
    result = container_run(container, stop, input=signal, start_values=drive)
    assert_identical(reference, result)
    # the load torque reaches the drive: in the ramp, the speed loop lags it by another amount
    lighter = container_run(container, stop, input=signal, start_values={"use_speed_command": 1})
    assert not np.array_equal(lighter["friction_torque"], result["friction_torque"])


def test_it_validates_clean_with_the_drives_input_and_every_rotor_bearing_output(fmu_dir, container):
    assert validate_fmu(str(container)) == []
    md = fmpy.read_model_description(str(container))
    assert md.fmiVersion == "2.0" and md.coSimulation is not None and md.modelExchange is None
    assert float(md.defaultExperiment.stepSize) == STEP
    by_causality = {}
    for v in md.modelVariables:
        by_causality.setdefault(v.causality, []).append(v.name)
    assert by_causality["input"] == ["speed_command"]
    assert sorted(by_causality["parameter"]) == ["load_torque_coefficient", "load_torque_constant",
                                                 "use_speed_command"]
    rotor = fmpy.read_model_description(str(fmu_dir / "native" / "fmi2" / "RotorBearing.fmu"))
    # RotorBearing's outputs but those of the three-dimensional contact, which the system keeps off
    outputs = [v.name for v in rotor.modelVariables
               if v.causality == "output" and v.name not in container_build.THREE_DIMENSIONAL_OUTPUTS]
    assert by_causality["output"] == outputs and "bearing_force_z" not in outputs
    # every variable keeps its unit: the outputs RotorBearing's, the input and parameters MotorLoad's
    motor = fmpy.read_model_description(str(fmu_dir / "native" / "fmi2" / "MotorLoad.fmu"))
    units = {v.name: v.unit for v in md.modelVariables if v.causality != "local"}
    expected = {v.name: v.unit for v in rotor.modelVariables if v.name in outputs}
    expected.update({v.name: v.unit for v in motor.modelVariables if v.name in units and v.causality != "output"})
    assert units.pop("time") is None and units == expected
    assert units["x"] == "m" and units["speed_command"] == "rad/s"


# -- hosts without Python -----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def unzipped(container, tmp_path_factory):
    folder = tmp_path_factory.mktemp("EVCompressor")
    return extract(container, folder)


def host_args(exe, container, folder, stop, step):
    md = fmpy.read_model_description(str(container))
    vr = {v.name: v.valueReference for v in md.modelVariables}["x"]
    return [str(exe), str(folder), md.coSimulation.modelIdentifier, md.guid, str(vr), repr(stop), repr(step)]


@pytest.mark.parametrize("step", [STEP, 10 * STEP])
def test_in_the_c_host_with_no_python_it_exits_0_with_fmpys_results(container, unzipped, step, tmp_path):
    libraries = set()
    for binary in unzipped.rglob("binaries/linux64/*.so"):   # the container's and every embedded FMU's
        dynamic = subprocess.run(["readelf", "-d", str(binary)], capture_output=True, text=True).stdout
        libraries |= {line.split("[")[1].rstrip("]") for line in dynamic.splitlines() if "(NEEDED)" in line}
    assert libraries <= {"libc.so.6", "libm.so.6"}, libraries            # no libpython, nothing but libc
    exe = tmp_path / "fmu_host"
    build = subprocess.run(["gcc", "-O1", "-Wall", "-Werror", f"-I{HEADERS}", "-o", str(exe), str(HOST_SOURCE),
                            "-ldl"], capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    empty = tmp_path / "bin"
    empty.mkdir()                                                        # a PATH with no python on it
    stop = 0.05
    run = subprocess.run(host_args(exe, container, unzipped, stop, step), capture_output=True, text=True,
                         timeout=120, env={"PATH": str(empty), "HOME": str(tmp_path)}, stdin=subprocess.DEVNULL)
    assert run.returncode == 0, run.stderr[-2000:]
    rows = parse(run.stdout)
    reference = fmpy.simulate_fmu(str(container), step_size=step, stop_time=stop, output_interval=step,
                                  output=["x"])
    assert len(rows) == len(reference) == int(round(stop / step)) + 1
    assert np.array_equal(rows[:, 1], reference["x"])


@pytest.mark.slow
def test_the_win64_binary_in_the_windows_c_host_under_wine(container, unzipped, tmp_path):
    if shutil.which(MINGW) is None:
        missing(MINGW, "gcc-mingw-w64-x86-64")
    if not Path(WINE).is_file():
        missing(WINE, "wine64")
    assert (unzipped / "binaries" / "win64" / "EVCompressor.dll").is_file()
    exe = tmp_path / "fmu_host.exe"
    build = subprocess.run([MINGW, "-O1", "-Wall", f"-I{HEADERS}", "-o", str(exe), str(HOST_SOURCE), "-static"],
                           capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    stop = 0.05
    run = subprocess.run([WINE, *host_args(exe, container, "Z:" + str(unzipped).replace("/", "\\"), stop, STEP)],
                         capture_output=True, text=True, timeout=300, stdin=subprocess.DEVNULL,
                         env={**os.environ, "WINEDEBUG": "-all", "WINEPREFIX": str(tmp_path / "prefix")})
    assert run.returncode == 0, run.stderr[-2000:]
    rows = parse(run.stdout)
    reference = container_run(container, stop)["x"]
    assert len(rows) == len(reference)
    # Windows' C library has its own sin and cos (test_native_hosts.py): equal to the last bits
    assert np.max(np.abs(rows[:, 1] - reference)) <= 1e-12 * np.ptp(reference)
