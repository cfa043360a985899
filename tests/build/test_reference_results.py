"""The reference results every FMU the build writes carries (FMI-LS-REF), replayed in fmpy by ``verify-fmu``
and in the C host with no Python: every FMU passes, and an FMU whose physics changed by 1 % fails."""
import json
import subprocess
import sys
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest

from fmu_src.build_machinery import native_build
from harness.engine import reference_results as ref
from harness.engine.builtin_system import SYSTEMS
from rotorbearing.interface import registry

HERE = Path(__file__).resolve().parents[1]
HEADERS = Path(fmpy.__file__).parent / "c-code"
CLEAN_ENV = {"PATH": "/usr/bin:/bin"}
LOAD_LINE = "double load = b->stiffness * deflection * root;"


def built_fmus(fmu_dir):
    """Every FMU the build wrote: pythonfmu, native FMI 2.0 and 3.0, the system FMUs."""
    return sorted(fmu_dir.glob("*.fmu")) + sorted((fmu_dir / "native").rglob("*.fmu"))


def test_every_fmu_carries_its_reference_in_the_layered_standards_folder(fmu_dir):
    fmus = built_fmus(fmu_dir)
    assert len(fmus) == 3 * len(registry.MODELS) + len(SYSTEMS)
    for fmu in fmus:
        with zipfile.ZipFile(fmu) as z:
            names = set(z.namelist())
            manifest = z.read(ref.MANIFEST)
        assert {f"{ref.FOLDER}/{fmpy.read_model_description(str(fmu)).coSimulation.modelIdentifier}_{kind}.csv"
                for kind in ("in", "out", "experiment")} <= names, fmu
        from lxml import etree
        root = etree.fromstring(manifest)
        attributes = {key.split("}")[1]: value for key, value in root.attrib.items()
                      if key.startswith(f"{{{ref.LS_NAMESPACE}}}")}
        assert attributes == {"fmi-ls-name": ref.LS_NAME, "fmi-ls-version": ref.LS_VERSION,
                              "fmi-ls-description": attributes["fmi-ls-description"]}
        assert sorted(r.get("role") for r in root.iter("Related")) == ["experiment", "input", "result"]


@pytest.mark.parametrize("flavour", ["pythonfmu", "fmi2", "fmi3"])
def test_each_flavour_passes_against_the_native_reference(flavour, fmu_dir):
    """One reference per model (its native FMI 2.0 FMU's run) in all three flavours: each replays it within
    tolerance; the flavours are equal bit for bit, so every error is 0."""
    for model in registry.MODELS:
        fmu = fmu_dir / f"{model.name}.fmu" if flavour == "pythonfmu" else fmu_dir / "native" / flavour / f"{model.name}.fmu"
        checks = ref.verify(fmu)
        assert len(checks) > 5 and all(c.passed for c in checks), [c for c in checks if not c.passed]
        assert max(c.max_error for c in checks) == 0.0, model.name


def test_the_reference_is_the_experiment_replayed(fmu_dir):
    """What the FMU carries is what run_experiment gives on the experiment it carries: the times k * step, the
    stimuli at each point from the interface's knots, and the tolerance RELATIVE_TOLERANCE of each scale."""
    fmu = fmu_dir / "native" / "fmi2" / "RotorBearing.fmu"
    experiment, reference, tolerances = ref.read_reference(fmu)
    declared = ref.Experiment(**registry.interface_of("RotorBearing").REFERENCE_EXPERIMENT)
    assert np.array_equal(experiment.times, declared.times) and len(experiment.times) == 201
    for name, values in declared.stimuli().items():
        assert np.array_equal(experiment.stimuli()[name], values)
    assert experiment.starts == declared.starts
    x = reference["x"]
    assert np.ptp(x) > 1e-6                                  # the rotor crosses the clearance into contact
    assert tolerances["x"] == ref.RELATIVE_TOLERANCE * np.ptp(x)
    replayed = ref.run_experiment(fmu, experiment)
    assert all(np.array_equal(replayed[n], reference[n]) for n in reference.dtype.names)


def _changed_physics(fmu: Path, folder: Path) -> Path:
    """The FMU rebuilt from its own sources with every ball's load 1 % larger (K 1 % too stiff), its
    reference results kept."""
    unzipped = folder / "unzipped"
    with zipfile.ZipFile(fmu) as z:
        z.extractall(unzipped)
    header = unzipped / "sources" / "contact.h"
    text = header.read_text()
    assert text.count(LOAD_LINE) == 1
    header.write_text(text.replace(LOAD_LINE, "double load = 1.01 * b->stiffness * deflection * root;"))
    library = unzipped / "binaries" / "linux64" / "RotorBearing.so"
    run = subprocess.run(["gcc", "-fPIC", "-fvisibility=hidden", *native_build.CFLAGS, "-shared", "-I",
                          str(unzipped / "sources"), "-I", str(HEADERS), "-o", str(library),
                          *sorted(str(p) for p in (unzipped / "sources").glob("*.c")), "-lm"],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    changed = folder / "RotorBearing.fmu"
    with zipfile.ZipFile(changed, "w", zipfile.ZIP_DEFLATED) as z:
        for path in sorted(unzipped.rglob("*")):
            if path.is_file():
                z.write(path, path.relative_to(unzipped).as_posix())
    return changed


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "harness", "verify-fmu", *map(str, args)], capture_output=True,
                          text=True, timeout=600)


