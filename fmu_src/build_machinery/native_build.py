"""Build the native FMUs: the models in C, for FMI 2.0 and 3.0, Linux and Windows.

Each FMU carries its C sources (``sources/``, with ``buildDescription.xml``
for FMI 3.0) and the binaries compiled here: the system C compiler for
Linux, MinGW-w64 for Windows (statically linked: the DLL imports Windows
system DLLs only) and, for FMI 3.0, Debian's aarch64 cross compiler for
aarch64 Linux (FMI 2.0 names no such platform: its ``linux64`` is x86_64
to every tool).  The variable table and the modelDescription come from
the same Python tables as the pythonfmu FMUs'.  The FMI headers are fmpy's.
"""
from __future__ import annotations

import dataclasses
import hashlib
import os
import shutil
import subprocess
import tempfile
import uuid
import zipfile
from pathlib import Path

from rotorbearing import __version__
from rotorbearing.interface import registry
from rotorbearing.interface.variables import AUTHOR

from . import model_description as md
from .fmu_documentation import extra_files

NATIVE = Path(__file__).resolve().parents[1] / "native"
#: the C sources' rooms: fmi/ (the FMI 2.0 and 3.0 glue and the instance), models/ (one file per
#: model), physics/ (the kernels, the bearing, the envelope, the drive, the stepping); an FMU's
#: sources/ holds them side by side
ROOMS = ("fmi", "models", "physics")   # and system/: the system FMUs' composite (system_build.py)
#: each native model's C file stem (the registry's)
MODEL_SOURCE = {m.name: m.native for m in registry.NATIVE}
COMMON = ["stepping.c", "instance.c", "stepping.h", "units.h", "variables.h", "model.h", "instance.h"]
#: what a model's file needs beyond the common ones (the registry's: the bearing's files, a kernel of its own)
MODEL_EXTRAS = {m.name: list(m.native_extras) for m in registry.NATIVE if m.native_extras}
API = {2: "fmi2_functions.c", 3: "fmi3_functions.c"}
#: IEEE double as the numba kernel computes it: no fused multiply-adds; a function used undeclared (its
#: double result taken as an int) fails the build
CFLAGS = ["-std=c99", "-O2", "-ffp-contract=off", "-Wall", "-Wextra", "-Werror=implicit-function-declaration"]
LINUX_CC = os.environ.get("CC", "cc")
WINDOWS_CC = "x86_64-w64-mingw32-gcc"
AARCH64_CC = "aarch64-linux-gnu-gcc"
#: FMI version -> the binaries' (toolchain, folder, suffix)
PLATFORMS = {
    2: (("linux", "linux64", ".so"), ("windows", "win64", ".dll")),
    3: (("linux", "x86_64-linux", ".so"), ("windows", "x86_64-windows", ".dll"),
        ("aarch64", "aarch64-linux", ".so")),
}


class NativeBuildError(Exception):
    pass


def native_source(name: str) -> Path:
    """The C source ``name`` in its room of fmu_src/native/."""
    found = [NATIVE / room / name for room in ROOMS if (NATIVE / room / name).is_file()]
    if len(found) != 1:
        raise NativeBuildError(f"{name} is in {len(found)} rooms of {NATIVE} (must be in one of {', '.join(ROOMS)})")
    return found[0]


def fmi_headers() -> Path:
    import fmpy
    folder = Path(fmpy.__file__).parent / "c-code"
    if not (folder / "fmi2Functions.h").is_file() or not (folder / "fmi3Functions.h").is_file():
        raise NativeBuildError(f"the FMI headers are not in {folder} (fmpy's c-code folder)")
    return folder


#: what the build writes from the model's interface, beside the sources it copies
GENERATED = ("model_config.h", "model_config.c", "bearing_config.h")


def source_files(name: str, fmi_version: int) -> list[str]:
    model = MODEL_SOURCE[name]
    generated = ["model_config.h", "model_config.c"] + (["bearing_config.h"] if _bearings(name) else [])
    return COMMON + MODEL_EXTRAS.get(name, []) + [f"{model}.c", f"{model}.h", API[fmi_version]] + generated


def _bearings(name: str) -> tuple[str, ...]:
    """The name prefixes of model ``name``'s bearings (its interface's BEARING_PREFIXES)."""
    return tuple(getattr(registry.interface_of(name), "BEARING_PREFIXES", ()))


def _token(interface: md.Interface, fmi_version: int) -> str:
    digest = hashlib.sha256()
    extras = [f for files in MODEL_EXTRAS.values() for f in files]
    for name in sorted(set(COMMON + extras + [API[fmi_version]] + [f"{m}.{e}" for m in MODEL_SOURCE.values()
                                                                   for e in "ch"])):
        digest.update(native_source(name).read_bytes())
    digest.update(repr((interface.name, fmi_version, interface.variables, interface.arrays)).encode())
    if interface.bearings:
        digest.update(md.c_bearing_config().encode())
    return "{" + str(uuid.uuid5(uuid.NAMESPACE_URL, "rotorbearing:" + digest.hexdigest())) + "}"


