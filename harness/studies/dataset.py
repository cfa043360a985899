"""``python -m harness dataset``: labelled vibration data for bearing diagnostics.

Each sample is one constant-speed run of the rotor on its bearing, of one
fault class (none, outer, inner, ball) at one point of a parameter grid: the
rotor's acceleration ax, ay (what an accelerometer on it reads, with white
sensor noise) sampled at ``sample_rate`` after a transient.  Samples run on
Dask (a local cluster or a scheduler), as the sweeps do, and are journalled
in a SweepStore (``DIR/journal.csv``): an interrupted run keeps every finished
sample and a rerun computes only the missing ones; a failed sample goes to
``DIR/journal_errors.csv`` and the others go on.

Format: one Parquet file per sample (``DIR/samples/<id>.parquet``, columns
time, ax, ay, float64; the labels also in its schema metadata), the index of
every sample with its labels (``DIR/index.parquet``, and the journal as CSV)
and ``DIR/dataset.json`` describing both.  Parquet, through pyarrow: a
columnar, compressed, typed format that pandas (``pd.read_parquet``), polars,
PyArrow, DuckDB and Spark read directly, with no schema to guess (CSV) and
no HDF5 library version to match; a file per sample lets a reader load one
sample or stream them, and lets the store write each atomically.

Randomised per sample, from its seed: the defect's position (defect_angle:
on the outer race within 30 degrees of the load, in the load zone; on the
inner race and the ball uniform on [0, 2 pi)) and the sensor noise.  The seed is derived from the
dataset's base seed and the sample's place in the grid (numpy SeedSequence),
so a rerun reproduces every sample.
"""
from __future__ import annotations

import argparse
import dataclasses
import hashlib
import json
import math
import os
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from harness.errors import UserError
from harness.methods.sweep_store import parse_set, parse_vary


CLASSES = ("none", "outer", "inner", "ball")
#: the journal's figures of each sample (the labels derived from the point, and a few features)
METRICS = ("file", "seed", "fault_type", "defect_location", "defect_angle", "severity_m", "defect_depth",
           "defect_width", "speed_rpm", "radial_load", "n_balls", "rms_ax", "rms_ay", "kurtosis_ax")
TEXT_METRICS = ("file", "fault_type")
DEFAULT_DEFECT = {"defect_width": 5e-4, "defect_depth": 2e-5}
#: rad either side of the load: the 6002's load zone under its 6 N reaches about 44 degrees
OUTER_SPREAD = math.pi / 6


@dataclass(frozen=True)
class DatasetSettings:
    samples_per_point: int = 1
    sample_rate: float = 1e5       # Hz
    duration: float = 0.5          # s kept per sample
    transient: float = 0.3         # s run before it
    noise: float = 0.02            # m/s2 rms, white
    seed: int = 0

    def check(self):
        if not (isinstance(self.samples_per_point, int) and 1 <= self.samples_per_point <= 100000):
            raise UserError(f"samples_per_point = {self.samples_per_point!r} is not allowed: must be an integer "
                            f"in [1, 100000]")
        for name, lo, hi in (("sample_rate", 1.0, 1e7), ("duration", 1e-3, 100.0), ("transient", 0.0, 100.0),
                             ("noise", 0.0, 1e6)):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and lo <= value <= hi):
                raise UserError(f"{name} = {value!r} is not allowed: must be a finite number in [{lo:g}, {hi:g}]")


def tasks(varies, sets: dict, faults, settings: DatasetSettings) -> list[dict]:
    """Every sample of the grid: the point's values, its class and its index."""
    from harness.methods.sweep_store import grid
    unknown = [f for f in faults if f not in CLASSES]
    if unknown or not faults:
        raise UserError(f"--faults {','.join(faults)!r}: each must be one of {', '.join(CLASSES)}")
    if len(set(faults)) != len(faults):
        raise UserError(f"--faults {','.join(faults)!r}: a class is given twice")
    points = grid(varies, sets)
    return [{**point, "fault": fault, "sample": k}
            for point in points for fault in faults for k in range(settings.samples_per_point)]


def sample_seed(task: dict, names, base_seed: int) -> int:
    """A seed from the base seed and the sample's identity (its values, class and index)."""
    digest = hashlib.sha256(json.dumps([task[n] for n in names], default=repr).encode()).digest()
    words = [int.from_bytes(digest[i:i + 4], "little") for i in range(0, 16, 4)]
    return int(np.random.SeedSequence([base_seed, *words]).generate_state(1)[0])


