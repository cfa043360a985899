"""``python -m harness COMMAND ...``: the command line of the harness.

Each sub-command's options are its function's keyword arguments; a user
mistake ends with a one-line message and exit status 2, a failed run with
exit status 1, never with a traceback.
"""
from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path

from .errors import FMUCallError, HarnessError, UserError


def _simulate(args) -> int:
    from . import simulate
    from .master import parse_assignment
    parameters = dict(parse_assignment(text) for text in args.set)
    outputs = [o for text in args.outputs for o in text.split(",") if o] if args.outputs else None
    result = simulate(args.system, stop_time=args.stop_time, step=args.step, parameters=parameters,
                      outputs=outputs, algorithm=args.algorithm, out=args.out,
                      progress=args.progress if args.progress is not None else sys.stderr.isatty())
    print(f"wrote {args.out / 'result.csv'} and {args.out / 'result.npz'}: {len(result)} rows, "
          f"{len(result.dtype.names) - 1} columns, t = {result['time'][0]:g} .. {result['time'][-1]:g} s")
    return 0


def _paper(args) -> int:
    from .paper import CASES, run_paper_study
    doc = run_paper_study(args.out, unbalance=args.unbalance, stop_time=args.stop_time,
                          transient=args.transient, step=args.step, progress=not args.quiet)
    print(f"{'balls':>5} {'f_vc [Hz]':>10} {'mean x [µm]':>12} {'p2p x [µm]':>11} {'p2p y [µm]':>11} "
          f"{'amp f_vc x':>11} {'amp f_vc y':>11}  motion (revolution / ball passage)")
    for n in CASES:
        c = doc[str(n)]
        print(f"{n:>5} {c['f_vc_hz']:>10.2f} {c['mean_x_um']:>12.4f} {c['p2p_x_um']:>11.4f} {c['p2p_y_um']:>11.4f} "
              f"{c['amp_fvc_x_um']:>11.4f} {c['amp_fvc_y_um']:>11.4f}  {c['motion_class']} / "
              f"{c['motion_class_ball_passage']}")
    print(f"wrote {args.out}/paper_report.json, paper_report.md, fig_n9.png, fig_n10.png, fig_n11.png "
          f"({doc['study']['wall_time_s']:.1f} s)")
    return 0


def _analyze(args) -> int:
    from .analyze import analyze_file
    report = analyze_file(args.result, args.out, n_balls=args.n_balls, speed_rpm=args.speed_rpm,
                          transient=args.transient)
    print(f"f_vc {report['f_vc_hz']:.2f} Hz, mean x {report['mean_x_um']:.4f} µm, p2p x {report['p2p_x_um']:.4f} µm, "
          f"motion {report['motion_class']} / {report['motion_class_ball_passage']}; "
          f"wrote {args.out}/analysis_report.json and analysis.png")
    return 0


def build_parser() -> argparse.ArgumentParser:
    from .master import ALGORITHMS
    from .system import DEFAULT_STEP
    parser = argparse.ArgumentParser(prog="python -m harness",
                                     description="Co-simulation and studies of the EV e-compressor rotor-bearing FMUs.")
    parser.add_argument("-v", "--verbose", action="store_true", help="show the FMUs' informational messages")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    sim = commands.add_parser("simulate", help="co-simulate a system (default: the built-in EV-compressor system)")
    sim.add_argument("system", nargs="?", type=Path, default=None, metavar="SYSTEM.ssp",
                     help="an .ssp or .ssd file (default: dist/EVCompressor.ssp, built when missing)")
    sim.add_argument("--stop-time", dest="stop_time", type=float, default=None,
                     help="end of the run [s] (default: the system's DefaultExperiment, else 0.5)")
    sim.add_argument("--step", dest="step", type=float, default=DEFAULT_STEP,
                     help=f"communication step [s] (default {DEFAULT_STEP:g})")
    sim.add_argument("--set", dest="set", action="append", default=[], metavar="Component.variable=VALUE",
                     help="override a parameter or input start value (repeatable)")
    sim.add_argument("--outputs", dest="outputs", action="append", default=None, metavar="C.v[,C.v...]",
                     help="columns to record (default: every output)")
    sim.add_argument("--algorithm", dest="algorithm", choices=ALGORITHMS, default="jacobi",
                     help="coupling algorithm (default: jacobi)")
    sim.add_argument("--out", dest="out", type=Path, default=Path("out"),
                     help="folder for result.csv and result.npz (default: out/)")
    sim.add_argument("--progress", dest="progress", action=argparse.BooleanOptionalAction, default=None,
                     help="show a progress bar (default: when stderr is a terminal)")
    sim.set_defaults(run=_simulate)

    from .paper import STOP_TIME, TRANSIENT
    paper = commands.add_parser("paper", help="the paper's study: 9, 10, 11 balls at 5500 rpm, report and figures")
    paper.add_argument("--out", dest="out", type=Path, default=Path("out/paper"), help="output folder (default out/paper)")
    paper.add_argument("--unbalance", dest="unbalance", type=float, default=0.0,
                       help="rotor unbalance [kg.m] (default 0: a balanced rotor)")
    paper.add_argument("--stop-time", dest="stop_time", type=float, default=STOP_TIME,
                       help=f"length of each run [s] (default {STOP_TIME:g})")
    paper.add_argument("--transient", dest="transient", type=float, default=TRANSIENT,
                       help=f"start transient left out of the analysis [s] (default {TRANSIENT:g})")
    paper.add_argument("--step", dest="step", type=float, default=DEFAULT_STEP,
                       help=f"communication step [s] (default {DEFAULT_STEP:g})")
    paper.add_argument("--quiet", dest="quiet", action="store_true", help="no progress display")
    paper.set_defaults(run=_paper)

    analyze = commands.add_parser("analyze", help="spectra, Poincaré maps and motion class of a result file")
    analyze.add_argument("result", type=Path, metavar="RESULT.csv",
                         help="a CSV (time first) or result.npz with x and y columns (names x or Component.x)")
    analyze.add_argument("--out", dest="out", type=Path, default=Path("out/analysis"), help="output folder")
    analyze.add_argument("--n-balls", dest="n_balls", type=int, default=11, help="number of balls (default 11)")
    analyze.add_argument("--speed-rpm", dest="speed_rpm", type=float, default=None,
                         help="constant speed, when the file has no rotor_angle column [rpm]")
    analyze.add_argument("--transient", dest="transient", type=float, default=TRANSIENT,
                         help=f"start transient left out [s] (default {TRANSIENT:g})")
    analyze.set_defaults(run=_analyze)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING,
                        format="%(message)s", stream=sys.stderr)
    try:
        return args.run(args)
    except UserError as error:
        print(f"harness {args.command}: error: {error}", file=sys.stderr)
        return 2
    except (FMUCallError, HarnessError) as error:
        print(f"harness {args.command}: failed: {error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"harness {args.command}: interrupted", file=sys.stderr)
        return 130
