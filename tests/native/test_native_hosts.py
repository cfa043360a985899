"""The native FMUs where there is no Python: the project's C host in a clean
environment (no libpython, no PYTHONPATH), the Windows DLLs in the same host
cross-compiled with MinGW-w64 under Wine, and binaries compiled by fmpy from
the FMUs' own sources."""
import os
import shutil
import subprocess
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest

pytestmark = pytest.mark.slow     # long: left out of the quick run (python -m pytest --all runs it)

HERE = Path(__file__).resolve().parents[1]    # tests/: the helpers, c_host/
HOST_SOURCE = HERE / "c_host" / "fmu_host.c"
HEADERS = Path(fmpy.__file__).parent / "c-code"
MINGW = "x86_64-w64-mingw32-gcc"
WINE = "/usr/lib/wine/wine64"
#: output per FMU, and start values, for the host runs
RUNS = {"RotorBearing": ("x", [("radial_load", 8.0)]), "MotorLoad": ("omega", [("ramp_time", 0.02),
                                                                        ("speed_start_rpm", 1000.0)]),
        "Unbalance": ("F_x", [("unbalance", 2e-6)]),
        "TwoBearingRotor": ("bearing_b.x", [("radial_load", 8.0), ("load_position", 0.01),
                                            ("couple_unbalance", 1e-7)])}
CLEAN_ENV = {"PATH": "/usr/bin:/bin", "HOME": os.environ.get("HOME", "/root")}


def missing(tool, package):
    """Skip for a missing tool, except under CI=true, where it must be there."""
    message = f"{tool} not found: install the Debian package {package}"
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(message + " (CI=true: the Windows checks may not be skipped)")
    pytest.skip(message)


