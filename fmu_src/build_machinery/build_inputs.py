"""The digest of everything a build of dist/ is made from, and the record of it.

Every FMU and system in dist/ is made from the core (``rotorbearing/``), the
FMU sources and the build machinery (all of ``fmu_src/``: Python slaves, C
models, the launcher, the tables), ``build_fmu.py`` and the built-in systems'
description (``harness/engine/builtin_system.py``: EVCompressor and
EVCompressor2B; ``harness/engine/ssp.py``).  A build records the digest of
all of them in ``dist/build-inputs.json`` once it has written everything;
the harness rebuilds when the record is missing or differs, so an edit to
any of them (a C source, the launcher) is never answered by an old FMU.
"""
from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
RECORD = "build-inputs.json"
_FOLDERS = ("rotorbearing", "fmu_src")
_FILES = ("build_fmu.py", "harness/engine/builtin_system.py", "harness/engine/ssp.py")


def input_files(root: Path = ROOT) -> list[Path]:
    files = [root / f for f in _FILES if (root / f).is_file()]   # a tree without harness/ builds the FMUs only
    for folder in _FOLDERS:
        files += [p for p in (root / folder).rglob("*")
                  if p.is_file() and "__pycache__" not in p.parts and p.suffix != ".pyc"]
    return sorted(files, key=lambda p: p.relative_to(root).as_posix())


def inputs_digest(root: Path = ROOT) -> str:
    digest = hashlib.sha256()
    for path in input_files(root):
        name = path.relative_to(root).as_posix().encode()
        data = path.read_bytes()
        digest.update(len(name).to_bytes(8, "little") + name + len(data).to_bytes(8, "little") + data)
    return digest.hexdigest()


def write_record(dest: Path, digest: str) -> None:
    partial = dest / f".{RECORD}.partial"
    partial.write_text(json.dumps({"inputs_sha256": digest}), encoding="utf-8")
    os.replace(partial, dest / RECORD)


def recorded_digest(dest: Path) -> str | None:
    try:
        return json.loads((dest / RECORD).read_text(encoding="utf-8"))["inputs_sha256"]
    except (OSError, KeyError, TypeError, ValueError):
        return None