def interface_of(name: str, fmi_version: int) -> md.Interface:
    """What the FMU of model ``name`` declares: its interface module's tables and metadata, and a token of
    them and the native sources."""
    module = registry.interface_of(name)
    arrays = tuple(module.ARRAY_OUTPUTS)
    interface = md.Interface(name, tuple(module.VARIABLES), md.declared_ranges(module), module.DESCRIPTION,
                             AUTHOR, __version__, tuple(module.DEFAULT_EXPERIMENT), "", arrays,
                             tuple(sorted({a.dimension for a in arrays})), module.REFERENCES, _bearings(name), module.NOTES)
    return dataclasses.replace(interface, token=_token(interface, fmi_version))


def compilers() -> dict[str, str | None]:
    """The C compiler for each platform, or None where it is missing."""
    return {"linux": shutil.which(LINUX_CC), "windows": shutil.which(WINDOWS_CC), "aarch64": shutil.which(AARCH64_CC)}


def _compile(compiler: str, platform: str, sources: Path, headers: Path, target: Path, c_files,
             libraries=("m",)) -> None:
    files = [str(sources / f) for f in c_files]
    command = [compiler, *CFLAGS, "-shared", "-I", str(sources), "-I", str(headers), "-o", str(target), *files]
    if platform in ("linux", "aarch64"):
        command[1:1] = ["-fPIC", "-fvisibility=hidden"]
        command += [f"-l{name}" for name in libraries]
    else:   # no MinGW runtime DLLs beside the FMU: the C runtime is Windows' own msvcrt
        command += ["-static", "-static-libgcc", "-Wl,--no-insert-timestamp"]
    target.parent.mkdir(parents=True, exist_ok=True)
    run = subprocess.run(command, capture_output=True, text=True)
    if run.returncode != 0:
        raise NativeBuildError(f"compiling {target.name} failed:\n{' '.join(command)}\n{run.stderr.strip()}")


def build_native(name: str, fmi_version: int, dest: Path, toolchains=None) -> tuple[Path, list[str]]:
    """Build dest/<name>.fmu; return it and the platforms it has binaries for."""
    interface = interface_of(name, fmi_version)
    toolchains = compilers() if toolchains is None else toolchains
    if not toolchains.get("linux") and not toolchains.get("windows"):
        raise NativeBuildError(f"no C compiler found (looked for {LINUX_CC!r} and {WINDOWS_CC!r})")
    headers = fmi_headers()
    files = source_files(name, fmi_version)
    dest.mkdir(parents=True, exist_ok=True)
    built = []
    with tempfile.TemporaryDirectory(prefix=f"native-{name}-") as temp:
        root = Path(temp) / "fmu"
        sources = root / "sources"
        sources.mkdir(parents=True)
        for f in files:
            if f not in GENERATED:
                shutil.copy2(native_source(f), sources / f)
        header, table = md.c_variable_table(interface)
        (sources / "model_config.h").write_text(header, encoding="utf-8")
        (sources / "model_config.c").write_text(table, encoding="utf-8")
        if interface.bearings:
            (sources / "bearing_config.h").write_text(md.c_bearing_config(), encoding="utf-8")
        if fmi_version == 2:
            (root / "modelDescription.xml").write_bytes(md.fmi2_native(interface, [f for f in files if f.endswith(".c")]))
        else:
            (root / "modelDescription.xml").write_bytes(md.fmi3_native(interface))
            (sources / "buildDescription.xml").write_bytes(md.fmi3_build_description(interface, files))
        write_files(root, extra_files(interface, fmi_version, "native C (no Python needed)"))
        for platform, folder, suffix in PLATFORMS[fmi_version]:
            if toolchains.get(platform):
                _compile(toolchains[platform], platform, sources, headers, root / "binaries" / folder / f"{name}{suffix}",
                         [f for f in files if f.endswith(".c")])
                built.append(folder)
        final = pack_fmu(root, dest / f"{name}.fmu")
    return final, built


def write_files(root: Path, files: dict[str, bytes]) -> None:
    """Each archive path's content under the folder ``root``."""
    for path, data in files.items():
        (root / path).parent.mkdir(parents=True, exist_ok=True)
        (root / path).write_bytes(data)


def pack_fmu(root: Path, path: Path) -> Path:
    """The folder ``root`` zipped as the FMU ``path``, which appears whole or not at all."""
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(f".{path.name}.partial")
    with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as z:
        for file in sorted(root.rglob("*")):
            if file.is_file():
                z.write(file, file.relative_to(root).as_posix())
    os.replace(partial, path)      # atomic: never a half-written FMU in dist/
    return path

