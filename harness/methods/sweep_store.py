"""Parameter sweeps on dask.distributed.

Each point is one constant-speed run of the rotor on its bearing or
bearings (the core kernel, or the model's FMU with ``via_fmu``; the models
are in ``sweep_models``), reduced to a row of figures.  Points run on a local cluster (the machine's cores) or on an
existing scheduler; each finished point is appended to ``DIR/sweep.csv`` at
once (one complete line per write; a line cut short by a kill is dropped when
the store is opened again), so an interrupted sweep loses nothing finished,
stores nothing twice, and a rerun computes only the missing points.  A failed point is
written to ``DIR/sweep_errors.csv`` with its error and does not stop the
others.
"""
from __future__ import annotations

import csv
import io
import json
import math
import os
import sys
from pathlib import Path

import numpy as np

from harness.errors import UserError
from harness.methods.cluster import Cluster
from harness.methods.sweep_models import DEFAULT_MODEL, MODELS, field_of, point_model, sweep_model

#: a sweep's figures of a rotor-bearing point
METRICS = MODELS[DEFAULT_MODEL].metrics


def parameter_names(model: str = DEFAULT_MODEL) -> list[str]:
    return ["speed_rpm"] + sweep_model(model).parameter_names()


#: the most output samples one run may record (1000 s at 1e-4 s, 56 MB per column set)
MAX_SAMPLES = 10_000_000


def check_samples(n: int, what: str, output_interval: float):
    """Refuse a run of ``n`` samples beyond MAX_SAMPLES (it would end in a MemoryError)."""
    if n > MAX_SAMPLES:
        raise UserError(f"{what} take {n * output_interval:.4g} s of simulation ({n:.3g} samples at "
                        f"{output_interval:g} s), more than {MAX_SAMPLES:.0e}: give a higher speed or "
                        f"fewer revolutions")


# -- the grid ------------------------------------------------------------------
def _number(name, text):
    try:
        value = float(text)
    except ValueError:
        raise UserError(f"{name} = {text!r} is not a number") from None
    if not math.isfinite(value):
        raise UserError(f"{name} = {text!r} is not allowed: must be finite")
    return value


def parse_vary(text: str, model: str = DEFAULT_MODEL):
    """'NAME=START:STOP:COUNT' -> (name, values), NAME a parameter of ``model`` (see sweep_models)."""
    name, eq, spec = text.partition("=")
    name = name.strip()
    parts = spec.split(":")
    if not eq or len(parts) != 3:
        raise UserError(f"--vary {text!r}: expected NAME=START:STOP:COUNT")
    _check_name(name, model)
    start, stop = _number(f"{name} start", parts[0]), _number(f"{name} stop", parts[1])
    try:
        count = int(parts[2])
    except ValueError:
        raise UserError(f"--vary {text!r}: COUNT = {parts[2]!r} is not an integer") from None
    if not 1 <= count <= 100_000:
        raise UserError(f"--vary {text!r}: COUNT = {count} is not allowed: must be in [1, 100000]")
    values = np.linspace(start, stop, count)
    if field_of(name) == "n_balls":
        if not np.allclose(values, np.round(values)):
            raise UserError(f"--vary {text!r}: {name} takes whole numbers (choose COUNT so the steps are whole)")
        values = np.round(values).astype(int)
    return name, [v.item() for v in values]


def parse_set(text: str, model: str = DEFAULT_MODEL):
    name, eq, value = text.partition("=")
    name = name.strip()
    if not eq:
        raise UserError(f"--set {text!r}: expected NAME=VALUE")
    _check_name(name, model)
    if field_of(name) == "contact_stiffness" and value.strip() == "geometry":
        return name, "geometry"
    number = _number(name, value)
    if field_of(name) == "n_balls":
        if not number.is_integer():
            raise UserError(f"{name} = {value!r} is not allowed: must be an integer")
        number = int(number)
    return name, number


def _check_name(name, model: str = DEFAULT_MODEL):
    if name not in parameter_names(model):
        raise UserError(f"unknown parameter {name!r}; known: {sweep_model(model).known()}")


