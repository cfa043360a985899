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

from rotorbearing.errors import ParameterError

from harness.errors import FMUCallError, HarnessError, UserError
from harness.methods.cli_options import ENGINE_HELP, NATIVE_HELP, one_line_error
from harness.studies import (analyze, bearing, bifurcation, dataset, drive_cycle, faults, paper, preload, robustness,
                             runup, stiffness, sweep, two_bearing, verify_fmu)

#: the studies in the order ``--help`` lists them; each owns its sub-parser (add_parser) and its run
STUDIES = (paper, analyze, sweep, bifurcation, robustness, two_bearing, runup, drive_cycle, stiffness, bearing, faults,
           dataset, preload, verify_fmu)


def _simulate(args) -> int:
    from harness.engine.run import simulate
    from harness.engine.master import parse_assignment
    parameters = dict(parse_assignment(text) for text in args.set)
    outputs = [o for text in args.outputs for o in text.split(",") if o] if args.outputs else None
    result = simulate(args.system, stop_time=args.stop_time, step=args.step, parameters=parameters,
                      outputs=outputs, algorithm=args.algorithm, out=args.out, native=args.native,
                      engine=args.engine, progress=args.progress if args.progress is not None else sys.stderr.isatty(),
                      model=args.model, output_interval=args.output_interval)
    print(f"wrote {args.out / 'result.csv'} and {args.out / 'result.npz'}: {len(result)} rows, "
          f"{len(result.dtype.names) - 1} columns, t = {result['time'][0]:g} .. {result['time'][-1]:g} s")
    return 0


def _bench(args) -> int:
    from harness.bench import run_bench
    figures = run_bench(args.json, quick=args.quick, progress=not args.quiet)
    for key, value in figures.items():
        if key not in ("machine", "quick"):
            print(f"{key:36s} {value:.4g}" if isinstance(value, float) else f"{key:36s} {value}")
    if args.json:
        print(f"wrote {args.json}")
    return 0


#: the console command pip installs beside ``python -m harness`` ([project.scripts] in pyproject.toml)
CONSOLE_COMMAND = "ecompressor-rotorbearing"


def build_parser(prog: str = "python -m harness") -> argparse.ArgumentParser:
    """The command line: simulate, each study's own sub-parser, bench."""
    from harness.engine.builtin_system import BY_MODEL
    from harness.engine.run import ENGINES
    from harness.engine.master import ALGORITHMS
    from harness.engine.system import DEFAULT_STEP
    parser = argparse.ArgumentParser(prog=prog,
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
    sim.add_argument("--output-interval", dest="output_interval", type=float, default=None, metavar="SECONDS",
                     help="one row per interval of this length (a whole number of steps), the rotors' interval "
                          "outputs over it: what the system FMU shows a host that steps it at this interval "
                          "(default: every step)")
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
    sim.add_argument("--native", dest="native", action="store_true", help=NATIVE_HELP)
    sim.add_argument("--engine", dest="engine", choices=ENGINES, default="harness", help=ENGINE_HELP)
    sim.add_argument("--model", dest="model", choices=BY_MODEL, default=None,
                     help="the built-in system by its rotor model: rotor-bearing (dist/EVCompressor.ssp, the "
                          "default) or two-bearing (dist/EVCompressor2B.ssp: TwoBearingRotor, the rigid rotor on "
                          "two bearings); with --native the same on the native FMUs")
    sim.set_defaults(run=_simulate)
    sim.error = one_line_error("simulate")

    for study in STUDIES:
        study.add_parser(commands)

    bench = commands.add_parser("bench", help="benchmarks: medians, each against a baseline of the same run")
    bench.add_argument("--json", dest="json", type=Path, default=None, help="write the figures to this file")
    bench.add_argument("--quick", dest="quick", action="store_true", help="shorter runs (under a minute)")
    bench.add_argument("--quiet", dest="quiet", action="store_true", help="no progress lines")
    bench.set_defaults(run=_bench)
    return parser


def main(argv=None, prog: str = "python -m harness") -> int:
    parser = build_parser(prog)
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING,
                        format="%(message)s", stream=sys.stderr)
    try:
        return args.run(args)
    except (UserError, ParameterError) as error:
        print(f"harness {args.command}: error: {error}", file=sys.stderr)
        return 2
    except (FMUCallError, HarnessError) as error:
        print(f"harness {args.command}: failed: {error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"harness {args.command}: interrupted", file=sys.stderr)
        return 130


def console_main() -> int:
    """The console command's entry point: ``main`` with the command's own name in its usage."""
    return main(prog=CONSOLE_COMMAND)
