"""``python -m harness COMMAND ...``: the command line of the harness.

Each sub-command's options are its function's keyword arguments; a user
mistake ends with a one-line message and exit status 2, a failed run with
exit status 1, never with a traceback.
"""
from __future__ import annotations

import argparse
import logging
import math
import sys
from pathlib import Path

from rotorbearing.errors import ParameterError

from harness.errors import FMUCallError, HarnessError, UserError


NATIVE_HELP = "run the built-in system on the native (C) FMUs, dist/native/EVCompressor.ssp"
ENGINE_HELP = ("what runs the co-simulation: the harness's master, or libcosim (C++, through libcosimpy; "
               "it passes a feedthrough output on a step later) (default: harness)")


def _simulate(args) -> int:
    from harness.engine.run import simulate
    from harness.engine.master import parse_assignment
    parameters = dict(parse_assignment(text) for text in args.set)
    outputs = [o for text in args.outputs for o in text.split(",") if o] if args.outputs else None
    result = simulate(args.system, stop_time=args.stop_time, step=args.step, parameters=parameters,
                      outputs=outputs, algorithm=args.algorithm, out=args.out, native=args.native,
                      engine=args.engine, progress=args.progress if args.progress is not None else sys.stderr.isatty(),
                      model=args.model)
    print(f"wrote {args.out / 'result.csv'} and {args.out / 'result.npz'}: {len(result)} rows, "
          f"{len(result.dtype.names) - 1} columns, t = {result['time'][0]:g} .. {result['time'][-1]:g} s")
    return 0


def _paper(args) -> int:
    from harness.methods.paper_cases import CASES
    from harness.studies.paper import run_paper_study
    doc = run_paper_study(args.out, unbalance=args.unbalance, stop_time=args.stop_time,
                          transient=args.transient, step=args.step, progress=not args.quiet, native=args.native,
                          workers=args.workers)
    print(f"{'balls':>5} {'f_vc [Hz]':>10} {'mean x [µm]':>12} {'p2p x [µm]':>11} {'p2p y [µm]':>11} "
          f"{'amp f_vc x':>11} {'amp f_vc y':>11}  motion (revolution / ball passage)")
    for n in CASES:
        c = doc[str(n)]
        print(f"{n:>5} {c['f_vc_hz']:>10.2f} {c['mean_x_um']:>12.4f} {c['p2p_x_um']:>11.4f} {c['p2p_y_um']:>11.4f} "
              f"{c['amp_fvc_x_um']:>11.4f} {c['amp_fvc_y_um']:>11.4f}  {c['motion_class']} / "
              f"{c['motion_class_ball_passage']}")
    jumps = [(n, doc[str(n)]["nearest_jump"]) for n in CASES if "nearest_jump" in doc[str(n)]]
    if jumps:
        print("nearest jump of the response curve: " + "; ".join(f"{n} balls {_jump_words(j)}" for n, j in jumps))
    print(f"wrote {args.out}/paper_report.json, paper_report.md, fig_n9.png, fig_n10.png, fig_n11.png "
          f"({doc['study']['wall_time_s']:.1f} s)")
    return 0


def _jump_words(jump: dict) -> str:
    if jump["distance_rpm"] is None:
        lo, hi = jump["searched_rpm"]
        return f"none in {lo:g}-{hi:g} rpm"
    coexist = ", two responses at this speed" if jump["coexisting_responses"] else ""
    return f"{jump['distance_rpm']:g} rpm away ({jump['direction']}-sweep{coexist})"


def _analyze(args) -> int:
    from harness.studies.analyze import analyze_file
    report = analyze_file(args.result, args.out, n_balls=args.n_balls, speed_rpm=args.speed_rpm,
                          transient=args.transient)
    line = lambda r: (f"f_vc {r['f_vc_hz']:.2f} Hz, mean x {r['mean_x_um']:.4f} µm, p2p x {r['p2p_x_um']:.4f} µm, "
                      f"motion {r['motion_class']} / {r['motion_class_ball_passage']}")
    if "stations" not in report:
        print(f"{line(report)}; wrote {args.out}/analysis_report.json and analysis.png")
        return 0
    for station, r in report["stations"].items():
        print(f"{station}: {line(r)}")
    print(f"wrote {args.out}/analysis_report.json and a figure a station, {args.out}/analysis_*.png")
    return 0


