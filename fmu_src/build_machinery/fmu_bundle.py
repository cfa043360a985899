"""What every pythonfmu FMU of this project carries beside its slave script.

The model core (``rotorbearing/``, physics and numerics) and the FMI layer
(``fmu_src/rotorbearing_fmi/``) go into one package named after the hash of
their sources, ``resources/core/rotorbearing_<hash>``, named in
``resources/core.json``; plus the loader that imports it.  The build writes
the bundle; the harness compares the hash to tell a stale ``dist/``.
"""
from __future__ import annotations

import hashlib
import json
import shutil
from pathlib import Path

FMU_SRC = Path(__file__).resolve().parents[1]
ROOT = FMU_SRC.parent
CORE = ROOT / "rotorbearing"
FMI_LAYER = FMU_SRC / "rotorbearing_fmi"
LOADER = FMU_SRC / "rotorbearing_fmu_loader.py"


def _python_files(folder: Path, suffixes=(".py",)) -> list[Path]:
    return sorted(p for p in folder.rglob("*") if p.suffix in suffixes and "__pycache__" not in p.parts)


def bundle_sources() -> list[tuple[Path, Path]]:
    """(source file, path inside the bundled package) of every bundled module, and the core's data (the
    value-reference lock)."""
    files = [(p, p.relative_to(CORE)) for p in _python_files(CORE, (".py", ".json"))]
    files += [(p, p.relative_to(FMI_LAYER)) for p in _python_files(FMI_LAYER) if p.name != "__init__.py"]
    return files


def core_module_name() -> str:
    """rotorbearing_<hash of the bundled sources and the loader>."""
    digest = hashlib.sha256()
    for path in [p for p, _ in bundle_sources()] + [LOADER]:
        digest.update(path.relative_to(ROOT).as_posix().encode())
        digest.update(path.read_bytes())
    return f"rotorbearing_{digest.hexdigest()[:12]}"


def stage_bundle(staging: Path) -> list[Path]:
    """Write the files every FMU carries next to its slave script."""
    name = core_module_name()
    package = staging / "core" / name
    for source, inside in bundle_sources():
        target = package / inside
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(source, target)
    (staging / "core.json").write_text(json.dumps({"module": name}), encoding="utf-8")
    shutil.copy2(LOADER, staging / LOADER.name)
    return [staging / "core", staging / "core.json", staging / LOADER.name]
