"""What an axial preload does to the paper's study: ``python -m harness preload``.

The paper's three cases (9, 10 and 11 balls, 6 N, 2 um of clearance) as response curves over
4000-7000 rpm, each a continuation up and down (harness/methods/continuation.py, from the result
cache where it holds a branch): once with the paper's radial contact (contact_model 0) and once with
the contact in three dimensions under a wave-spring preload (contact_model 1, ``axial_preload``).
Beside them, from the quasi-static calculator (rotorbearing/bearing/quasi_static.py), the preload
above which every ball stays in contact under the radial load: past it no ball leaves and re-enters
the load zone, which is what makes the paper's response jump. Writes preload_report.json and
preload_response.png.
"""
from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from harness.errors import UserError
from harness.files import atomic_write
from harness.methods.continuation import BranchSettings, branch_jumps, cached_branch, continuation_values

COMMAND = "preload"
BALLS = (9, 10, 11)
#: the paper's running speed, and the response curves' span and step around it [rpm]
SPEED_RPM, SPAN_RPM, STEP_RPM = 5500.0, 1500.0, 25.0
#: a preload below the one that keeps every ball loaded (about 1.5 N here), and a wave spring's usual one [N]
DEFAULT_PRELOADS = (1.0, 50.0)


def closing_preload(n_balls: int, sets: dict | None = None) -> float:
    """The axial force [N] above which every ball carries load under the radial load (the tilt held, the
    rotor still), at the worst cage angle: the quasi-static calculator's, by bisection."""
    import rotorbearing as rb
    from rotorbearing.bearing import quasi_static as qs
    p = rb.RotorBearingParameters(**{**(sets or {}), "n_balls": n_balls, "contact_model": 1})
    g = qs.BearingGeometry.of(p)

    def least_deflection(axial, cage):
        state = qs.equilibrium(g, (p.radial_load, 0.0, axial, 0.0, 0.0), cage, free=(True, True, True, False, False))
        return float(np.min(state.deflections))

    if p.radial_clearance <= 0.0 and least_deflection(0.0, 0.0) > 0.0:
        return 0.0
    # ball 1 on the load line, or the load line between two balls: the two extremes of the orbit
    highest = 1e3 * max(p.radial_load, 1.0)
    return max(brentq(least_deflection, 0.0, highest, args=(cage,), xtol=1e-9) for cage in (0.0, math.pi / n_balls))


def _label(preload: float) -> str:
    return f"{preload:g} N"


def _branch_task(args):
    values, base, direction, settings = args
    variant = _label(base["axial_preload"]) if "axial_preload" in base else "radial"
    return base["n_balls"], variant, direction, cached_branch("speed_rpm", values, base, direction, settings)


def run_preload(out, preloads=DEFAULT_PRELOADS, balls=BALLS, span_rpm: float = SPAN_RPM,
                step_rpm: float = STEP_RPM, workers: int | None = None, progress: bool = True) -> dict:
    """The report (also in ``out``/preload_report.json) and the figure preload_response.png, for each
    axial preload [N] of ``preloads``."""
    for preload in preloads:
        if not (isinstance(preload, (int, float)) and math.isfinite(preload) and 0.0 < preload <= 1e5):
            raise UserError(f"preload = {preload!r} is not allowed: must be a finite number in (0, 1e5] [N]")
    if not (math.isfinite(step_rpm) and 0.0 < step_rpm <= span_rpm < SPEED_RPM):
        raise UserError(f"step_rpm = {step_rpm!r}, span_rpm = {span_rpm!r} are not allowed: must be "
                        f"0 < step_rpm <= span_rpm < {SPEED_RPM:g} [rpm]")
    settings = BranchSettings()
    values = continuation_values(SPEED_RPM, span_rpm, step_rpm)
    variants = {"radial": {}, **{_label(p): {"contact_model": 1, "axial_preload": float(p)} for p in preloads}}
    from harness.methods.sweep_store import point_parameters
    for n in balls:                 # bad input fails before the cluster starts
        for sets in variants.values():
            point_parameters({**sets, "n_balls": n})
    tasks = [(values, {**sets, "n_balls": n}, d, settings) for n in balls for sets in variants.values()
             for d in ("up", "down")]
    from harness.methods.cluster import Cluster
    from harness.progress import Progress
    bar = Progress(len(tasks), enabled=progress, label="branches")
    branches = {}
    with Cluster(workers, None) as client:
        from dask.distributed import as_completed
        for done, future in enumerate(as_completed(client.map(_branch_task, tasks, pure=False)), start=1):
            n, variant, direction, rows = future.result()
            branches[(n, variant, direction)] = rows
            bar.update(done)
    bar.close()
    cases = {}
    for n in balls:
        case = cases[str(n)] = {"closing_preload_n": closing_preload(n), "preloads": {}}
        for variant in variants:
            pair = {d: branches[(n, variant, d)] for d in ("up", "down")}
            found = branch_jumps(pair, SPEED_RPM, span_rpm, step_rpm)
            at = next(r for r in pair["up"] if r[0] == SPEED_RPM)
            (case if variant == "radial" else case["preloads"])[variant] = {
                "jumps": len(found["jumps"]), "coexisting_at_5500_rpm": found["coexisting"],
                "jump_speeds_rpm": sorted({j.at for j in found["jumps"]}),
                "p2p_x_at_5500_rpm_m": at[2], "p2p_y_at_5500_rpm_m": at[3],
                "largest_p2p_y_m": max(r[3] for d in pair.values() for r in d)}
    report = {"preloads_n": [float(p) for p in preloads], "speeds_rpm": [values[0], values[-1], step_rpm],
              "cases": cases}
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    from harness.analysis.figures import close, save_figure
    fig = preload_figure(balls, branches, list(variants), cases)
    save_figure(fig, out / "preload_response.png")
    close(fig)
    atomic_write(out / "preload_report.json", lambda f: f.write(json.dumps(report, indent=1).encode()))
    return report