def grid(varies, sets) -> list[dict]:
    names = [n for n, _ in varies]
    if len(set(names)) != len(names) or set(names) & set(sets):
        raise UserError("a parameter is given twice (in --vary or --set)")
    points = [dict(sets)]
    for name, values in varies:
        points = [{**p, name: v} for p in points for v in values]
    return points


def point_parameters(point: dict):
    """The core's parameters of a rotor-bearing sweep point (validated there); other models'
    with ``sweep_models.point_model``."""
    return point_model(point)


# -- one point -----------------------------------------------------------------------
# -- the store ---------------------------------------------------------------------
def _key(point: dict, names) -> tuple:
    return tuple(repr(point[n]) for n in names)


class SweepStore:
    """sweep.csv (finished points), sweep_errors.csv (failed ones), sweep.json (the definition).

    Both CSV files are append-only journals of whole lines: each row is one
    ``write`` on an O_APPEND descriptor, then fsync.  A process killed during
    that write leaves at most the end of the last line missing; opening the
    store again puts such a file back to its last complete line (an atomic
    rewrite) before anything is appended, so a later row never lands on a
    partial one.  A row counts as stored only when its line is complete and
    every figure in it reads back; a point is stored once.  While a store is
    open it holds an exclusive lock on sweep.json: two sweeps cannot write
    into one folder at the same time.

    ``metrics`` names the figures stored after the point's ``names`` (default: a sweep's).
    """

    def __init__(self, out: Path, names: list[str], definition: dict, metrics=METRICS,
                 text_metrics=("motion_class",), stem: str = "sweep", refusal: str | None = None):
        # metrics, text_metrics, stem: the figures of each row (those that are text, not numbers) and the
        # files' name (STEM.csv, STEM_errors.csv, STEM.json); the sweep's by default
        self.out, self.names = Path(out), names
        self.metrics, self.text_metrics = tuple(metrics), tuple(text_metrics)
        self.out.mkdir(parents=True, exist_ok=True)
        meta = self.out / f"{stem}.json"
        if meta.is_file():
            try:
                previous = json.loads(meta.read_text())
            except ValueError:
                previous = None
            if previous != definition:      # refusal: the study's own words for it
                raise UserError(refusal or f"{self.out} holds a different {stem} ({stem}.json); give another "
                                           f"--out or remove it")
        else:
            from harness.files import atomic_write
            atomic_write(meta, lambda f: f.write(json.dumps(definition, indent=2).encode()))
        self._lock = _lock(meta)
        self.path = self.out / f"{stem}.csv"
        self.errors = self.out / f"{stem}_errors.csv"
        self.header = names + list(self.metrics)
        self.done = {}
        try:
            self._load()
            _repair(self.errors, self.names + ["error"], lambda row: len(row) == len(self.names) + 1)
        except BaseException:
            self.close()
            raise

    def close(self):
        if self._lock is not None:
            os.close(self._lock)          # releases the lock
            self._lock = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _valid(self, row) -> bool:
        if len(row) != len(self.header):
            return False
        figures = dict(zip(self.metrics, row[len(self.names):]))
        try:
            for name in self.metrics:
                if name not in self.text_metrics:
                    float(figures[name])
        except ValueError:
            return False
        return all(figures[name] for name in self.text_metrics) and all(row[:len(self.names)])

    def _load(self):
        rows = _repair(self.path, self.header, self._valid, unique=len(self.names))
        for row in rows:
            point = {n: parse_cell(v) for n, v in zip(self.names, row)}
            self.done[_key(point, self.names)] = row

    def _append(self, path, header, row):
        new = not path.is_file() or path.stat().st_size == 0
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        if new:
            writer.writerow(header)
        writer.writerow(row)
        # one write of whole lines on an O_APPEND descriptor, flushed to disk
        fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
        try:
            os.write(fd, buffer.getvalue().encode())
            os.fsync(fd)
        finally:
            os.close(fd)

    def add(self, point, metrics):
        key = _key(point, self.names)
        if key in self.done:
            return                          # stored once
        row = [_format(point[n]) for n in self.names] + [_format(metrics[m]) for m in self.metrics]
        self._append(self.path, self.header, row)
        self.done[key] = row

    def add_error(self, point, message):
        one_line = " ".join(str(message).splitlines())      # a journal row is one line
        self._append(self.errors, self.names + ["error"], [_format(point[n]) for n in self.names] + [one_line])

    def missing(self, points):
        return [p for p in points if _key(p, self.names) not in self.done]


