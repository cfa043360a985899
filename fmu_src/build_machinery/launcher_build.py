"""Put the project's launcher in front of pythonfmu's export library in each FMU.

The FMU's binary (``binaries/<platform>/<model>.so`` or ``.dll``) becomes the
launcher of ``launcher/fmu_launcher.c``, compiled here with the system's C
compiler (``$CC``, else ``cc``/``gcc``/``clang``) and, for win64, MinGW-w64
(``x86_64-w64-mingw32-gcc``); pythonfmu's export library goes beside it as
``pythonfmu-export.so``/``.dll``.  ``resources/`` gets ``python.txt``, the
Python that runs the build (its shared libpython, home and site-packages),
which the launcher starts in a host that has no Python, and
``python_probe.py``, which the launcher runs to describe the Python that
``$ROTORBEARING_PYTHON`` names.

Where no compiler for a platform is found, that platform keeps pythonfmu's
plain binary, and the build says so: such a binary needs libpython preloaded
and PYTHONPATH in a host without Python (docs/native-fmus-and-hosts.md, "What a host needs").
"""
from __future__ import annotations

import importlib.util
import os
import shlex
import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]    # fmu_src/
SOURCE = HERE / "launcher" / "fmu_launcher.c"
PROBE = HERE / "launcher" / "python_probe.py"
RECORD = "resources/python.txt"
PROBE_IN_FMU = "resources/python_probe.py"
SUFFIX = {"linux64": ".so", "win64": ".dll"}
EXPORT_LIBRARY = "pythonfmu-export"
FLAGS = {"linux64": ["-shared", "-fPIC", "-O2", "-fvisibility=hidden", "-s", "-Wall", "-Wextra"],
         "win64": ["-shared", "-O2", "-s", "-Wall", "-Wextra", "-static-libgcc"]}
LIBRARIES = {"linux64": ["-ldl", "-lpthread"], "win64": []}
MINGW = "x86_64-w64-mingw32-gcc"


class LauncherError(Exception):
    pass


def _probe_module():
    spec = importlib.util.spec_from_file_location("rotorbearing_python_probe", PROBE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def fmi_headers() -> Path:
    """The FMI 2.0 headers that fmpy ships (fmi2Functions.h and its two companions)."""
    import fmpy
    return Path(fmpy.__file__).resolve().parent / "c-code"


def find_compiler(platform: str):
    """The command line of a C compiler that builds for ``platform``, or None."""
    native = _probe_module().platform_folder()
    if platform == "win64":
        candidates = [[MINGW]] + ([["gcc"], ["cc"]] if native == "win64" else [])
    elif platform == native:
        cc = os.environ.get("CC")
        candidates = [shlex.split(cc)] if cc else [["cc"], ["gcc"], ["clang"]]
    else:
        return None
    for command in candidates:
        if command and shutil.which(command[0]):
            return [shutil.which(command[0]), *command[1:]]
    return None


def compile_launcher(platform: str, compiler: list, dest: Path) -> Path:
    """Compile the launcher for ``platform`` into ``dest``."""
    out = dest / f"launcher-{platform}{SUFFIX[platform]}"
    command = [*compiler, *FLAGS[platform], f"-I{fmi_headers()}", "-o", str(out), str(SOURCE), *LIBRARIES[platform]]
    run = subprocess.run(command, capture_output=True, text=True)
    if run.returncode != 0 or not out.is_file():
        raise LauncherError(f"compiling the launcher for {platform} failed:\n{' '.join(command)}\n{run.stderr}")
    if run.stderr.strip():
        print(f"build_fmu: the compiler warned on the launcher for {platform}:\n{run.stderr}", file=sys.stderr)
    return out


class Launchers:
    """The launchers of one build: compiled once, then put into every FMU."""

    def __init__(self):
        self._binaries: dict[str, bytes | None] = {}
        self._record = None

    def binary(self, platform: str):
        """The launcher for ``platform`` as bytes, or None where it cannot be built."""
        if platform not in self._binaries:
            compiler = find_compiler(platform) if platform in SUFFIX else None
            if compiler is None:
                wanted = (f"{MINGW} (Debian: gcc-mingw-w64-x86-64)" if platform == "win64"
                          else "a C compiler ($CC, cc, gcc or clang)")
                print(f"build_fmu: no launcher for {platform}: {wanted} was not found. The FMUs' {platform} "
                      f"binary is pythonfmu's plain one, which needs libpython preloaded and PYTHONPATH set in a "
                      f"host without Python (docs/native-fmus-and-hosts.md, 'What a host needs').", file=sys.stderr)
                self._binaries[platform] = None
            else:
                with tempfile.TemporaryDirectory(prefix="launcher-") as temp:
                    self._binaries[platform] = compile_launcher(platform, compiler, Path(temp)).read_bytes()
                print(f"launcher for {platform}: compiled with {Path(compiler[0]).name}")
        return self._binaries[platform]

    def record(self) -> str:
        """resources/python.txt: the Python that runs this build."""
        if self._record is None:
            probe = _probe_module()
            description = probe.describe()
            if not description["libpython"]:
                print(f"build_fmu: {sys.executable} is not a shared build (no libpython found): in a host without "
                      f"Python the FMUs need ROTORBEARING_PYTHON set to a shared build's executable.",
                      file=sys.stderr)
            header = ("# The Python this FMU was built with: its launcher starts it in a host that has none.\n"
                      "# Set ROTORBEARING_PYTHON to the path of a Python executable to use another one.\n")
            self._record = probe.format_description(description, header)
            print(f"recorded Python for hosts without one: {description['executable']} "
                  f"({description['version']}, {description['libpython'] or 'no libpython'})")
        return self._record


_LAUNCHERS = None


def with_launcher(source: zipfile.ZipFile, model_identifier: str):
    """The members of the FMU pythonfmu built (``source``), as (ZipInfo, bytes),
    with the launcher in front of the export library of each platform it can
    be built for, and the two resources it reads."""
    global _LAUNCHERS
    if _LAUNCHERS is None:
        _LAUNCHERS = Launchers()
    wrapped = False
    for item in source.infolist():
        data = source.read(item.filename)
        folder, _, name = item.filename.rpartition("/")
        platform = folder.rpartition("/")[2]
        launcher = None
        if folder.startswith("binaries/") and name == model_identifier + SUFFIX.get(platform, "?"):
            launcher = _LAUNCHERS.binary(platform)
        if launcher is None:
            yield item, data
            continue
        yield _member(f"{folder}/{EXPORT_LIBRARY}{SUFFIX[platform]}", item), data
        yield _member(item.filename, item), launcher
        wrapped = True
    if wrapped:
        yield _member(RECORD), _LAUNCHERS.record().encode("utf-8", "surrogateescape")
        yield _member(PROBE_IN_FMU), PROBE.read_bytes()


def _member(name: str, like: zipfile.ZipInfo | None = None) -> zipfile.ZipInfo:
    import time
    info = zipfile.ZipInfo(name, date_time=like.date_time if like else time.localtime()[:6])
    info.external_attr = like.external_attr if like else 0o644 << 16
    return info
