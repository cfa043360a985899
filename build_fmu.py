"""Build the project's FMUs (FMI 2.0 co-simulation, pythonfmu) into dist/.

    python build_fmu.py [--dest DIR] [--if-stale] [NAME ...]

Each FMU carries the model core under a name unique to its content, plus
the small loader that imports it (see fmu_src/rotorbearing_fmu_loader.py).
Its binary is the project's launcher, which starts the Python recorded at
build time in a host that has none (see fmu_src/build_machinery/launcher_build.py).
pythonfmu writes a bare modelDescription.xml; this script completes it from
the slave's variable table: units and their definitions, min/max of the
parameters, and a full ModelStructure (Outputs, InitialUnknowns).
"""
from __future__ import annotations

import argparse
import hashlib
import os
import shutil
import sys
import tempfile
import zipfile
from pathlib import Path

from fmu_src.build_machinery import native_build, system_build
from fmu_src.build_machinery.build_inputs import inputs_digest, recorded_digest, write_record
from fmu_src.build_machinery.build_lock import build_lock
from fmu_src.build_machinery.fmu_bundle import LOADER, core_module_name, stage_bundle
from fmu_src.build_machinery.fmu_documentation import extra_files
from fmu_src.build_machinery.kernel_cache import add_kernels
from fmu_src.build_machinery.launcher_build import with_launcher
from fmu_src.build_machinery.model_description import complete_model_description
from rotorbearing.interface import registry

ROOT = Path(__file__).resolve().parent
#: FMU name -> slave script (the registry's models); the class in the script has the FMU's name
FMUS = {model.name: model.slave_script for model in registry.MODELS}


class BuildError(Exception):
    pass


def build(name: str, dest: Path) -> Path:
    from pythonfmu.builder import FmuBuilder

    if not FmuBuilder.has_binary():
        import pythonfmu
        raise BuildError(f"pythonfmu at {Path(pythonfmu.__file__).parent} has no export library for this "
                         f"platform (is it the copy embedded in an FMU, loaded by this process?)")
    script = FMUS[name]
    interface = native_build.interface_of(name, 2)
    bounds = {n: (lo, hi) for n, (lo, _, hi, _) in interface.ranges.items()}

    dest.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix=f"build-{name}-") as temp:
        temp = Path(temp)
        staging = temp / "staging"
        staging.mkdir()
        project_files = stage_bundle(staging)
        raw = FmuBuilder.build_FMU(_unique_script(script, temp), dest=temp / "raw", project_files=project_files,
                                   canGetAndSetFMUstate=True, canSerializeFMUstate=True,
                                   canHandleVariableCommunicationStepSize=True)
        final = dest / f"{name}.fmu"
        partial = dest / f".{name}.fmu.partial"
        extras = extra_files(interface, 2,
                             "pythonfmu (the model in Python and numba, started by the FMU's launcher)")
        with zipfile.ZipFile(raw) as source, zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as target:
            for item, data in with_launcher(source, name):   # the launcher in front of pythonfmu's binary
                if item.filename == "modelDescription.xml":
                    data = complete_model_description(data, interface.variables, bounds)
                if item.filename not in extras:
                    target.writestr(item, data, compress_type=zipfile.ZIP_DEFLATED)
            for path, data in extras.items():
                target.writestr(path, data, compress_type=zipfile.ZIP_DEFLATED)
        add_kernels(partial, name)   # the first start's compiled kernels, for a machine with this CPU
        os.replace(partial, final)   # atomic: never a half-written FMU in dist/
    return final