def sample_id(task: dict, names) -> str:
    return hashlib.sha256(json.dumps([task[n] for n in names], default=repr).encode()).hexdigest()[:16]


def sample_parameters(task: dict, seed: int):
    """The model parameters of a sample: the point's, the class's defect (its width and depth
    the point's or DEFAULT_DEFECT), the defect's position drawn from the seed."""
    from rotorbearing.bearing.faults import LOCATIONS

    from harness.methods.sweep_store import point_parameters
    point = {k: v for k, v in task.items() if k not in ("fault", "sample")}
    location = LOCATIONS[task["fault"]]
    rng = np.random.default_rng(seed)
    # an outer-race defect is stationary: out of the load zone it is never struck hard and shows
    # nothing (spalls form in the load zone); drawn within OUTER_SPREAD of the load's direction.
    # The inner race and the ball turn: their position at t = 0 is any angle
    angle = float(rng.uniform(-OUTER_SPREAD, OUTER_SPREAD) if location == 1 else rng.uniform(0.0, 2.0 * math.pi))
    if location:
        for name, value in DEFAULT_DEFECT.items():
            point.setdefault(name, value)
        point["defect_location"] = location
        point.setdefault("defect_angle", angle)
    else:
        point["defect_location"] = 0
    return point_parameters(point), rng


def evaluate_sample(task: dict, names, settings: DatasetSettings):
    """(task, (labels, ax, ay), None) or (task, None, error message): never raises."""
    try:
        from rotorbearing.bearing.faults import effective_depths

        from harness.methods.fault_signals import acceleration_signal
        seed = sample_seed(task, names, settings.seed)
        params, rng = sample_parameters(task, seed)
        t, ax, ay = acceleration_signal(params, settings.transient + settings.duration, settings.sample_rate,
                                        noise=settings.noise, seed=int(rng.integers(2 ** 63)))
        keep = t >= t[0] + settings.transient - 0.5 / settings.sample_rate
        n = int(round(settings.duration * settings.sample_rate))
        ax, ay = ax[keep][:n], ay[keep][:n]
        centred = ax - ax.mean()
        labels = {
            "seed": seed, "fault_type": task["fault"], "defect_location": params.defect_location,
            "defect_angle": params.defect_angle if params.defect_location else 0.0,
            "severity_m": (max(effective_depths(params.defect_location, params.defect_depth, params.defect_width,
                                                params.inner_race_radius, params.outer_race_radius,
                                                params.ball_diameter)) if params.defect_location else 0.0),
            "defect_depth": params.defect_depth if params.defect_location else 0.0,
            "defect_width": params.defect_width if params.defect_location else 0.0,
            "speed_rpm": params.speed_rpm, "radial_load": params.radial_load, "n_balls": params.n_balls,
            "rms_ax": float(np.sqrt(np.mean(centred ** 2))), "rms_ay": float(np.std(ay)),
            "kurtosis_ax": float(np.mean(centred ** 4) / np.mean(centred ** 2) ** 2),
        }
        return task, (labels, ax, ay), None
    except Exception as error:
        return task, None, f"{type(error).__name__}: {error}"


def write_sample(path: Path, ax, ay, sample_rate: float, labels: dict) -> None:
    """One sample's Parquet file, written atomically (a temporary file renamed)."""
    import pyarrow as pa
    import pyarrow.parquet as pq
    time = np.arange(len(ax)) / sample_rate
    table = pa.table({"time": time, "ax": np.asarray(ax, float), "ay": np.asarray(ay, float)})
    table = table.replace_schema_metadata({b"labels": json.dumps(labels).encode(),
                                           b"units": b'{"time": "s", "ax": "m/s2", "ay": "m/s2"}'})
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(f".{path.name}.partial")
    pq.write_table(table, partial, compression="zstd")
    os.replace(partial, path)