def _lock(path: Path):
    """An exclusive lock on ``path`` (a descriptor to close), or a UserError."""
    try:
        import fcntl
    except ImportError:             # not POSIX: no lock
        return None
    fd = os.open(path, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(fd)
        raise UserError(f"{path.parent} is in use by another sweep; wait for it or give another --out") from None
    return fd


def _repair(path: Path, header, valid, unique: int | None = None) -> list[list[str]]:
    """The rows of the journal ``path`` that are complete and ``valid`` (with
    ``unique``, only the first row of each value of its first ``unique``
    fields).  When the file held anything else (a line cut short, a row that
    does not read back, a repeat), it is rewritten atomically to hold just
    the header and those rows."""
    if not path.is_file():
        return []
    complete, _, tail = path.read_bytes().rpartition(b"\n")
    lines = complete.split(b"\n") if complete else []
    rows, seen = [], set()
    if lines:
        first = next(csv.reader([lines[0].decode(errors="replace")]), [])
        if first != header:
            raise UserError(f"{path}: its columns do not match this sweep")
        for line in lines[1:]:
            try:
                row = next(csv.reader([line.decode()]), None)
            except (UnicodeDecodeError, csv.Error):
                continue
            if row is None or not valid(row):
                continue
            if unique is not None:
                key = tuple(row[:unique])
                if key in seen:
                    continue
                seen.add(key)
            rows.append(row)
    if tail or len(lines) != (len(rows) + 1 if lines else 0):
        from harness.files import atomic_write
        buffer = io.StringIO()
        csv.writer(buffer, lineterminator="\n").writerows([header] + rows if lines else [])
        atomic_write(path, lambda f: f.write(buffer.getvalue().encode()))
    return rows


def _format(value):
    if isinstance(value, float):
        return repr(value)
    return str(value)


def parse_cell(text):
    try:
        number = float(text)
    except ValueError:
        return text
    return int(number) if number.is_integer() and "." not in text and "e" not in text.lower() else number


# -- running -------------------------------------------------------------------------
def compute_points(store: SweepStore, todo: list[dict], evaluate, workers: int | None, scheduler: str | None,
                   progress: bool = True, label: str = "sweep", on_result=None, what: str = "point",
                   **kwargs) -> tuple[int, int]:
    """Run ``evaluate(point, **kwargs)`` -> (point, result, error) for every point of ``todo`` on
    Dask, storing each as it finishes (a failure in the errors file, reported on stderr);
    return (computed, failed).  The result is the point's metrics, or what ``on_result(point,
    result)`` makes of it here, in the client (e.g. a file written, its name stored).  An
    interruption cancels what is pending and keeps what is stored."""
    from dask.distributed import as_completed

    from harness.progress import Progress
    computed = failed = 0
    bar = Progress(len(todo), enabled=progress, label=label)
    with Cluster(workers, scheduler) as client:
        futures = client.map(evaluate, todo, pure=False, **kwargs)
        try:
            for done, future in enumerate(as_completed(futures), start=1):
                try:
                    point, result, error = future.result()
                except Exception as crash:          # e.g. a worker killed while computing it
                    point, result, error = todo[futures.index(future)], None, f"{type(crash).__name__}: {crash}"
                if error is None:
                    store.add(point, on_result(point, result) if on_result else result)
                    computed += 1
                else:
                    store.add_error(point, error)
                    failed += 1
                    print(f"\n{what} {point} failed: {error}", file=sys.stderr)
                future.release()                    # a point's result may be large (a dataset's signals)
                bar.update(done)
        finally:
            pending = [f for f in futures if not f.done()]
            if pending:                  # interrupted: what finished is already stored
                client.cancel(pending)
            bar.close()
    return computed, failed

