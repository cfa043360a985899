"""Load the model core that an FMU of this project carries.

Each FMU bundles the core package under a name unique to its content
(``resources/core/rotorbearing_<hash>``, named in ``resources/core.json``),
so FMUs of different versions never share a module in one process.  The
package is copied once to a per-user folder that survives re-extraction of
the FMU, and imported from there: numba then keeps its compiled kernels
beside it and a second run does not compile again.  The kernels an FMU
carries, compiled at build time (see kernel_cache.py in the sources), come
along; an FMU of the same core that finds the folder made by another adds
those it lacks.

Where no bundle is present (the slave run from the source tree, as the
build and the harness do to read its variable table) the same package is
assembled from the sources: the installed ``rotorbearing`` and the FMI
layer in ``rotorbearing_fmi/`` beside the slave, as one package.

The interface, ``load_core(slave_file)``, must stay stable: FMUs of
different versions may share this module in one process.
"""
import importlib
import importlib.util
import json
import os
import shutil
import sys
import tempfile
from pathlib import Path

CACHE_ENV = "ROTORBEARING_CACHE_DIR"
#: the package name of the core assembled from the source tree
SOURCE_PACKAGE = "rotorbearing_fmu_source"


def cache_root() -> Path:
    """Where bundled cores (and their numba caches) are kept."""
    if os.environ.get(CACHE_ENV):
        return Path(os.environ[CACHE_ENV])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "rotorbearing" / "fmu-cores"


def _stable_copy(source: Path, name: str):
    """The folder holding a stable copy of package ``name``, or None if it cannot be made."""
    root = cache_root()
    target = root / name
    if (target / "__init__.py").is_file():
        for shipped in sorted(source.rglob("__pycache__")):     # the package's and each sub-package's
            _add_kernels(shipped, target / shipped.relative_to(source))
        return root
    try:
        root.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(prefix=f".{name}-", dir=root))
        shutil.copytree(source, staging / name)
        try:
            os.rename(staging / name, target)    # atomic; loses a race harmlessly
        except OSError:
            pass
        shutil.rmtree(staging, ignore_errors=True)
    except OSError:
        return None
    return root if (target / "__init__.py").is_file() else None


def _add_kernels(shipped: Path, cache: Path):
    """numba's files of each function in ``shipped`` whose function has none in ``cache`` (an index
    is never mixed with another's data); its data first, its index last, each renamed into place."""
    if not shipped.is_dir():
        return
    try:
        cache.mkdir(exist_ok=True)
        present = {p.name for p in cache.iterdir()}
        for index in sorted(shipped.glob("*.nbi")):
            stem = index.name[:-len(".nbi")]
            if any(n.startswith(stem + ".") for n in present):
                continue
            for path in sorted(shipped.glob(stem + ".*.nbc")) + [index]:
                staging = cache / f".{path.name}.{os.getpid()}"
                shutil.copyfile(path, staging)
                os.replace(staging, cache / path.name)
    except OSError:
        pass     # numba compiles what it does not find


def _import_package(name, folder: Path, more_folders=()):
    """Import the package in ``folder`` as ``name`` (its modules may also come from ``more_folders``)."""
    spec = importlib.util.spec_from_file_location(
        name, folder / "__init__.py", submodule_search_locations=[str(folder), *map(str, more_folders)])
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[name]
        raise


def _resources_of(slave_file: Path) -> Path:
    """The folder the slave script runs from.

    pythonfmu executes the script of every new instance in the module object
    of the first, whose ``__file__`` still names the first instance's
    folder, which the host may have deleted since (fmpy's simulate_fmu
    does).  The folder it inserted first on sys.path for this instance is
    the one that holds this script and a bundle.
    """
    folder = slave_file.resolve().parent
    if (folder / "core.json").is_file() or (folder / "rotorbearing_fmi").is_dir():
        return folder
    for entry in sys.path:
        candidate = Path(entry)
        if (candidate / "core.json").is_file() and (candidate / slave_file.name).is_file():
            return candidate
    return folder


def load_core(slave_file):
    """The core package for the slave defined in ``slave_file``, with its
    ``fmi_slave`` module loaded."""
    resources = _resources_of(Path(slave_file))
    manifest = resources / "core.json"
    if not manifest.is_file():
        name = SOURCE_PACKAGE
        if name not in sys.modules:
            core_folder = Path(importlib.util.find_spec("rotorbearing").submodule_search_locations[0])
            layer = resources / "rotorbearing_fmi"
            if not layer.is_dir():      # a copy of the script elsewhere (the build's): the checkout's layer
                layer = core_folder.parent / "fmu_src" / "rotorbearing_fmi"
            _import_package(name, core_folder, [layer])
    else:
        name = json.loads(manifest.read_text(encoding="utf-8"))["module"]
        if name not in sys.modules:
            bundled = resources / "core"
            folder = _stable_copy(bundled / name, name) or bundled
            _import_package(name, folder / name)
    core = importlib.import_module(name)
    importlib.import_module(name + ".fmi_slave")
    return core