def run_dataset(varies, sets: dict, faults, out, workers: int | None = None, scheduler: str | None = None,
                settings: DatasetSettings | None = None, progress: bool = True, figure: bool = True) -> dict:
    """Compute every missing sample; return counts {"samples", "computed", "failed", "skipped"}."""
    from harness.methods.sweep_store import SweepStore, compute_points, point_parameters
    settings = settings or DatasetSettings()
    settings.check()
    if workers is not None and not (isinstance(workers, int) and 1 <= workers <= 256):
        raise UserError(f"workers = {workers!r} is not allowed: must be an integer in [1, 256]")
    todo_all = tasks(varies, sets, list(faults), settings)
    names = [n for n, _ in varies] + sorted(sets) + ["fault", "sample"]
    point_parameters(dict(sets))        # a bad constant fails here, before any cluster starts
    from harness.methods.fault_signals import acceleration_signal  # noqa: F401  (and a bad sample rate before the cluster)
    interval = 1.0 / settings.sample_rate
    solver_step = point_parameters(dict(sets)).solver_step
    if not math.isclose(round(interval / solver_step) * solver_step, interval, rel_tol=1e-9):
        raise UserError(f"sample_rate = {settings.sample_rate!r} is not allowed: 1/sample_rate must be a whole "
                        f"multiple of solver_step = {solver_step!r} s")
    definition = {"vary": {n: v for n, v in varies}, "set": sets, "faults": list(faults),
                  "settings": dataclasses.asdict(settings)}
    out = Path(out)
    with SweepStore(out, names, definition, metrics=METRICS, text_metrics=TEXT_METRICS, stem="journal") as store:
        todo = store.missing(todo_all)
        counts = {"samples": len(todo_all), "computed": 0, "failed": 0, "skipped": len(todo_all) - len(todo)}
        if todo:
            def store_sample(task, result):        # in the client: the signals to Parquet, their file in the journal
                labels, ax, ay = result
                file = f"samples/{sample_id(task, names)}.parquet"
                write_sample(out / file, ax, ay, settings.sample_rate, {**{n: task[n] for n in names}, **labels})
                return {"file": file, **labels}
            counts["computed"], counts["failed"] = compute_points(
                store, todo, evaluate_sample, workers, scheduler, progress, "dataset", on_result=store_sample,
                what="sample", names=names, settings=settings)
        index = write_index(store, names)
        write_description(out, definition, names, index, counts)
        if figure and index:
            dataset_figure(out, index, settings)
        return counts


def write_index(store, names) -> list[dict]:
    """DIR/index.parquet from the journal: one row per sample, its labels and file."""
    import csv

    import pyarrow as pa
    import pyarrow.parquet as pq

    from harness.methods.sweep_store import parse_cell
    if not store.path.is_file():
        return []
    with open(store.path, newline="") as f:
        rows = [{k: (v if k in TEXT_METRICS else parse_cell(v)) for k, v in r.items()} for r in csv.DictReader(f)]
    if not rows:
        return []
    columns = {k: [r[k] for r in rows] for k in rows[0]}
    partial = store.out / ".index.parquet.partial"
    pq.write_table(pa.table(columns), partial)
    os.replace(partial, store.out / "index.parquet")
    return rows


def write_description(out: Path, definition, names, index, counts) -> None:
    from harness.files import atomic_write
    doc = {
        "description": "Labelled vibration of a rotor on an NSK 6002 deep-groove ball bearing (EV air-conditioning "
                       "compressor motor), healthy and with a localized defect on the outer race, the inner race or "
                       "a ball: the rotor's acceleration, as an accelerometer on it reads, with white sensor noise.",
        "format": "Apache Parquet (pyarrow): one file per sample, and an index",
        "why": "columnar, compressed and typed; read directly by pandas.read_parquet, polars, pyarrow, DuckDB, Spark",
        "index": "index.parquet (and the journal, journal.csv): one row per sample, its labels and its file",
        "sample_files": {"path": "samples/<id>.parquet", "columns": {"time": "s, from the sample's start",
                                                                     "ax": "m/s2, along the radial load",
                                                                     "ay": "m/s2, across it"},
                         "metadata": "schema metadata 'labels' (JSON): the sample's row of the index"},
        "labels": {"fault_type": "none, outer, inner or ball (the class)",
                   "defect_location": "0 none, 1 outer race, 2 inner race, 3 ball",
                   "severity_m": "depth the balls drop into the defect [m]: min(depth, how far ball and race "
                                 "close bridging its edges); a ball defect's deeper one, at the inner race",
                   "defect_depth": "[m]", "defect_width": "[m], along the race",
                   "defect_angle": "[rad], randomised from the seed (outer race: within 30 degrees of the load, in "
                                   "the load zone; inner race and ball: any angle, at t = 0)",
                   "speed_rpm": "[rpm]", "radial_load": "[N]", "n_balls": "",
                   "seed": "the sample's seed (defect angle and noise), from the base seed and the sample's identity",
                   "sample": "index of the sample at its grid point and class",
                   "rms_ax": "[m/s2]", "rms_ay": "[m/s2]", "kurtosis_ax": "kurtosis of ax (3 for Gaussian noise)"},
        "grid_columns": names,
        "definition": definition,
        "samples": len(index), "counts": counts,
        "load": "import pandas as pd; index = pd.read_parquet('index.parquet'); "
                "signal = pd.read_parquet(index.file[0])",
    }
    atomic_write(out / "dataset.json", lambda f: f.write(json.dumps(doc, indent=2).encode()))


