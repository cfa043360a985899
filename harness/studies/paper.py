"""The paper's study as the product's main job: 9, 10 and 11 balls at
5500 rpm through the coupled FMU system, analysed as in its section 3, and
reported beside what the paper says."""
from __future__ import annotations

import argparse
import json
import math
import time as clock
from pathlib import Path

from harness.engine.system import DEFAULT_STEP
from harness.errors import UserError
from harness.files import atomic_write
from harness.methods.cli_options import NATIVE_HELP, integer
from harness.methods.paper_cases import CASES, CaseAnalysis, SPEED_RPM, STOP_TIME, TRANSIENT, analyse_case, case_lyapunov
from harness.methods.tasks import StudyGraph


#: what the paper reports (section 3); its "vertical" is taken as x, the load direction
PAPER = {
    9: dict(f_vc_hz=324, amp_fvc_vertical_um=0.287, amp_fvc_horizontal_um=0.08,
            other_peaks="horizontal: 8 f_vc/5 = 520 Hz, 2 f_vc = 650 Hz, 13 f_vc/5 = 844 Hz; "
                        "vertical: 8 f_vc/5, 2 f_vc", motion="chaotic (fairly dense structure)"),
    10: dict(f_vc_hz=361, amp_fvc_vertical_um=0.167, amp_fvc_horizontal_um=0.077,
             other_peaks="2 f_vc = 722 Hz (both directions)",
             motion="periodic (a closed orbit of infinitely many points)"),
    11: dict(f_vc_hz=396, amp_fvc_vertical_um=0.117, amp_fvc_horizontal_um=0.075,
             other_peaks="2 f_vc = 794 Hz (both directions)", motion="quasi-periodic (\"net\" structure)"),
}


#: the columns ``analyse_case`` reads from a run


def run_case(n_balls: int, unbalance: float, stop_time: float, step: float, progress: bool, native: bool = False):
    from harness.engine.run import simulate
    parameters = {"RotorBearing.n_balls": n_balls, "Unbalance.unbalance": unbalance,
                  "MotorLoad.speed_rpm": SPEED_RPM}
    outputs = [f"RotorBearing.{v}" for v in ("x", "y", "vx", "vy", "rotor_angle", "cage_angle", "f_vc")]
    # the paper's system: the drive holds the speed, no bearing friction acts on it (friction
    # moves the radial motion in time only: see the drive cycle for the system with it)
    return simulate(stop_time=stop_time, step=step, parameters=parameters,
                    outputs=outputs + ["MotorLoad.omega"], progress=progress, native=native,
                    friction_feedback=False)


#: the continuation that finds each case's nearest jump: the speed ± JUMP_SPAN_RPM in JUMP_STEP_RPM
JUMP_SPAN_RPM = 1500.0
JUMP_STEP_RPM = 25.0


def nearest_jump(n_balls: int, unbalance: float = 0.0, speed_rpm: float = SPEED_RPM, span: float = JUMP_SPAN_RPM,
                 step: float = JUMP_STEP_RPM) -> dict:
    """How far ``speed_rpm`` is from the nearest jump of the case's response curve, from a
    continuation up and down (the core at constant speed, as ``harness bifurcation``)."""
    from harness.methods.continuation import jumps_near
    return jump_entry(jumps_near(n_balls, speed_rpm, span, step, sets={"unbalance": unbalance}), speed_rpm, span, step)


def jump_entry(found: dict, speed_rpm: float, span: float, step: float) -> dict:
    """The report's entry for the continuation ``found`` (as ``bifurcation.jumps_near`` returns it)."""
    from harness.methods.continuation import JUMP_FACTOR
    jump = found["nearest"]
    entry = {"searched_rpm": [speed_rpm - span, speed_rpm + span], "step_rpm": step, "jump_factor": JUMP_FACTOR,
             "coexisting_responses": found["coexisting"], "jumps_found": len(found["jumps"])}
    if jump is None:
        return {**entry, "distance_rpm": None, "speed_rpm": None}
    return {**entry, "distance_rpm": round(abs(jump.at - speed_rpm), 3), "speed_rpm": round(jump.at, 3),
            "direction": jump.direction, "between_rpm": [jump.before, jump.after],
            "p2p_x_um": [round(v, 4) for v in jump.p2p_x_um], "p2p_y_um": [round(v, 4) for v in jump.p2p_y_um]}


