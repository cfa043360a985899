"""``python -m harness analyze``: the study's post-processing on any result
file with time, x, y (and, if present, velocities, rotor and cage angles),
e.g. one exported by another tool.

A result may hold several bearing stations: TwoBearingRotor's
``TwoBearingRotor.bearing_a.x``, ``TwoBearingRotor.bearing_b.x``, ... (or two
RotorBearing FMUs side by side).  Each station is analysed on its own
columns (``stations``), the rotor's speed and angle shared."""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from harness.engine.results import read_result
from harness.errors import UserError
from harness.files import atomic_write
from harness.methods.cli_options import one_line_error
from harness.methods.paper_cases import TRANSIENT


DEFAULT_RADII = (9.37e-3, 14.43e-3)   # the NSK 6002's race radii [m]
#: the columns that belong to a station (the others, the rotor's angle and speed, are shared)
STATION_COLUMNS = ("x", "y", "vx", "vy", "cage_angle", "f_vc", "ax")


def _prefix(station: str) -> str:
    return f"{station}." if station else ""


def stations(names) -> list[str]:
    """The stations of a result: each group of columns (``""`` for plain names, ``"RotorBearing"``,
    ``"TwoBearingRotor.bearing_a"``, ...) that has both x and y, less those that hold others (a rotor's
    centre, whose stations are its bearings); [] when none has both."""
    names = set(names)
    groups = sorted({n.rpartition(".")[0] for n in names if n.rpartition(".")[2] == "x"})
    both = [g for g in groups if f"{_prefix(g)}y" in names]
    holds = lambda g, other: other != g and (g == "" or other.startswith(f"{g}."))
    return [g for g in both if not any(holds(g, other) for other in both)]


def _column(data, name, required=True, station=None):
    """``name`` of ``station`` (``<station>.name``), or for a shared column or a result of one station
    ``name`` or ``<Component>.name`` (the first such column)."""
    names = data.dtype.names
    if station is not None and _prefix(station) + name in names:
        return np.asarray(data[_prefix(station) + name], float)
    shared = station is None or name not in STATION_COLUMNS or len(stations(names)) <= 1
    if shared and name in names:
        return np.asarray(data[name], float)
    matches = [n for n in names if n.split(".")[-1] == name] if shared else []
    if matches:
        return np.asarray(data[matches[0]], float)
    if required:
        where = f"{_prefix(station)}{name}" if station else f"{name!r} (nor Component.{name})"
        raise UserError(f"the result has no column {where}; it has {', '.join(names)}")
    return None


def normalise(data, n_balls: int, speed_rpm: float | None = None, station: str | None = None):
    """A result with the columns the analysis expects, under RotorBearing.* and MotorLoad.omega
    (with ``station``, that station's: one of ``stations``)."""
    column = lambda name, required=True: _column(data, name, required, station)
    t = column("time")
    if np.any(np.diff(t) <= 0):
        raise UserError("the time column must increase strictly")
    x, y = column("x"), column("y")
    vx = column("vx", False)
    vy = column("vy", False)
    vx = np.gradient(x, t) if vx is None else vx      # velocities only refine the section's interpolation
    vy = np.gradient(y, t) if vy is None else vy
    angle = column("rotor_angle", False)
    omega = column("omega", False)
    if angle is None:
        if speed_rpm is None:
            raise UserError("the result has no rotor_angle column: give --speed-rpm for a constant speed")
        omega = np.full_like(t, speed_rpm * 2 * math.pi / 60)
        angle = omega * (t - t[0])
    if omega is None:
        omega = np.gradient(angle, t)
    r_in, r_out = DEFAULT_RADII
    cage = column("cage_angle", False)
    cage = angle * r_in / (r_in + r_out) if cage is None else cage
    f_vc = column("f_vc", False)
    f_vc = n_balls * np.abs(omega) * r_in / (r_in + r_out) / (2 * math.pi) if f_vc is None else f_vc
    names = ["time", "RotorBearing.x", "RotorBearing.y", "RotorBearing.vx", "RotorBearing.vy",
             "RotorBearing.rotor_angle", "RotorBearing.cage_angle", "RotorBearing.f_vc", "MotorLoad.omega"]
    out = np.empty(len(t), dtype=[(n, "f8") for n in names])
    for n, v in zip(names, (t, x, y, vx, vy, angle, cage, f_vc, omega)):
        out[n] = v
    return out


DEFAULT_BALL_DIAMETER = 4.762e-3      # m