def _sweep(args) -> int:
    import time

    from harness.methods.sweep_store import parse_set, parse_vary
    from harness.studies.sweep import SweepSettings, run_sweep
    if not args.vary:
        raise UserError("give at least one --vary NAME=START:STOP:COUNT")
    varies = [parse_vary(v, args.model) for v in args.vary]
    sets = dict(parse_set(s, args.model) for s in args.set)
    settings = SweepSettings(transient=args.transient, window=args.window, revolutions=args.revolutions,
                             lyapunov=args.lyapunov, via_fmu=args.via_fmu)
    started = time.perf_counter()
    counts = run_sweep(varies, sets, args.out, workers=args.workers, scheduler=args.scheduler,
                       settings=settings, progress=not args.quiet, model=args.model)
    wall = time.perf_counter() - started
    print(f"{counts['points']} points: {counts['computed']} computed, {counts['skipped']} already in "
          f"{args.out / 'sweep.csv'}, {counts['failed']} failed ({wall:.1f} s)")
    return 1 if counts["failed"] else 0


def _bifurcation(args) -> int:
    import time

    from harness.methods.continuation import BranchSettings
    from harness.studies.bifurcation import run_bifurcation
    from harness.methods.sweep_store import parse_set
    try:
        balls = [int(b) for b in args.n_balls.split(",")]
    except ValueError:
        raise UserError(f"--n-balls {args.n_balls!r}: expected whole numbers separated by commas") from None
    sets = dict(parse_set(s) for s in args.set)
    started = time.perf_counter()
    info = run_bifurcation(args.vary, balls, sets, args.out, workers=args.workers, scheduler=args.scheduler,
                           settings=BranchSettings(settle=args.settle, revolutions=args.revolutions,
                                                   section=args.section),
                           progress=not args.quiet)
    print(f"{info['branches']} branches x {info['values']} values of {info['parameter']}: wrote "
          f"{args.out}/bifurcation.csv, response.csv, bifurcation.png ({time.perf_counter() - started:.1f} s)")
    return 0


def _drive_cycle(args) -> int:
    from harness.studies.drive_cycle import read_profile, run_drive_cycle
    profile = read_profile(args.profile) if args.profile is not None else None
    s = run_drive_cycle(args.out, profile=profile, step=args.step, balance_grade=args.balance_grade,
                        n_balls=args.n_balls, progress=not args.quiet, native=args.native,
                        viscosity_40=args.viscosity_40, viscosity_100=args.viscosity_100, engine=args.engine)
    print(f"drive cycle of {s['duration_s']:g} s: friction energy {s['energy_loss_j']:.1f} J (mean "
          f"{s['mean_power_loss_w']:.2f} W), vibration up to {s['max_displacement_rms_um']:.3f} µm rms, contact "
          f"pressure up to {s['max_contact_pressure_mpa']:.0f} MPa, L10 {s['l10_life_h']:.3g} h, L10m "
          f"{s['l10m_life_h']:.3g} h; least lambda {s['min_lambda']:.2f}, least operating clearance "
          f"{s['min_operating_clearance_um']:.2f} µm, {s['time_below_minimum_load_s']:g} s below the minimum load; "
          f"{s['real_time_factor']:.0f}x real time")
    print(f"wrote {args.out}/drive_cycle.csv, drive_cycle.json, drive_cycle.png")
    return 0


def _robustness(args) -> int:
    from harness.studies.robustness import CASES, RobustnessSettings, fixed_inputs, run_robustness
    inputs = fixed_inputs([n for text in args.fix for n in text.split(",") if n], args.speed_rpm) \
        if args.fix else None
    doc = run_robustness(args.out, samples=args.samples, speed_rpm=args.speed_rpm, workers=args.workers,
                         scheduler=args.scheduler, inputs=inputs, seed=args.seed,
                         settings=RobustnessSettings(stop_time=args.stop_time, transient=args.transient),
                         progress=not args.quiet)
    study = doc["study"]
    for claim in doc["claims"]:
        lo, hi = claim["interval_95"]
        decided = ", ".join(claim["deciding_inputs"][:3]) or (
            "no single input" if study["inputs_varied"] else "nothing (no input varies)")
        print(f"P = {claim['probability']:.2f} ({lo:.2f}-{hi:.2f}): {claim['claim']}; decided by {decided}")
    print(f"{study['evaluations']} runs ({len(CASES)} cases x {study['input_sets']} input sets + the paper's), "
          f"{study['computed_now']} computed now, {study['failed']} failed ({study['wall_time_s']:.1f} s): wrote "
          f"{args.out}/robustness.json, robustness.md, robustness.png")
    return 1 if study["failed"] else 0