def preload_figure(balls, branches, variants, cases):
    """Peak-to-peak of y against the speed, up and down, radial contact and each preload, one panel per
    ball count (log scale: the preload takes the response down by orders of magnitude)."""
    from harness.analysis.figures import UM, plt
    fig, axes = plt.subplots(len(balls), 1, figsize=(9, 2.9 * len(balls)), constrained_layout=True, squeeze=False)
    for ax, n in zip(axes[:, 0], balls):
        labels = {v: "radial contact, no preload" if v == "radial" else f"3D contact, {v} preload" for v in variants}
        for k, variant in enumerate(variants):
            colour, label = ("C3", labels[variant]) if variant == "radial" else (f"C{k - 1}", labels[variant])
            for direction, style in (("up", "-"), ("down", "--")):
                rows = branches[(n, variant, direction)]
                ax.semilogy([r[0] for r in rows], [max(r[3], 1e-22) * UM for r in rows], style, color=colour, lw=1.0,
                            label=f"{label}, {direction}-sweep")
        case = cases[str(n)]
        jumps = ", ".join(f"{v['jumps']} at {k}" for k, v in case["preloads"].items())
        ax.set_title(f"{n} balls: jumps {case['radial']['jumps']} without a preload, {jumps}; every ball stays "
                     f"loaded above {case['closing_preload_n']:.2f} N", fontsize=9, loc="left")
        ax.set_ylabel("peak-to-peak y [µm]")
        ax.axvline(SPEED_RPM, color="0.6", lw=0.6)
    axes[-1, 0].set_xlabel("speed [rpm]")
    axes[0, 0].legend(fontsize=7, loc="lower right")
    return fig


# -- the command line: ``python -m harness preload`` --------------------------------------------

def add_parser(commands) -> argparse.ArgumentParser:
    """The sub-command's parser, its options the study's keyword arguments."""
    sub = commands.add_parser(COMMAND, help="the paper's three cases with and without an axial preload: response "
                                            "curves, jumps, the preload that keeps every ball loaded")
    sub.add_argument("--preload", dest="preload", default=",".join(f"{p:g}" for p in DEFAULT_PRELOADS),
                     metavar="N[,N...]", help="the wave spring's axial preloads [N] (default "
                                              f"{','.join(f'{p:g}' for p in DEFAULT_PRELOADS)})")
    sub.add_argument("--n-balls", dest="n_balls", default="9,10,11", help="ball counts (default 9,10,11)")
    sub.add_argument("--span-rpm", dest="span_rpm", type=float, default=SPAN_RPM,
                     help=f"the response curves reach this far either side of {SPEED_RPM:g} rpm (default {SPAN_RPM:g})")
    sub.add_argument("--step-rpm", dest="step_rpm", type=float, default=STEP_RPM,
                     help=f"their speed step [rpm] (default {STEP_RPM:g})")
    sub.add_argument("--out", dest="out", type=Path, default=Path("out/preload"), help="output folder")
    sub.add_argument("--workers", dest="workers", type=int, default=None, help="local cluster processes")
    sub.add_argument("--quiet", dest="quiet", action="store_true", help="no progress display")
    sub.set_defaults(run=run)
    return sub


def run(args) -> int:
    try:
        balls = tuple(int(b) for b in args.n_balls.split(","))
    except ValueError:
        raise UserError(f"--n-balls {args.n_balls!r}: expected whole numbers separated by commas") from None
    try:
        preloads = tuple(float(p) for p in args.preload.split(","))
    except ValueError:
        raise UserError(f"--preload {args.preload!r}: expected numbers [N] separated by commas") from None
    started = time.perf_counter()
    report = run_preload(args.out, preloads, balls, args.span_rpm, args.step_rpm, args.workers,
                         progress=not args.quiet)
    for n, case in report["cases"].items():
        with_preload = "; ".join(f"{k}: {v['jumps']} jumps, {v['p2p_y_at_5500_rpm_m'] * 1e9:.3g} nm"
                                 for k, v in case["preloads"].items())
        print(f"{n} balls: no preload: {case['radial']['jumps']} jumps, p2p y at 5500 rpm "
              f"{case['radial']['p2p_y_at_5500_rpm_m'] * 1e9:.3g} nm; {with_preload}; every ball stays loaded above "
              f"{case['closing_preload_n']:.3g} N")
    print(f"wrote {args.out}/preload_report.json, preload_response.png ({time.perf_counter() - started:.1f} s)")
    return 0