def _case_task(n_balls: int, unbalance: float, stop_time: float, transient: float, step: float,
               native: bool) -> CaseAnalysis:
    """One case: its coupled run and its analysis."""
    result = run_case(n_balls, unbalance, stop_time, step, False, native)
    return analyse_case(result, n_balls, transient, unbalance=unbalance,
                        lyapunov=case_lyapunov(n_balls, unbalance, transient))


def _figure_task(case: CaseAnalysis, path: Path) -> None:
    from harness.analysis.figures import case_figure, close, save_figure
    fig = case_figure(case)
    save_figure(fig, path)
    close(fig)


def _jump_branch(n_balls: int, unbalance: float, direction: str):
    """One branch of a case's continuation (from the result cache when it holds it)."""
    from harness.methods.continuation import cached_branch
    return cached_branch(*_jump_branch_inputs(n_balls, unbalance, direction))


def _jump_branch_inputs(n_balls: int, unbalance: float, direction: str) -> tuple:
    from harness.methods.continuation import BranchSettings, continuation_values
    return ("speed_rpm", continuation_values(SPEED_RPM, JUMP_SPAN_RPM, JUMP_STEP_RPM),
            {"unbalance": unbalance, "n_balls": n_balls}, direction, BranchSettings())


def _add_continuations(graph: StudyGraph, unbalance: float) -> dict:
    """{(n_balls, direction): the branch's rows from the result cache, or None}; a branch
    not there is added to ``graph`` as ("branch", n_balls, direction)."""
    from harness.methods.continuation import cached_branch_rows
    stored = {}
    for n in CASES:
        for d in ("up", "down"):
            stored[n, d] = cached_branch_rows(*_jump_branch_inputs(n, unbalance, d))
            if stored[n, d] is None:
                graph.add(("branch", n, d), f"case {n} balls: continuation over {SPEED_RPM - JUMP_SPAN_RPM:g}-"
                          f"{SPEED_RPM + JUMP_SPAN_RPM:g} rpm, {d}", _jump_branch, n, unbalance, d)
    return stored


def _continuation_jumps(stored: dict, done: dict) -> dict:
    """{n_balls: ``bifurcation.branch_jumps``} from the stored branches and those ``done``."""
    from harness.methods.continuation import branch_jumps
    rows = lambda n, d: stored[n, d] if stored[n, d] is not None else done[("branch", n, d)]
    return {n: branch_jumps({d: rows(n, d) for d in ("up", "down")}, SPEED_RPM, JUMP_SPAN_RPM, JUMP_STEP_RPM)
            for n in CASES}


def continuation_jumps(unbalance: float = 0.0, workers: int | None = None, progress: bool = False) -> dict:
    """{n_balls: ``bifurcation.branch_jumps``} of the three cases' continuations, as the study finds them."""
    graph = StudyGraph(progress)
    stored = _add_continuations(graph, unbalance)
    return _continuation_jumps(stored, graph.run(workers))