def _runup(args) -> int:
    from harness.studies.runup import run_runup
    info = run_runup(args.out, start_rpm=args.start_rpm, end_rpm=args.end_rpm, duration=args.duration,
                     n_balls=args.n_balls, unbalance=args.unbalance, step=args.step, window=args.window,
                     progress=not args.quiet, native=args.native)
    print(f"run-up {info['speed_rpm'][0]:.0f} -> {info['speed_rpm'][1]:.0f} rpm, {info['segments']} spectra: wrote "
          f"{args.out}/runup.png, runup.npz, result.csv, result.npz")
    return 0


def _two_bearing(args) -> int:
    from harness.studies.two_bearing import run_two_bearing_study
    doc = run_two_bearing_study(args.out, speed_rpm=args.speed_rpm, n_balls=args.n_balls, grade=args.grade,
                                plane_phase=args.plane_phase, load_position=args.load_position,
                                radial_load=args.radial_load, stop_time=args.stop_time, transient=args.transient,
                                step=args.step, max_rpm=args.max_rpm, progress=not args.quiet)
    print(f"{'bearing':>9} {'lever [N]':>9} {'mean [N]':>9} {'p2p Fx [N]':>10} {'p2p Fy [N]':>10} {'1x [N]':>7} "
          f"{'f_vc [N]':>8} {'2 f_vc [N]':>10} {'p2p x [µm]':>10} {'p2p y [µm]':>10} {'L10 [h]':>9}")
    for name, b in doc["bearings"].items():
        lines = b["lines"]["force_x"]
        print(f"{name:>9} {b['lever_rule_load_n'][0]:>9.4f} {b['mean_force_n'][0]:>9.4f} {b['p2p_force_x_n']:>10.3f} "
              f"{b['p2p_force_y_n']:>10.3f} {lines['1x_n']:>7.3f} {lines['f_vc_n']:>8.3f} {lines['2_f_vc_n']:>10.3f} "
              f"{b['p2p_x_um']:>10.4f} {b['p2p_y_um']:>10.4f} {b['l10_h']:>9.3g}")
    modes = doc["linear"]["modes_at_speed"]
    print(f"natural frequencies at {args.speed_rpm:g} rpm: " + ", ".join(
        f"{m['label']} {m['frequency_hz']:.1f} Hz" for m in modes))
    crossings = doc["linear"]["crossings"]
    print("crossings: " + ("; ".join(f"{c['line']} meets {c['mode']} at {c['speed_rpm']:.0f} rpm ({c['frequency_hz']:.1f} "
                                     f"Hz)" for c in crossings) if crossings else "none"))
    print(f"wrote {args.out}/two_bearing_report.json, two_bearing_report.md, two_bearing_campbell.png, "
          f"two_bearing.png ({doc['study']['wall_time_s']:.1f} s)")
    return 0


def _stiffness(args) -> int:
    from rotorbearing.bearing.hertz import bearing_stiffness, stribeck_ratio
    exact = bearing_stiffness(args.ball_diameter, args.pitch_diameter, args.conformity_inner, args.conformity_outer,
                              args.modulus, args.poisson, exact=True)
    approx = bearing_stiffness(args.ball_diameter, args.pitch_diameter, args.conformity_inner,
                               args.conformity_outer, args.modulus, args.poisson, exact=False)
    print(f"contact stiffness K [N/m^1.5]: exact {exact.total:.4g} (inner {exact.inner:.4g}, outer {exact.outer:.4g}); "
          f"Hamrock-Brewe {approx.total:.4g}; the paper's 7.055e+09")
    print(f"ellipticity a/b: inner {exact.ellipticity_inner:.3f}, outer {exact.ellipticity_outer:.3f}; "
          f"Stribeck Z*Q_max/F_r for {args.n_balls} balls, zero clearance: {stribeck_ratio(args.n_balls):.3f}")
    return 0