def _unique_script(script: Path, temp: Path) -> Path:
    """A copy of the slave script named ``<FMU>_<hash of it and the core>.py``.

    pythonfmu imports the slave module by that name (resources/slavemodule.txt)
    and keeps it in sys.modules: two FMUs of different versions in one process
    would otherwise both run the one imported first.  The class, and so the
    model identifier, keep the FMU's name."""
    digest = hashlib.sha256(script.read_bytes() + core_module_name().encode()).hexdigest()[:12]
    folder = temp / "script"
    folder.mkdir()
    target = folder / f"{script.stem}_{digest}.py"
    shutil.copy2(script, target)
    shutil.copy2(LOADER, folder / LOADER.name)     # what the script imports first, as in the FMU
    return target


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description="Build the project's FMUs into a folder.")
    parser.add_argument("names", nargs="*", metavar="NAME", help=f"FMUs to build (default: all of {', '.join(FMUS)})")
    parser.add_argument("--dest", type=Path, default=ROOT / "dist", help="output folder (default: dist/)")
    parser.add_argument("--no-native", action="store_true",
                        help="build the pythonfmu FMUs only, not the native ones in DEST/native/")
    parser.add_argument("--if-stale", action="store_true",
                        help="build only if DEST was not built from these sources (another build running beside "
                             "this one is waited for, and what it built is not built again)")
    args = parser.parse_args(argv)
    names = args.names or list(FMUS)
    unknown = [n for n in names if n not in FMUS]
    if unknown:
        print(f"build_fmu: unknown FMU {unknown[0]!r}; known: {', '.join(FMUS)}", file=sys.stderr)
        return 2
    def waiting():
        print(f"another build of {args.dest} is running; waiting for it", flush=True)

    with build_lock(args.dest, on_wait=waiting):      # one build of a folder at a time
        digest = inputs_digest()        # before building: an edit made meanwhile shows next time
        if args.if_stale and recorded_digest(args.dest) == digest:
            print(f"{args.dest} is up to date")
            return 0
        return _build_all(names, args, digest)


def _build_all(names, args, digest: str) -> int:
    for name in names:
        try:
            path = build(name, args.dest)
        except Exception as error:  # one line for the user, not a traceback
            print(f"build_fmu: building {name} failed: {type(error).__name__}: {error}", file=sys.stderr)
            return 1
        print(f"built {path}")
    if set(names) == set(FMUS):
        from harness.engine.builtin_system import SYSTEMS
        for system in SYSTEMS:
            if not _built(f"the SSP {system}", lambda: build_system(args.dest, name=system)):
                return 1
    if not args.no_native:
        status = build_native_fmus(names, args.dest / "native")
        if status != 0:
            return status
    if not _built("the reference results", lambda: attach_reference_results(args.dest, names, not args.no_native)):
        return 1
    if set(names) == set(FMUS):
        write_record(args.dest, digest)   # last: the record stands for a complete dist/
    return 0


def build_native_fmus(names, dest: Path) -> int:
    """dest/fmi2/*.fmu, dest/fmi3/*.fmu, and on the FMI 2.0 ones the built-in systems (dest/EVCompressor.ssp,
    dest/EVCompressor2B.ssp: each where all its FMUs are native) and the first as one FMU, dest/EVCompressor.fmu."""
    toolchains = native_build.compilers()
    if not toolchains["linux"] and not toolchains["windows"]:
        print(f"build_fmu: no C compiler ({native_build.LINUX_CC!r} or {native_build.WINDOWS_CC!r}): the native "
              f"FMUs are not built (the pythonfmu FMUs are)", file=sys.stderr)
        return 0
    if not toolchains["windows"]:
        print(f"build_fmu: {native_build.WINDOWS_CC} not found (Debian package gcc-mingw-w64-x86-64): the native "
              f"FMUs get no Windows binary", file=sys.stderr)
    if not toolchains["aarch64"]:
        print(f"build_fmu: {native_build.AARCH64_CC} not found (Debian package gcc-aarch64-linux-gnu): the native "
              f"FMI 3.0 FMUs get no aarch64-linux binary", file=sys.stderr)
    for name in [n for n in names if n in native_build.MODEL_SOURCE]:
        for version in (2, 3):
            try:
                path, platforms = native_build.build_native(name, version, dest / f"fmi{version}", toolchains)
            except Exception as error:
                print(f"build_fmu: building the native FMI {version}.0 {name} failed: {error}", file=sys.stderr)
                return 1
            print(f"built {path} ({', '.join(platforms)})")
    if set(names) == set(FMUS):
        from harness.engine.builtin_system import SYSTEMS
        for system, described in SYSTEMS.items():
            missing = [c for c in described.components if c not in native_build.MODEL_SOURCE]
            if missing:
                print(f"build_fmu: no native {', '.join(missing)}: the native {described.ssp_name} is not built",
                      file=sys.stderr)
                continue
            if not _built(f"the native SSP {system}",
                          lambda: build_system(dest / "fmi2", dest / described.ssp_name, system)):
                return 1
            if not _built(f"{system}.fmu", lambda: build_system_fmu(dest / "fmi2", dest / f"{system}.fmu", system)):
                return 1
    return 0