def test_verify_fmu_fails_an_fmu_whose_physics_changed(fmu_dir, tmp_path):
    changed = _changed_physics(fmu_dir / "native" / "fmi2" / "RotorBearing.fmu", tmp_path)
    checks = {c.name: c for c in ref.verify(changed)}
    assert not checks["x"].passed and not checks["bearing_force_x"].passed
    assert checks["x"].max_error > 1e3 * checks["x"].tolerance      # far outside: 1 % of K is no rounding
    assert checks["rotor_angle"].passed                              # the kinematics do not see the stiffness
    run = _cli(changed, "--json", tmp_path / "verdict.json")
    assert run.returncode == 1, run.stderr
    assert run.stdout.splitlines()[-2].startswith("FAIL: ") and " x" in run.stdout
    verdict = json.loads((tmp_path / "verdict.json").read_text())
    assert verdict["passed"] is False and verdict["outputs"]["x"]["passed"] is False


def test_verify_fmu_command(fmu_dir, tmp_path):
    run = _cli(fmu_dir / "native" / "EVCompressor.fmu", "--json", tmp_path / "verdict.json")
    assert run.returncode == 0, run.stdout + run.stderr
    outputs = json.loads((tmp_path / "verdict.json").read_text())["outputs"]
    assert len(outputs) == len(ref.read_reference(fmu_dir / "native" / "EVCompressor.fmu")[2]) > 30
    assert run.stdout.splitlines()[-2] == f"PASS: {len(outputs)} of {len(outputs)} outputs within their tolerances"
    assert run.stderr == ""
    # a user's mistake: one line, exit 2, nothing written
    for bad, said in ((tmp_path / "missing.fmu", "does not exist"), (HERE / "conftest.py", "is not an FMU")):
        run = _cli(bad, "--json", tmp_path / "bad.json")
        assert run.returncode == 2 and said in run.stderr and len(run.stderr.splitlines()) == 1, run.stderr
        assert not (tmp_path / "bad.json").exists()
    bare = tmp_path / "bare.fmu"
    with zipfile.ZipFile(fmu_dir / "native" / "fmi2" / "Unbalance.fmu") as source, zipfile.ZipFile(bare, "w") as out:
        for item in source.infolist():
            if not item.filename.startswith(ref.FOLDER):
                out.writestr(item, source.read(item))
    run = _cli(bare)
    assert run.returncode == 2 and "carries no reference results" in run.stderr, run.stderr


@pytest.fixture(scope="module")
def verify_host(tmp_path_factory):
    exe = tmp_path_factory.mktemp("verifyhost") / "verify_host"
    run = subprocess.run(["gcc", "-O1", "-Wall", "-Werror", f"-I{HEADERS}", "-o", str(exe),
                          str(HERE / "c_host" / "verify_host.c"), "-ldl", "-lm"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return exe


def _c_verify(exe, fmu, folder):
    with zipfile.ZipFile(fmu) as z:
        z.extractall(folder)
    md = fmpy.read_model_description(str(fmu))
    return subprocess.run([str(exe), str(folder), md.coSimulation.modelIdentifier, md.guid], capture_output=True,
                          text=True, timeout=600, env=CLEAN_ENV)


@pytest.mark.parametrize("name", [m.name for m in registry.NATIVE] + list(SYSTEMS))
def test_the_c_host_verifies_the_native_fmus_with_no_python(name, verify_host, fmu_dir, tmp_path):
    system = name in SYSTEMS
    fmu = fmu_dir / "native" / f"{name}.fmu" if system else fmu_dir / "native" / "fmi2" / f"{name}.fmu"
    run = _c_verify(verify_host, fmu, tmp_path / name)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    lines = run.stdout.splitlines()
    n = len(ref.read_reference(fmu)[2])
    assert lines[-1] == f"PASS: {n} of {n} outputs within their tolerances"
    assert all(line.endswith(" pass") for line in lines[:-1]) and len(lines) == n + 1


def test_the_c_host_fails_the_changed_physics(verify_host, fmu_dir, tmp_path):
    changed = _changed_physics(fmu_dir / "native" / "fmi2" / "RotorBearing.fmu", tmp_path)
    run = _c_verify(verify_host, changed, tmp_path / "replayed")
    assert run.returncode == 1, run.stderr
    failed = {line.split()[0] for line in run.stdout.splitlines()[:-1] if line.endswith(" FAIL")}
    assert {"x", "y", "bearing_force_x"} <= failed and "rotor_angle" not in failed
    assert run.stdout.splitlines()[-1].startswith("FAIL: ")