def _faults(args) -> int:
    from harness.studies.faults import run_faults_study
    doc = run_faults_study(args.out, speed_rpm=args.speed_rpm, n_balls=args.n_balls, noise=args.noise,
                           progress=not args.quiet)
    print(f"{'case':16s} {'band [kHz]':>12s}  signature")
    for name, case in doc["cases"].items():
        sig = case["signature"]
        said = ("none above the noise floor" if sig["ok"] else "lines: " + ", ".join(sig["shown"])) \
            if name == "none" else (", ".join(sig["shown"]) or "-") + (" (all expected)" if sig["ok"] else "")
        print(f"{name:16s} {case['band_hz'][0] / 1e3:5.1f}-{case['band_hz'][1] / 1e3:5.1f}  {said}")
    print(f"wrote {args.out}/faults_report.json, faults_report.md, faults.png ({doc['study']['wall_time_s']:.1f} s)")
    return 0


def _dataset(args) -> int:
    import time

    from harness.studies.dataset import DatasetSettings, run_dataset
    from harness.methods.sweep_store import parse_set, parse_vary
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


def _bench(args) -> int:
    from harness.bench import run_bench
    figures = run_bench(args.json, quick=args.quick, progress=not args.quiet)
    for key, value in figures.items():
        if key not in ("machine", "quick"):
            print(f"{key:36s} {value:.4g}" if isinstance(value, float) else f"{key:36s} {value}")
    if args.json:
        print(f"wrote {args.json}")
    return 0


def _integer(text: str) -> int:
    """An argparse type: a whole number (argparse puts the option's name before the message)."""
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: must be a whole number") from None


def _number(text: str) -> float:
    """An argparse type: a finite number."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: must be a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: must be a finite number")
    return value


def _one_line_error(command: str):
    """A sub-command parser's error: one line and exit status 2, no usage text."""
    def error(message):
        print(f"harness {command}: error: {message.removeprefix('argument ').replace(': ', ' ', 1)}",
              file=sys.stderr)
        raise SystemExit(2)
    return error


#: the console command pip installs beside ``python -m harness`` ([project.scripts] in pyproject.toml)
CONSOLE_COMMAND = "ecompressor-rotorbearing"


