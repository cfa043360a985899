"""Two builds' FMUs side by side in one process: doSteps interleaved, medians, the speed ratio.

    python benchmarks/compare_builds.py BASELINE_DIST CHANGED_DIST [--model RotorBearing] [--repeats 15]
                                        [--set NAME=VALUE ...]

Whether a change of the sources made an FMU slower, measured as the bench measures (a ratio
against a baseline of the same run): each FMU of one build runs beside the same FMU of the
other in this process (each carries its own core under a name unique to its content, so both
load), both warmed up, then blocks of doSteps alternate between them, so that the machine's load
falls on both alike. For each flavour (the pythonfmu FMU, the native FMI 2.0 one) and
communication step it prints both real-time factors and changed/baseline speed (above 1: faster).
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

FLAVOURS = {"pythonfmu": "{model}.fmu", "native": "native/fmi2/{model}.fmu"}
#: communication steps [s] and doSteps a block
STEPS = ((1e-5, 2000), (1e-4, 1000), (1e-3, 100))


def _open(path: Path, name: str, start_values: dict):
    import fmpy
    from fmpy.fmi2 import FMU2Slave
    md = fmpy.read_model_description(str(path))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=fmpy.extract(str(path)),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    fmu.instantiate()
    references = {v.name: v for v in md.modelVariables}
    for key, value in start_values.items():
        if key not in references:
            raise SystemExit(f"compare_builds: --set {key}: {path} has no variable of that name")
        v = references[key]
        if v.type == "Integer":
            fmu.setInteger([v.valueReference], [int(value)])
        else:
            fmu.setReal([v.valueReference], [value])
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    return fmu


def _block(fmu, t: float, h: float, n: int) -> tuple[float, float]:
    start = time.perf_counter()
    for k in range(n):
        fmu.doStep(t + k * h, h)
    return time.perf_counter() - start, t + n * h


def compare(baseline: Path, changed: Path, model: str, repeats: int, start_values=None) -> list[dict]:
    rows = []
    for flavour, pattern in FLAVOURS.items():
        paths = {"baseline": baseline / pattern.format(model=model), "changed": changed / pattern.format(model=model)}
        if not all(p.is_file() for p in paths.values()):
            continue
        for h, n in STEPS:
            fmus = {k: _open(p, k, start_values or {}) for k, p in paths.items()}
            clock = dict.fromkeys(fmus, 0.0)
            times = {k: [] for k in fmus}
            try:
                for k, fmu in fmus.items():                  # warm-up: compiled kernels, caches
                    _, clock[k] = _block(fmu, clock[k], h, max(n // 4, 1))
                for _ in range(repeats):
                    for k, fmu in fmus.items():
                        elapsed, clock[k] = _block(fmu, clock[k], h, n)
                        times[k].append(elapsed)
            finally:
                for fmu in fmus.values():
                    fmu.terminate()
                    fmu.freeInstance()
            base, new = statistics.median(times["baseline"]), statistics.median(times["changed"])
            rows.append({"flavour": flavour, "step_s": h, "baseline_rtf": n * h / base, "changed_rtf": n * h / new,
                         "speed_ratio": base / new})
    return rows


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("baseline", type=Path, help="the dist/ folder of the baseline build")
    parser.add_argument("changed", type=Path, help="the dist/ folder of the changed build")
    parser.add_argument("--model", default="RotorBearing", help="the FMU compared (default RotorBearing)")
    parser.add_argument("--repeats", type=int, default=15, help="blocks of doSteps of each build (default 15)")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="a start value of both FMUs (repeatable), e.g. contact_model=1")
    args = parser.parse_args(argv)
    start_values = {}
    for item in args.set:
        name, _, value = item.partition("=")
        try:
            start_values[name.strip()] = float(value)
        except ValueError:
            parser.error(f"--set {item!r}: give NAME=VALUE with a number")
    rows = compare(args.baseline, args.changed, args.model, args.repeats, start_values)
    if not rows:
        print(f"compare_builds: no {args.model}.fmu in both {args.baseline} and {args.changed}", file=sys.stderr)
        return 2
    print(f"{'flavour':10s} {'step [s]':>9s} {'baseline rtf':>13s} {'changed rtf':>12s} {'changed/baseline speed':>23s}")
    for r in rows:
        print(f"{r['flavour']:10s} {r['step_s']:9.0e} {r['baseline_rtf']:13.3f} {r['changed_rtf']:12.3f} "
              f"{r['speed_ratio']:23.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