def run_paper_study(out, unbalance: float = 0.0, stop_time: float = STOP_TIME, transient: float = TRANSIENT,
                    step: float = 1e-4, progress: bool = True, figures: bool = True, jumps: bool = True,
                    native: bool = False, workers: int | None = None) -> dict:
    """Run the three cases, write paper_report.json, paper_report.md and the figures
    (``jumps``: also find each case's nearest jump of its response curve; ``native``: on the native FMUs).

    The cases, their figures and the continuations' branches are independent: they run
    on ``workers`` processes (default: one per core; 1: in this process).  A branch kept in the result cache (see ``result_cache``) is not run again."""
    if not (isinstance(unbalance, (int, float)) and math.isfinite(unbalance) and 0.0 <= unbalance <= 1.0):
        raise UserError(f"unbalance = {unbalance!r} is not allowed: must be a finite number in [0, 1] [kg.m]")
    if not (math.isfinite(transient) and 0.0 <= transient < stop_time):
        raise UserError(f"transient = {transient!r} is not allowed: must be in [0, stop_time = {stop_time!r}) [s]")
    if workers is not None and not (isinstance(workers, int) and not isinstance(workers, bool) and 1 <= workers <= 256):
        raise UserError(f"workers = {workers!r} is not allowed: must be an integer in [1, 256]")
    revolutions = (stop_time - transient) * SPEED_RPM / 60.0
    if revolutions < 200:
        raise UserError(f"stop_time - transient = {stop_time - transient:g} s gives {revolutions:.0f} revolutions "
                        f"at {SPEED_RPM:g} rpm: at least 200 Poincaré points are needed")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    started = clock.perf_counter()
    from harness.engine.system import default_ssp
    default_ssp(native=native)          # built here, once, before the runs that use it start
    graph = StudyGraph(progress)
    for n in CASES:
        graph.add(("case", n), f"case {n} balls: co-simulation of {stop_time:g} s and analysis", _case_task,
                  n, unbalance, stop_time, transient, step, native)
    stored = _add_continuations(graph, unbalance) if jumps else None
    if figures:
        for n in CASES:
            graph.add(("figure", n), f"case {n} balls: figure", _figure_task, graph.result_of(("case", n)),
                      out / f"fig_n{n}.png")
    done = graph.run(workers)
    found = _continuation_jumps(stored, done) if jumps else {}
    report = {}
    for n in CASES:
        report[str(n)] = done[("case", n)].report()
        if jumps:
            report[str(n)]["nearest_jump"] = jump_entry(found[n], SPEED_RPM, JUMP_SPAN_RPM, JUMP_STEP_RPM)
    wall = clock.perf_counter() - started
    meta = {"speed_rpm": SPEED_RPM, "unbalance_kg_m": unbalance, "stop_time_s": stop_time,
            "transient_s": transient, "communication_step_s": step, "wall_time_s": round(wall, 2),
            "mapping": "the paper's vertical direction is x here (the radial load's), horizontal is y"}
    document = {"study": meta, **report}
    atomic_write(out / "paper_report.json", lambda f: f.write(json.dumps(document, indent=2).encode()))
    atomic_write(out / "paper_report.md", lambda f: f.write(markdown_report(document).encode()))
    return document


def _claims(doc) -> list[str]:
    amp = [doc[str(n)]["amp_fvc_x_um"] for n in CASES]
    mean = [doc[str(n)]["mean_x_um"] for n in CASES]
    falls = all(a > b for a, b in zip(amp, amp[1:]))
    toward_zero = all(a > b for a, b in zip(mean, mean[1:]))
    return [
        f"- *The amplitude at f_vc falls as balls are added*: x (load direction) "
        f"{' > '.join(f'{a:.4f}' for a in amp)} µm for 9, 10, 11 balls: "
        f"{'confirmed' if falls else 'not confirmed'}.",
        f"- *The centre of oscillation moves toward zero (a stiffer bearing)*: mean x "
        f"{' > '.join(f'{m:.4f}' for m in mean)} µm: {'confirmed' if toward_zero else 'not confirmed'} "
        f"(the change is small, {mean[0] - mean[-1]:.3f} µm, because the static deflection is set "
        f"mostly by the 2 µm clearance and the one or two most loaded balls).",
    ]


def _jump_text(n: int, jump: dict, speed: float) -> str:
    lo, hi = jump["searched_rpm"]
    if jump["distance_rpm"] is None:
        text = f"- **{n} balls**: no jump between {lo:g} and {hi:g} rpm."
    else:
        before, after = jump["between_rpm"]
        text = (f"- **{n} balls**: {jump['distance_rpm']:g} rpm (±{jump['step_rpm'] / 2:g}) from {speed:g} rpm: "
                f"the {jump['direction']}-sweep jumps between {before:g} and {after:g} rpm (peak-to-peak of x "
                f"{jump['p2p_x_um'][0]:.3f} → {jump['p2p_x_um'][1]:.3f} µm, of y {jump['p2p_y_um'][0]:.3f} → "
                f"{jump['p2p_y_um'][1]:.3f} µm).")
    if jump["coexisting_responses"]:
        text += (f" At {speed:g} rpm itself the up- and down-sweeps hold two different responses: which one a "
                 f"run settles on depends on where it starts, and the run from the start values above is one of them.")
    return text