def envelope_report(raw, data, n_balls: int, transient: float, station: str | None = None) -> dict:
    """The envelope analysis of the acceleration along the load (column ax, or the
    derivative of vx, or the second of x; with ``station``, that station's): ``envelope_peaks``
    and ``fault_lines`` against the kinematic frequencies of the 6002 at the file's mean speed."""
    from rotorbearing.bearing.faults import model_frequencies

    from harness.analysis.diagnosis import diagnose
    t = data["time"]
    signal = _column(raw, "ax", False, station)
    source = "ax"
    if signal is None:
        signal, source = np.gradient(data["RotorBearing.vx"], t), "d(vx)/dt"
    settled = t >= t[0] + transient
    f_rot = float(np.mean(np.abs(data["MotorLoad.omega"][settled]))) / (2 * math.pi)
    r_in, r_out = DEFAULT_RADII
    f = model_frequencies(f_rot, n_balls, r_in, r_out, DEFAULT_BALL_DIAMETER)
    fs = 1.0 / float(np.median(np.diff(t)))
    if fs < 4000.0:
        return {"envelope": {"skipped": f"sampled at {fs:.4g} Hz: an envelope analysis needs at least 4 kHz "
                                        f"(a resonance band above 1 kHz)"}, "envelope_peaks": [], "fault_lines": {}}
    d = diagnose(t, signal, f_rot, {"FTF": f.ftf, "BPFO": f.bpfo, "BPFI": f.bpfi, "BSF": f.bsf}, transient,
                 band=None if fs >= 44000.0 else (1000.0, 0.4 * fs))
    report = d.report()
    return {"envelope": {"signal": source, "band_hz": report["band_hz"], "kinematic_hz": report["kinematic_hz"]},
            "envelope_peaks": report["envelope_peaks"], "fault_lines": report["fault_lines"]}


def analyze_file(path, out, n_balls: int = 11, speed_rpm: float | None = None, transient: float = 0.5,
                 figure: bool = True) -> dict:
    """The analysis report of a result file, written to ``out/analysis_report.json`` with its figure
    ``out/analysis.png``.  A result of several bearing stations (``stations``) gets one report a
    station, ``{"stations": {station: report}}``, and a figure each, ``analysis_<station>.png``."""
    if not (isinstance(n_balls, int) and 1 <= n_balls <= 100):
        raise UserError(f"n_balls = {n_balls!r} is not allowed: must be an integer in [1, 100]")
    raw = read_result(path)
    found = stations(raw.dtype.names)
    out = Path(out)
    if len(found) <= 1:
        report, case = _station_report(raw, found[0] if found else None, n_balls, speed_rpm, transient)
        figures = {"analysis.png": (None, case)}
    else:
        short = {s: s.rpartition(".")[2] for s in found}
        if len(set(short.values())) < len(found):
            short = {s: s or "plain" for s in found}
        done = {s: _station_report(raw, s, n_balls, speed_rpm, transient) for s in found}
        report = {"stations": {s: r for s, (r, _) in done.items()}}
        figures = {f"analysis_{short[s]}.png": (s, case) for s, (_, case) in done.items()}
    out.mkdir(parents=True, exist_ok=True)
    if figure:
        from harness.analysis.figures import case_figure, close
        for name, (station, case) in figures.items():
            close(case_figure(case, out / name, station=station))
    atomic_write(out / "analysis_report.json", lambda f: f.write(json.dumps(report, indent=2).encode()))
    return report


def _station_report(raw, station, n_balls, speed_rpm, transient):
    """(report, case analysis) of one station of the result ``raw``."""
    from harness.methods.paper_cases import analyse_case
    data = normalise(raw, n_balls, speed_rpm, station)
    case = analyse_case(data, n_balls, transient)
    report = case.report()
    report.update(envelope_report(raw, data, n_balls, transient, station))
    return report, case


# -- the command line: ``python -m harness analyze`` ------------------------------------------

COMMAND = "analyze"


def add_parser(commands) -> argparse.ArgumentParser:
    """The sub-command's parser, its options the study's keyword arguments."""
    analyze = commands.add_parser(COMMAND, help="spectra, Poincaré maps and motion class of a result file")
    analyze.add_argument("result", type=Path, metavar="RESULT.csv",
                         help="a CSV (time first) or result.npz with x and y columns (names x or Component.x; "
                              "each bearing station of a TwoBearingRotor, Component.bearing_a.x, ..., on its own)")
    analyze.add_argument("--out", dest="out", type=Path, default=Path("out/analysis"), help="output folder")
    analyze.add_argument("--n-balls", dest="n_balls", type=int, default=11, help="number of balls (default 11)")
    analyze.add_argument("--speed-rpm", dest="speed_rpm", type=float, default=None,
                         help="constant speed, when the file has no rotor_angle column [rpm]")
    analyze.add_argument("--transient", dest="transient", type=float, default=TRANSIENT,
                         help=f"start transient left out [s] (default {TRANSIENT:g})")
    analyze.set_defaults(run=run)
    analyze.error = one_line_error(COMMAND)
    return analyze


def run(args) -> int:
    """The command's work, printed."""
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
