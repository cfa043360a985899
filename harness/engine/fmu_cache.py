"""FMUs unpacked once: each FMU file is extracted into the user's cache
folder under the SHA-256 of its content, and its modelDescription is parsed
once per process, so that a run's set-up is loading the libraries only.

A folder is made under a temporary name and renamed into place when complete
(a concurrent process loses the race harmlessly), and checked against the
FMU's own sizes and CRC-32s each time it is used.  An FMU that is already in
use in this process, or that may be instantiated only once per process, gets
a private copy, as every instance had before: its library is then loaded
from another file, with state of its own.
"""
from __future__ import annotations

import hashlib
import os
import shutil
import tempfile
import zipfile
import zlib
from dataclasses import dataclass
from pathlib import Path

import fmpy

CACHE_ENV = "HARNESS_FMU_CACHE"
_DESCRIPTIONS: dict[str, object] = {}
_IN_USE: dict[str, int] = {}


def cache_root() -> Path:
    if os.environ.get(CACHE_ENV):
        return Path(os.environ[CACHE_ENV])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "rotorbearing" / "harness-fmus"


def digest(path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def model_description(path, key: str):
    """fmpy's ModelDescription of the FMU ``path`` whose digest is ``key`` (parsed once)."""
    if key not in _DESCRIPTIONS:
        _DESCRIPTIONS[key] = fmpy.read_model_description(str(path))
    return _DESCRIPTIONS[key]


@dataclass
class Unpacked:
    directory: Path
    key: str
    private: bool          # a copy of this instance's own, removed on release


def acquire(path, key: str, once_per_process: bool, prefix: str = "fmu-") -> Unpacked:
    """The folder the FMU ``path`` (digest ``key``) is extracted in, for one instance."""
    if not once_per_process and not _IN_USE.get(key):
        shared = _shared(path, key)
        if shared is not None:
            _IN_USE[key] = _IN_USE.get(key, 0) + 1
            return Unpacked(shared, key, False)
    directory = Path(tempfile.mkdtemp(prefix=prefix))
    try:
        fmpy.extract(str(path), directory)
    except BaseException:
        shutil.rmtree(directory, ignore_errors=True)
        raise
    return Unpacked(directory, key, True)


def release(unpacked: Unpacked) -> None:
    if unpacked.private:
        shutil.rmtree(unpacked.directory, ignore_errors=True)
    elif _IN_USE.get(unpacked.key):
        _IN_USE[unpacked.key] -= 1


def _shared(path, key: str) -> Path | None:
    """The cached folder of ``key``, checked against the FMU and extracted (again) if it is not
    whole; None if the cache cannot be written."""
    target = cache_root() / key
    if _whole(target, path):
        return target
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(prefix=f".{key[:16]}-", dir=target.parent))
    except OSError:
        return None
    try:
        if target.exists():
            os.rename(target, staging / "damaged")   # a library loaded from it stays mapped
        fmpy.extract(str(path), staging / "fmu")
        os.rename(staging / "fmu", target)       # atomic; loses a race harmlessly
    except OSError:
        pass
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return target if _whole(target, path) else None


def _whole(folder: Path, path) -> bool:
    """Whether ``folder`` holds every file of the FMU ``path`` with its size and CRC-32: a folder
    from the cache is trusted no more than any input (a run cut short, a file edited or removed)."""
    if not (folder / "modelDescription.xml").is_file():
        return False
    with zipfile.ZipFile(path) as z:
        for info in z.infolist():
            if info.is_dir():
                continue
            member = folder / info.filename
            try:
                if member.stat().st_size != info.file_size or zlib.crc32(member.read_bytes()) != info.CRC:
                    return False
            except OSError:
                return False
    return True
