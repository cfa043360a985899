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