def attach_reference_results(dest: Path, names, native: bool) -> str:
    """Every FMU built carries its reference results (harness/engine/reference_results.py): a model's from the
    run of its native FMI 2.0 FMU, the same reference in each of its flavours, so that verifying one flavour
    checks it against another; the system FMU its own.  A build without native FMUs attaches none: a pythonfmu
    FMU run in this process, which has imported the slaves from the sources, would run the sources' core (and
    leave its compiled kernels, under another module name, in the checkout's caches)."""
    from harness.engine import reference_results as ref
    attached = []
    for name in names:
        experiment = ref.Experiment(**registry.interface_of(name).REFERENCE_EXPERIMENT)
        natives = [dest / "native" / f"fmi{v}" / f"{name}.fmu" for v in (2, 3)]
        if not (native and natives[0].is_file()):
            continue
        flavours = [p for p in [dest / f"{name}.fmu", *natives] if p.is_file()]
        reference = ref.run_experiment(natives[0], experiment)
        for fmu in flavours:
            ref.attach(fmu, ref.reference_files(fmu, experiment, reference))
            attached.append(fmu)
    from harness.engine.builtin_system import SYSTEMS
    for name in SYSTEMS if native and set(names) == set(FMUS) else ():
        system = dest / "native" / f"{name}.fmu"
        if system.is_file():
            experiment = ref.Experiment(**system_build.REFERENCE_EXPERIMENT)
            ref.attach(system, ref.reference_files(system, experiment, ref.run_experiment(system, experiment)))
            attached.append(system)
    return f"reference results ({ref.FOLDER}/) in {len(attached)} FMUs"


def _built(what: str, make) -> bool:
    """Run one build step; a failure is one line for the user, not a traceback."""
    try:
        path = make()
    except Exception as error:
        print(f"build_fmu: building {what} failed: {type(error).__name__}: {error}", file=sys.stderr)
        return False
    print(f"built {path}")
    return True


def build_system_fmu(fmu_dir: Path, path: Path, name: str = "EVCompressor") -> Path:
    """The built-in system ``name`` on the native FMI 2.0 FMUs in ``fmu_dir`` as one FMU (see
    fmu_src/build_machinery/system_build.py)."""
    from harness.engine.builtin_system import SYSTEMS, builtin_system
    from harness.engine.master import dependency_order
    system = builtin_system(fmu_dir, name)
    return system_build.build_system_fmu(system, dependency_order(system), SYSTEMS[name].rotor, path)


def build_system(fmu_dir: Path, path: Path | None = None, name: str = "EVCompressor") -> Path:
    """The built-in system ``name`` on the FMUs in ``fmu_dir`` (default: fmu_dir/NAME.ssp)."""
    from harness.engine.builtin_system import SYSTEMS, builtin_system
    from harness.engine.ssp import write_ssp
    return write_ssp(builtin_system(fmu_dir, name), path or fmu_dir / SYSTEMS[name].ssp_name)


if __name__ == "__main__":
    sys.exit(main())