def build_parser(prog: str = "python -m harness") -> argparse.ArgumentParser:
    from harness.engine.builtin_system import BY_MODEL
    from harness.methods.sweep_models import MODELS as SWEEP_MODELS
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
    sim.error = _one_line_error("simulate")

    from harness.methods.paper_cases import SPEED_RPM, STOP_TIME, TRANSIENT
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
    paper.add_argument("--native", dest="native", action="store_true", help=NATIVE_HELP)
    paper.add_argument("--workers", dest="workers", type=_integer, default=None,
                       help="processes for the cases and continuations (default: one per core; 1: in this process)")
    paper.set_defaults(run=_paper)

    analyze = commands.add_parser("analyze", help="spectra, Poincaré maps and motion class of a result file")
    analyze.add_argument("result", type=Path, metavar="RESULT.csv",
                         help="a CSV (time first) or result.npz with x and y columns (names x or Component.x; "
                              "each bearing station of a TwoBearingRotor, Component.bearing_a.x, ..., on its own)")
    analyze.add_argument("--out", dest="out", type=Path, default=Path("out/analysis"), help="output folder")
    analyze.add_argument("--n-balls", dest="n_balls", type=int, default=11, help="number of balls (default 11)")
    analyze.add_argument("--speed-rpm", dest="speed_rpm", type=float, default=None,
                         help="constant speed, when the file has no rotor_angle column [rpm]")
    analyze.add_argument("--transient", dest="transient", type=float, default=TRANSIENT,
                         help=f"start transient left out [s] (default {TRANSIENT:g})")
    analyze.set_defaults(run=_analyze)
    analyze.error = _one_line_error("analyze")

    sweep = commands.add_parser("sweep", help="a parameter sweep on Dask (a local cluster or --scheduler)")
    sweep.add_argument("--vary", dest="vary", action="append", default=[], metavar="NAME=START:STOP:COUNT",
                       help="a parameter to vary (repeat for a grid); speed as speed_rpm")
    sweep.add_argument("--set", dest="set", action="append", default=[], metavar="NAME=VALUE",
                       help="a parameter held fixed (contact_stiffness=geometry: from Hertz theory)")
    sweep.add_argument("--out", dest="out", type=Path, default=Path("out/sweep"), help="output folder")
    sweep.add_argument("--workers", dest="workers", type=int, default=None,
                       help="processes of the local cluster (default: the machine's cores)")
    sweep.add_argument("--scheduler", dest="scheduler", default=None, metavar="ADDRESS",
                       help="run on an existing Dask scheduler, e.g. tcp://host:8786")
    sweep.add_argument("--via-fmu", dest="via_fmu", action="store_true",
                       help="run each point through the model's FMU (RotorBearing, TwoBearingRotor) instead of the "
                            "kernel")
    sweep.add_argument("--transient", dest="transient", type=float, default=1.0, help="transient left out [s]")
    sweep.add_argument("--window", dest="window", type=float, default=1.0, help="analysed window [s] (at least)")
    sweep.add_argument("--revolutions", dest="revolutions", type=int, default=120,
                       help="least revolutions in the analysed window (default 120)")
    sweep.add_argument("--lyapunov", dest="lyapunov", action=argparse.BooleanOptionalAction, default=True,
                       help="compute the largest Lyapunov exponent (default on)")
    sweep.add_argument("--quiet", dest="quiet", action="store_true", help="no progress display")
    sweep.add_argument("--model", dest="model", choices=SWEEP_MODELS, default="rotor-bearing",
                       help="the model swept: rotor-bearing (the rotor on one bearing, the default) or two-bearing "
                            "(the rigid rotor on two bearings: parameters by flat name, bearing_a.radial_clearance, "
                            "...; each bearing's figures under its prefix)")
    sweep.set_defaults(run=_sweep)
    sweep.error = _one_line_error("sweep")

    bif = commands.add_parser("bifurcation", help="bifurcation diagram and response curve, up- and down-sweep")
    bif.add_argument("--vary", dest="vary", default="speed_rpm=1000:16000:151", metavar="NAME=START:STOP:COUNT",
                     help="the parameter swept (default speed_rpm=1000:16000:151)")
    bif.add_argument("--n-balls", dest="n_balls", default="9,10,11", help="ball counts, one branch pair each")
    bif.add_argument("--set", dest="set", action="append", default=[], metavar="NAME=VALUE", help="fixed parameters")
    bif.add_argument("--settle", dest="settle", type=float, default=0.3, help="run before sampling at each value [s]")
    bif.add_argument("--revolutions", dest="revolutions", type=int, default=60, help="revolutions sampled per value")
    bif.add_argument("--section", dest="section", choices=("revolution", "ball-passage"), default="revolution",
                     help="Poincaré section: once per revolution (default) or per ball passage")
    bif.add_argument("--out", dest="out", type=Path, default=Path("out/bifurcation"), help="output folder")
    bif.add_argument("--workers", dest="workers", type=int, default=None, help="local cluster processes")
    bif.add_argument("--scheduler", dest="scheduler", default=None, metavar="ADDRESS", help="an existing scheduler")
    bif.add_argument("--quiet", dest="quiet", action="store_true", help="no progress display")
    bif.set_defaults(run=_bifurcation)

    from harness.studies.robustness import DEFAULT_SAMPLES, DEFAULT_SEED
    rob = commands.add_parser("robustness", help="sensitivity and uncertainty of the paper's study (Sobol indices, "
                                                 "claim probabilities) on Dask")
    rob.add_argument("--samples", dest="samples", type=_integer, default=DEFAULT_SAMPLES,
                     help=f"Saltelli's base sample N, a power of 2 (default {DEFAULT_SAMPLES}); N (D + 2) input sets")
    rob.add_argument("--speed-rpm", dest="speed_rpm", type=_number, default=SPEED_RPM,
                     help=f"the set speed the study is centred on [rpm] (default {SPEED_RPM:g}, ±1 %% drawn)")
    rob.add_argument("--fix", dest="fix", action="append", default=[], metavar="NAME[,NAME]|all",
                     help="hold inputs at the paper's values (all: the paper's study itself)")
    rob.add_argument("--seed", dest="seed", type=_integer, default=DEFAULT_SEED,
                     help=f"seed of the scrambled Sobol' sequence (default {DEFAULT_SEED})")
    rob.add_argument("--stop-time", dest="stop_time", type=_number, default=STOP_TIME,
                     help=f"length of each run [s] (default {STOP_TIME:g}, as the paper study)")
    rob.add_argument("--transient", dest="transient", type=_number, default=TRANSIENT,
                     help=f"start transient left out [s] (default {TRANSIENT:g})")
    rob.add_argument("--out", dest="out", type=Path, default=Path("out/robustness"), help="output folder")
    rob.add_argument("--workers", dest="workers", type=_integer, default=None,
                     help="processes of the local cluster (default: the machine's cores)")
    rob.add_argument("--scheduler", dest="scheduler", default=None, metavar="ADDRESS",
                     help="run on an existing Dask scheduler, e.g. tcp://host:8786")
    rob.add_argument("--quiet", dest="quiet", action="store_true", help="no progress display")
    rob.set_defaults(run=_robustness)
    rob.error = _one_line_error("robustness")

    from harness.studies import two_bearing as tb
    two = commands.add_parser("two-bearing", help="the rotor on two bearings: bearing loads, spectra and life, "
                                                  "natural frequencies against speed (Campbell diagram)")
    two.add_argument("--speed-rpm", dest="speed_rpm", type=_number, default=tb.SPEED_RPM,
                     help=f"running speed [rpm] (default {tb.SPEED_RPM:g})")
    two.add_argument("--n-balls", dest="n_balls", type=_integer, default=tb.N_BALLS,
                     help=f"balls of each bearing (default {tb.N_BALLS})")
    two.add_argument("--grade", dest="grade", type=_number, default=tb.GRADE,
                     help=f"balance quality grade G of ISO 21940-11 [mm/s] (default {tb.GRADE:g})")
    two.add_argument("--plane-phase", dest="plane_phase", type=_number, default=tb.PLANE_PHASE,
                     help=f"angle between the two correction planes' unbalances [deg]: 0 all static, 180 all "
                          f"couple (default {tb.PLANE_PHASE:g})")
    two.add_argument("--load-position", dest="load_position", type=_number, default=tb.LOAD_POSITION,
                     help=f"axial position of the radial load from the centre of mass [m] (default "
                          f"{tb.LOAD_POSITION:g})")
    two.add_argument("--radial-load", dest="radial_load", type=_number, default=None,
                     help="the radial load [N] (default: TwoBearingRotor's, the paper's 6 N)")
    two.add_argument("--stop-time", dest="stop_time", type=_number, default=tb.STOP_TIME,
                     help=f"length of the run [s] (default {tb.STOP_TIME:g})")
    two.add_argument("--transient", dest="transient", type=_number, default=tb.TRANSIENT,
                     help=f"start transient left out [s] (default {tb.TRANSIENT:g})")
    two.add_argument("--step", dest="step", type=_number, default=tb.STEP,
                     help=f"output interval [s] (default {tb.STEP:g})")
    two.add_argument("--max-rpm", dest="max_rpm", type=_number, default=tb.MAX_RPM,
                     help=f"top speed of the Campbell diagram [rpm] (default {tb.MAX_RPM:g})")
    two.add_argument("--out", dest="out", type=Path, default=Path("out/two-bearing"), help="output folder")
    two.add_argument("--quiet", dest="quiet", action="store_true", help="no progress display")
    two.set_defaults(run=_two_bearing)
    two.error = _one_line_error("two-bearing")

    runup = commands.add_parser("runup", help="a motor run-up through the coupled system, with its spectrogram")
    runup.add_argument("--start-rpm", dest="start_rpm", type=float, default=0.0, help="start speed (default 0)")
    runup.add_argument("--end-rpm", dest="end_rpm", type=float, default=12000.0, help="end speed (default 12000)")
    runup.add_argument("--duration", dest="duration", type=float, default=4.0, help="ramp time [s] (default 4)")
    runup.add_argument("--n-balls", dest="n_balls", type=int, default=11, help="number of balls (default 11)")
    runup.add_argument("--unbalance", dest="unbalance", type=float, default=1e-6,
                       help="unbalance [kg.m] (default 1e-6, so that the 1x line shows)")
    runup.add_argument("--step", dest="step", type=float, default=DEFAULT_STEP, help="communication step [s]")
    runup.add_argument("--window", dest="window", type=float, default=0.1, help="spectrogram window [s]")
    runup.add_argument("--out", dest="out", type=Path, default=Path("out/runup"), help="output folder")
    runup.add_argument("--quiet", dest="quiet", action="store_true", help="no progress display")
    runup.add_argument("--native", dest="native", action="store_true", help=NATIVE_HELP)
    runup.set_defaults(run=_runup)

    from harness.studies.drive_cycle import CYCLE_OIL, DEFAULT_STEP as CYCLE_STEP
    cycle = commands.add_parser("drive-cycle", help="the coupled system through a compressor speed profile: "
                                "vibration, contact stress, friction losses and rating life over the cycle")
    cycle.add_argument("--profile", dest="profile", type=Path, default=None, metavar="FILE.csv",
                       help="speed profile, CSV columns time_s, speed_rpm and, optional, oil_temperature_c, "
                            "inner_ring_temperature_c, outer_ring_temperature_c, viscosity_factor (default: the "
                            "built-in 60 s cycle with a cold start)")
    cycle.add_argument("--viscosity-40", dest="viscosity_40", type=float, default=CYCLE_OIL[0], metavar="M2_S",
                       help=f"the oil's kinematic viscosity at 40 °C [m²/s] (default {CYCLE_OIL[0]:g}, ISO VG 68; "
                            f"0 with --viscosity-100 0: RotorBearing's lubricant_viscosity holds)")
    cycle.add_argument("--viscosity-100", dest="viscosity_100", type=float, default=CYCLE_OIL[1], metavar="M2_S",
                       help=f"the oil's kinematic viscosity at 100 °C [m²/s] (default {CYCLE_OIL[1]:g})")
    cycle.add_argument("--step", dest="step", type=float, default=CYCLE_STEP,
                       help=f"communication step [s] (default {CYCLE_STEP:g})")
    cycle.add_argument("--balance-grade", dest="balance_grade", type=float, default=2.5,
                       help="the rotor's ISO 21940-11 balance grade G [mm/s] at the profile's top speed "
                            "(default 2.5)")
    cycle.add_argument("--n-balls", dest="n_balls", type=int, default=11, help="number of balls (default 11)")
    cycle.add_argument("--out", dest="out", type=Path, default=Path("out/cycle"), help="output folder")
    cycle.add_argument("--quiet", dest="quiet", action="store_true", help="no progress display")
    cycle.add_argument("--native", dest="native", action="store_true", help=NATIVE_HELP)
    cycle.add_argument("--engine", dest="engine", choices=ENGINES, default="harness", help=ENGINE_HELP)
    cycle.set_defaults(run=_drive_cycle)

    stiff = commands.add_parser("stiffness", help="the contact stiffness K from the bearing's geometry (Hertz)")
    stiff.add_argument("--ball-diameter", dest="ball_diameter", type=float, default=4.762e-3, help="[m]")
    stiff.add_argument("--pitch-diameter", dest="pitch_diameter", type=float, default=23.8e-3,
                       help="[m] (default R_in + R_out of the paper's 6002)")
    stiff.add_argument("--conformity-inner", dest="conformity_inner", type=float, default=0.52, help="r_i/D")
    stiff.add_argument("--conformity-outer", dest="conformity_outer", type=float, default=0.52, help="r_o/D")
    stiff.add_argument("--modulus", dest="modulus", type=float, default=208e9, help="Young's modulus [Pa]")
    stiff.add_argument("--poisson", dest="poisson", type=float, default=0.3, help="Poisson's ratio")
    stiff.add_argument("--n-balls", dest="n_balls", type=int, default=11, help="for the Stribeck ratio")
    stiff.set_defaults(run=_stiffness)

    faults = commands.add_parser("faults", help="one case of each bearing fault, diagnosed by envelope analysis")
    faults.add_argument("--out", dest="out", type=Path, default=Path("out/faults"), help="output folder")
    faults.add_argument("--speed-rpm", dest="speed_rpm", type=float, default=5500.0, help="speed (default 5500 rpm)")
    faults.add_argument("--n-balls", dest="n_balls", type=int, default=9, help="number of balls (default 9)")
    faults.add_argument("--noise", dest="noise", type=float, default=0.02,
                        help="accelerometer noise [m/s2 rms] added to the signal (default 0.02)")
    faults.add_argument("--quiet", dest="quiet", action="store_true", help="no progress display")
    faults.set_defaults(run=_faults)

    data = commands.add_parser("dataset", help="labelled vibration data of faulty and healthy bearings, on Dask")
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
    data.set_defaults(run=_dataset)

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