def _jump_section(doc) -> list[str]:
    cases = [n for n in CASES if "nearest_jump" in doc[str(n)]]
    if not cases:
        return []
    speed = doc["study"]["speed_rpm"]
    step = doc[str(cases[0])]["nearest_jump"]["step_rpm"]
    return [
        "## How near each case is to a jump of its response curve",
        "",
        f"A continuation (each speed starting from the previous one's state, {step:g} rpm apart, up and then "
        f"down, as `python -m harness bifurcation`) finds where the response jumps: the peak-to-peak of x or y "
        f"changes by more than a factor {doc[str(cases[0])]['nearest_jump']['jump_factor']:g} from one speed to "
        f"the next. A case near a jump can change its figures a lot for a small change of speed or of any "
        f"input that moves the jump.",
        "",
        *[_jump_text(n, doc[str(n)]["nearest_jump"], speed) for n in cases],
        "",
    ]


def markdown_report(doc: dict) -> str:
    meta = doc["study"]
    rows = []

    def row(label, paper_values, ours, fmt="{:.4f}"):
        rows.append(f"| {label} | " + " | ".join(paper_values) + " | " +
                    " | ".join(fmt.format(v) if isinstance(v, (int, float)) else str(v) for v in ours) + " |")

    c = {n: doc[str(n)] for n in CASES}
    row("f_vc [Hz]", [str(PAPER[n]["f_vc_hz"]) for n in CASES], [c[n]["f_vc_hz"] for n in CASES], "{:.2f}")
    row("f_rot [Hz]", ["91.7"] * 3, [c[n]["f_rot_hz"] for n in CASES], "{:.2f}")
    row("amplitude at f_vc, vertical = x [µm]", [str(PAPER[n]["amp_fvc_vertical_um"]) for n in CASES],
        [c[n]["amp_fvc_x_um"] for n in CASES])
    row("amplitude at f_vc, horizontal = y [µm]", [str(PAPER[n]["amp_fvc_horizontal_um"]) for n in CASES],
        [c[n]["amp_fvc_y_um"] for n in CASES])
    row("paper / here, x and y", ["–"] * 3,
        [f"{PAPER[n]['amp_fvc_vertical_um'] / c[n]['amp_fvc_x_um']:.2f} and "
         f"{PAPER[n]['amp_fvc_horizontal_um'] / c[n]['amp_fvc_y_um']:.2f}" for n in CASES])
    row("mean x [µm]", ["–"] * 3, [c[n]["mean_x_um"] for n in CASES])
    row("peak-to-peak x / y [µm]", ["–"] * 3, [f"{c[n]['p2p_x_um']:.4f} / {c[n]['p2p_y_um']:.4f}" for n in CASES])
    peaks = lambda n, axis: ", ".join(f"{p['label'] or '?'} ({p['f_hz']:.1f} Hz, {p['amp_um']:.4f})"
                                      for p in c[n][f"peaks_{axis}"][1:4])
    row("other peaks, x", ["–"] * 3, [peaks(n, "x") for n in CASES])
    row("other peaks, y", ["–"] * 3, [peaks(n, "y") for n in CASES])
    row("motion (once per revolution)", [PAPER[n]["motion"] for n in CASES], [c[n]["motion_class"] for n in CASES])
    row("motion (once per ball passage)", ["–"] * 3, [c[n]["motion_class_ball_passage"] for n in CASES])
    k = lambda n: c[n]["indicators"]["revolution"]["k_01"]
    row("0–1 test K (revolution section)", ["–"] * 3, [("–" if k(n) is None else f"{k(n):.3f}") for n in CASES])
    lam = lambda n: c[n]["indicators"]["revolution"]["lyapunov_per_s"]
    row("largest Lyapunov exponent [1/s]", ["–"] * 3, [("–" if lam(n) is None else f"{lam(n):.2f}") for n in CASES])
    if all("nearest_jump" in c[n] for n in CASES):
        def distance(j):
            if j["distance_rpm"] is None:
                return f"none within ±{(j['searched_rpm'][1] - j['searched_rpm'][0]) / 2:g}"
            return f"{j['distance_rpm']:g}" + (" (two responses here)" if j["coexisting_responses"] else "")
        row("nearest jump of the response curve [rpm away]", ["–"] * 3, [distance(c[n]["nearest_jump"]) for n in CASES])

    unbalanced = meta["unbalance_kg_m"] > 0
    ratios = ", ".join(f"{c[n]['f_vc_hz'] / c[n]['f_rot_hz']:.2f}" for n in CASES)
    text = [
        "# The paper's study, reproduced",
        "",
        f"Coupled system (MotorLoad holding {meta['speed_rpm']:g} rpm, Unbalance with "
        f"{meta['unbalance_kg_m']:g} kg.m, RotorBearing; as in the paper, no bearing friction acts on the "
        f"drive), {meta['stop_time_s']:g} s at a communication "
        f"step of {meta['communication_step_s']:g} s; settled window after {meta['transient_s']:g} s "
        f"(spectra: Hann window, amplitude-corrected, 4x zero padding). Wall time {meta['wall_time_s']:g} s.",
        "",
        "Direction mapping: equation 11a puts the radial load along x, and the paper calls the load "
        "\"vertical\", so the paper's *vertical* is x here and its *horizontal* is y.",
        "",
        "| | paper 9 | paper 10 | paper 11 | here 9 | here 10 | here 11 |",
        "|---|---|---|---|---|---|---|",
        *rows,
        "",
        "Peaks are listed as label (frequency, amplitude in µm), the largest (at f_vc) left out.",
        "",
        "## Where this agrees and where it differs, and why",
        "",
        "- **Frequencies** agree: the dominant line is the varying-compliance frequency "
        "N·ω·R_in/(R_in+R_out), 324.8 / 360.9 / 397.0 Hz (the paper rounds to 324, 361 and 396), "
        "with its harmonic 2 f_vc next.",
        "- **Amplitudes** differ in size, and not by one factor: the paper's lines are several times "
        "these in the load direction and close to them across it (the \"paper / here\" row). The "
        "paper gives neither its unbalance force nor how its spectrum amplitudes are scaled "
        "(one-sided amplitude or peak-to-peak, window, length, whether the start transient is "
        "inside); here a sine of amplitude A reads A in the settled window. The start transient "
        "does not account for it: it rings at the bearing's natural frequencies, not at f_vc. "
        "What the paper's numbers do show, the ordering 9 > 10 > 11 balls in the load direction, "
        "is reproduced.",
        "- **Other peaks**: the paper's 8 f_vc/5 and 13 f_vc/5 lines for 9 balls (sub-harmonics of "
        "the ball passage) do not appear in the balanced model, whose settled response is periodic "
        "at the ball-passage period: its spectrum holds only f_vc and its harmonics."
        if not unbalanced else
        "- **Other peaks**: with an unbalance the spectrum holds f_rot, its harmonics and "
        "combination tones m f_vc ± k f_rot; see the labels.",
        "- **Motion**: sampled once per revolution, a response that is periodic at the ball-passage "
        "period draws a closed curve, because f_vc/f_rot = N·R_in/(R_in+R_out) is not a whole "
        f"number ({ratios}): the revolution section then reads *quasi-periodic* (a negative "
        "largest Lyapunov exponent, see the table, and a 0–1 test K near 0), while the ball-passage section, the natural one for a balanced rotor, shows a "
        "single point. For 10 balls the paper calls a closed curve \"periodic\", which its own "
        "Table 2 calls quasi-periodic. "
        + ("The paper's chaos for 9 balls is not reproduced by the balanced rotor; the paper's "
           "conclusion ties chaos to an unbalanced rotor, which `python -m harness paper --unbalance "
           "VALUE` studies." if not unbalanced else
           "With this unbalance the classes above come from the 0–1 test on the revolution section."),
        "",
        *_jump_section(doc),
        "## The paper's physical claims",
        "",
        *_claims(doc),
        "",
        "Figures: `fig_n9.png`, `fig_n10.png`, `fig_n11.png` (time response, Poincaré map and "
        "spectrum of x and y, as in the paper's Figs. 3–5, plus the orbit and a close-up).",
        "",
    ]
    return "\n".join(text)


# -- the command line: ``python -m harness paper`` ------------------------------------------

COMMAND = "paper"


def add_parser(commands) -> argparse.ArgumentParser:
    """The sub-command's parser, its options the study's keyword arguments."""
    paper = commands.add_parser(COMMAND, help="the paper's study: 9, 10, 11 balls at 5500 rpm, report and figures")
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
    paper.add_argument("--workers", dest="workers", type=integer, default=None,
                       help="processes for the cases and continuations (default: one per core; 1: in this process)")
    paper.set_defaults(run=run)
    return paper


def run(args) -> int:
    """The command's work, printed."""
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