@pytest.fixture(scope="module")
def linux_host(tmp_path_factory):
    exe = tmp_path_factory.mktemp("host") / "fmu_host"
    run = subprocess.run(["gcc", "-O1", "-Wall", "-Werror", f"-I{HEADERS}", "-o", str(exe), str(HOST_SOURCE), "-ldl"],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return exe


def extract(fmu, folder):
    with zipfile.ZipFile(fmu) as z:
        z.extractall(folder)
    return folder


def host_args(exe, fmu, unzipped, name, stop, step):
    md = fmpy.read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    output, starts = RUNS[name]
    return [str(exe), str(unzipped), name, md.guid, str(vr[output]), repr(stop), repr(step),
            *[f"{vr[n]}={v!r}" for n, v in starts]]


def parse(stdout):
    return np.array([[float(v) for v in line.split(",")] for line in stdout.split()])


def fmpy_reference(fmu, name, stop, step):
    output, starts = RUNS[name]
    return fmpy.simulate_fmu(str(fmu), stop_time=stop, output_interval=step, start_values=dict(starts),
                             output=[output])[output]


@pytest.mark.parametrize("name", list(RUNS))
def test_native_fmu_in_a_c_host_with_no_python_20_runs(name, linux_host, fmu_dir, tmp_path):
    fmu = fmu_dir / "native" / "fmi2" / f"{name}.fmu"
    unzipped = extract(fmu, tmp_path / name)
    needed = subprocess.run(["readelf", "-d", str(unzipped / "binaries" / "linux64" / f"{name}.so")],
                            capture_output=True, text=True).stdout
    libraries = {line.split("[")[1].rstrip("]") for line in needed.splitlines() if "(NEEDED)" in line}
    assert libraries <= {"libc.so.6", "libm.so.6"}, libraries           # nothing but the C library
    args = host_args(linux_host, fmu, unzipped, name, 0.05, 1e-4)
    statuses, outputs = [], set()
    for _ in range(20):
        run = subprocess.run(args, capture_output=True, text=True, timeout=60, env=CLEAN_ENV)
        statuses.append(run.returncode)
        outputs.add(run.stdout)
    assert statuses == [0] * 20, (statuses, run.stderr[-2000:])
    assert len(outputs) == 1                                            # the same result every time
    rows = parse(outputs.pop())
    assert len(rows) == 501 and np.array_equal(rows[:, 1], fmpy_reference(fmu, name, 0.05, 1e-4))


@pytest.fixture(scope="module")
def windows_host(tmp_path_factory):
    if shutil.which(MINGW) is None:
        missing(MINGW, "gcc-mingw-w64-x86-64")
    if not Path(WINE).is_file():
        missing(WINE, "wine64")
    exe = tmp_path_factory.mktemp("winhost") / "fmu_host.exe"
    run = subprocess.run([MINGW, "-O1", "-Wall", f"-I{HEADERS}", "-o", str(exe), str(HOST_SOURCE), "-static"],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return exe


def windows_imports(dll):
    dump = subprocess.run(["x86_64-w64-mingw32-objdump", "-p", str(dll)], capture_output=True, text=True).stdout
    return {line.split(":", 1)[1].strip().lower() for line in dump.splitlines() if "DLL Name:" in line}


@pytest.mark.parametrize("name", list(RUNS))
def test_windows_dll_in_a_windows_c_host_under_wine(name, windows_host, fmu_dir, tmp_path):
    fmu = fmu_dir / "native" / "fmi2" / f"{name}.fmu"
    unzipped = extract(fmu, tmp_path / name)
    dll = unzipped / "binaries" / "win64" / f"{name}.dll"
    assert windows_imports(dll) <= {"kernel32.dll", "msvcrt.dll"}, windows_imports(dll)  # Windows' own DLLs only
    args = host_args(windows_host, fmu, "Z:" + str(unzipped).replace("/", "\\"), name, 0.05, 1e-4)
    run = subprocess.run([WINE, *args], capture_output=True, text=True, timeout=300,
                         env={**os.environ, "WINEDEBUG": "-all"})
    assert run.returncode == 0, run.stderr[-2000:]
    rows = parse(run.stdout)
    reference = fmpy_reference(fmu, name, 0.05, 1e-4)
    assert len(rows) == 501
    # Windows' C library has its own sin and cos: equal to the last bits, not always bit for bit
    scale = np.ptp(reference) or abs(reference).max()
    assert np.max(np.abs(rows[:, 1] - reference)) <= 1e-12 * scale


@pytest.mark.parametrize("version", ["fmi2", "fmi3"])
@pytest.mark.parametrize("name", ["RotorBearing", "TwoBearingRotor"])
def test_fmpy_compiles_the_source_fmu_to_the_same_results(name, version, fmu_dir, tmp_path):
    from fmpy.build import build_platform_binary
    if shutil.which("cmake") is None:
        pytest.skip("cmake not found: fmpy builds source FMUs with it (Debian package cmake)")
    fmu = fmu_dir / "native" / version / f"{name}.fmu"
    unzipped = extract(fmu, tmp_path / "source")
    shutil.rmtree(unzipped / "binaries")
    (tmp_path / "build").mkdir()
    build_platform_binary(unzipped, build_dir=tmp_path / "build")
    compiled = fmpy.simulate_fmu(str(unzipped), stop_time=0.05, output_interval=1e-4, output=["x", "y"])
    shipped = fmpy.simulate_fmu(str(fmu), stop_time=0.05, output_interval=1e-4, output=["x", "y"])
    for name in ("x", "y"):
        assert np.max(np.abs(compiled[name] - shipped[name])) <= 1e-12 * np.ptp(shipped[name]), name


def _libcosim(ssp, fmu_dir):
    import json
    import sys
    run = subprocess.run([sys.executable, str(HERE / "interop_libcosim.py"), str(ssp), str(fmu_dir), "100000"],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr[-3000:]
    return {k: (np.array(t), np.array(v)) for k, (t, v) in json.loads(run.stdout.splitlines()[-1]).items()}


def test_libcosim_runs_the_native_system_as_it_runs_the_pythonfmu_one(fmu_dir):
    """libcosim (another master) on dist/native/EVCompressor.ssp and on each native FMU alone:
    the same series as on the pythonfmu system, to 1e-12 of the peak-to-peak."""
    native = _libcosim(fmu_dir / "native" / "EVCompressor.ssp", fmu_dir / "native" / "fmi2")
    python = _libcosim(fmu_dir / "EVCompressor.ssp", fmu_dir)
    for key, (times, values) in python.items():
        if key.startswith("system_fmu_"):     # the system FMUs are native only: test_interop's
            continue
        assert np.array_equal(native[key][0], times), key
        scale = np.ptp(values) or abs(values).max()
        assert np.max(np.abs(native[key][1] - values)) <= 1e-12 * scale, key