def dataset_figure(out: Path, index, settings: DatasetSettings) -> None:
    """DIR/dataset.png: one sample of each class, its signal and envelope spectrum, the fault lines marked."""
    import pyarrow.parquet as pq

    import rotorbearing as rb

    from harness.analysis.diagnosis import diagnose, kinematic_frequencies
    from harness.analysis.figures import close, faults_figure
    signals = {}
    for fault in CLASSES:
        row = next((r for r in index if r["fault_type"] == fault), None)
        if row is None:
            continue
        table = pq.read_table(out / row["file"])
        t, ax = table.column("time").to_numpy(), table.column("ax").to_numpy()
        params = rb.RotorBearingParameters(n_balls=int(row["n_balls"]), omega=float(row["speed_rpm"]) * rb.RPM)
        f_rot = abs(params.omega) / (2 * math.pi)
        d = diagnose(t, ax, f_rot, kinematic_frequencies(params), transient=0.0)
        signals[f"{fault} ({row['speed_rpm']:g} rpm)"] = (t, ax, d)
    fig = faults_figure(signals, out / "dataset.png")
    close(fig)


# -- the command line: ``python -m harness dataset`` ------------------------------------------

COMMAND = "dataset"


def add_parser(commands) -> argparse.ArgumentParser:
    """The sub-command's parser, its options the study's keyword arguments."""
    data = commands.add_parser(COMMAND, help="labelled vibration data of faulty and healthy bearings, on Dask")
    data.add_argument("--vary", dest="vary", action="append", default=[], metavar="NAME=START:STOP:COUNT",
                      help="a parameter to vary (repeat for a grid); speed as speed_rpm, defect size as "
                           "defect_depth / defect_width")
    data.add_argument("--set", dest="set", action="append", default=[], metavar="NAME=VALUE",
                      help="a parameter held fixed")
    data.add_argument("--faults", dest="faults", default="none,outer,inner,ball",
                      help="fault classes, comma separated (default none,outer,inner,ball)")
    data.add_argument("--samples-per-point", dest="samples_per_point", type=int, default=1,
                      help="samples per grid point and class (each with its own seed: defect position and noise)")
    data.add_argument("--sample-rate", dest="sample_rate", type=float, default=1e5, help="[Hz] (default 100000)")
    data.add_argument("--duration", dest="duration", type=float, default=0.5, help="signal kept per sample [s]")
    data.add_argument("--transient", dest="transient", type=float, default=0.3,
                      help="run before the kept signal [s] (default 0.3)")
    data.add_argument("--noise", dest="noise", type=float, default=0.02, help="sensor noise [m/s2 rms]")
    data.add_argument("--seed", dest="seed", type=int, default=0, help="the dataset's base seed")
    data.add_argument("--out", dest="out", type=Path, default=Path("out/dataset"), help="output folder")
    data.add_argument("--workers", dest="workers", type=int, default=None, help="local cluster processes")
    data.add_argument("--scheduler", dest="scheduler", default=None, metavar="ADDRESS", help="an existing scheduler")
    data.add_argument("--quiet", dest="quiet", action="store_true", help="no progress display")
    data.set_defaults(run=run)
    return data


def run(args) -> int:
    """The command's work, printed."""
    varies = [parse_vary(v) for v in args.vary]
    sets = dict(parse_set(s) for s in args.set)
    faults = [f.strip() for f in args.faults.split(",") if f.strip()]
    settings = DatasetSettings(samples_per_point=args.samples_per_point, sample_rate=args.sample_rate,
                               duration=args.duration, transient=args.transient, noise=args.noise, seed=args.seed)
    started = time.perf_counter()
    counts = run_dataset(varies, sets, faults, args.out, workers=args.workers, scheduler=args.scheduler,
                         settings=settings, progress=not args.quiet)
    wall = time.perf_counter() - started
    print(f"{counts['samples']} samples: {counts['computed']} computed, {counts['skipped']} already in "
          f"{args.out}, {counts['failed']} failed ({wall:.1f} s); wrote {args.out}/dataset.json, index.parquet, "
          f"samples/, dataset.png")
    return 1 if counts["failed"] else 0
