"""Result files: structured arrays (``time`` first) as CSV and NPZ, written
atomically, so an error never leaves a half-written file behind."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from harness.errors import UserError
from harness.files import atomic_write


def write_csv(result: np.ndarray, path) -> Path:
    """The FMI cross-check CSV format: quoted names, one row per time."""
    path = Path(path)
    names = result.dtype.names
    columns = [result[n] for n in names]
    formats = ["%d" if np.issubdtype(result.dtype[n], np.integer) else "%.17g" for n in names]

    def write(f):
        f.write((",".join(f'"{n}"' for n in names) + "\n").encode())
        for row in zip(*columns):
            f.write((",".join(fmt % v for fmt, v in zip(formats, row)) + "\n").encode())
    atomic_write(path, write)
    return path


def write_npz(result: np.ndarray, path) -> Path:
    path = Path(path)
    atomic_write(path, lambda f: np.savez(f, result=result))
    return path


def write_results(result: np.ndarray, out_dir) -> list[Path]:
    out_dir = Path(out_dir)
    return [write_csv(result, out_dir / "result.csv"), write_npz(result, out_dir / "result.npz")]


def read_result(path) -> np.ndarray:
    """A result from .npz (ours) or .csv (any tool's, time first); nothing is unpickled."""
    path = Path(path)
    if not path.is_file():
        raise UserError(f"result file {str(path)!r} does not exist")
    if path.suffix.lower() == ".npz":
        try:
            with np.load(path, allow_pickle=False) as data:
                return data["result"]
        except Exception as error:
            raise UserError(f"{path}: not a result file of this harness: {error}") from None
    try:
        data = np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8",
                             deletechars="", replace_space="_")
    except Exception as error:
        raise UserError(f"{path}: cannot be read as CSV: {error}") from None
    if data.dtype.names is None or data.dtype.names[0] != "time" or data.ndim != 1 or data.size < 2:
        raise UserError(f"{path}: expected a CSV with a header, 'time' first, and at least two rows")
    for name in data.dtype.names:
        if not np.issubdtype(data.dtype[name], np.number):
            raise UserError(f"{path}: column {name!r} is not numeric")
    return data
