"""``python -m harness faults``: one case of each bearing fault, diagnosed from
the rotor's acceleration by envelope analysis, as a vibration analyst would.

Every case is the 9-ball bearing at 5500 rpm: no fault, a localized defect on
the outer race, the inner race and a ball, and waviness of each race.  The
accelerometer signal is ``ax`` (along the load) sampled at 100 kHz, with white
sensor noise added (a measured signal always has a floor; without it the
deterministic ball-passage vibration of the defect-free bearing would show in
any band, at levels no sensor resolves).
"""
from __future__ import annotations

import argparse
import json
import math
import time as _time
from pathlib import Path

from harness.analysis.diagnosis import SNR_FOUND, TRANSIENT, Diagnosis, diagnose, kinematic_frequencies
from harness.methods.fault_signals import DURATION, NOISE, SAMPLE_RATE, acceleration_signal
from harness.files import atomic_write

#: the cases of the study: defect_location and the other fault parameters
DEFECT = {"defect_width": 5e-4, "defect_depth": 2e-5, "defect_angle": 0.0}
CASES = {
    "none": {},
    "outer": {"defect_location": 1, **DEFECT},
    "inner": {"defect_location": 2, **DEFECT},
    "ball": {"defect_location": 3, **DEFECT},
    "outer waviness": {"outer_waviness_order": 10, "outer_waviness_amplitude": 5e-8},
    "inner waviness": {"inner_waviness_order": 10, "inner_waviness_amplitude": 1e-8},
}
#: the line each fault is known by (what the envelope spectrum must show) and its sidebands
SIGNATURE = {"outer": ["BPFO", "2 BPFO", "3 BPFO"],
             "inner": ["BPFI", "BPFI - f_rot", "BPFI + f_rot", "2 BPFI"],
             "ball": ["2 BSF", "2 BSF - FTF", "2 BSF + FTF"]}


def run_faults_study(out, speed_rpm: float = 5500.0, n_balls: int = 9, duration: float = DURATION,
                     noise: float = NOISE, figure: bool = True, progress: bool = True) -> dict:
    """Each case of CASES: signal, spectrum, envelope spectrum, fault lines; writes
    faults_report.json, faults_report.md and faults.png into ``out``."""
    import sys

    import rotorbearing as rb
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    started = _time.perf_counter()
    doc = {"study": {"speed_rpm": speed_rpm, "n_balls": n_balls, "signal": "ax", "sample_rate_hz": SAMPLE_RATE,
                     "duration_s": duration, "transient_s": TRANSIENT, "noise_rms_m_s2": noise,
                     "snr_found": SNR_FOUND}, "cases": {}}
    signals = {}
    for i, (name, changes) in enumerate(CASES.items()):
        if progress:
            print(f"faults: {name} ...", file=sys.stderr, flush=True)
        params = rb.RotorBearingParameters(n_balls=n_balls, omega=speed_rpm * rb.RPM, **changes)
        t, ax, _ = acceleration_signal(params, duration, noise=noise, seed=i)
        freqs = kinematic_frequencies(params)
        f_rot = abs(params.omega) / (2 * math.pi)
        d = diagnose(t, ax, f_rot, freqs)
        case = {"parameters": changes, **d.report(), "signature": signature_check(name, d)}
        doc["cases"][name] = case
        signals[name] = (t, ax, d)
    doc["study"]["wall_time_s"] = _time.perf_counter() - started
    atomic_write(out / "faults_report.json", lambda f: f.write(json.dumps(doc, indent=2).encode()))
    atomic_write(out / "faults_report.md", lambda f: f.write(report_markdown(doc).encode()))
    if figure:
        from harness.analysis.figures import close, faults_figure
        close(faults_figure(signals, out / "faults.png"))
    return doc


def signature_check(name: str, d: Diagnosis) -> dict:
    """Whether the envelope spectrum shows the fault's own lines (and, for no fault, none)."""
    lines = {line["name"]: line for group in d.fault_lines.values() for line in group}
    if name == "none" or name.endswith("waviness"):
        shown = sorted(n for n, line in lines.items() if line["found"])
        return {"expected": [], "shown": shown, "ok": not shown if name == "none" else None}
    wanted = SIGNATURE[name]
    shown = [n for n in wanted if n in lines and lines[n]["found"]]
    return {"expected": wanted, "shown": shown, "ok": shown == wanted}


def report_markdown(doc) -> str:
    s = doc["study"]
    rows = [f"# Fault signatures: {s['n_balls']} balls at {s['speed_rpm']:g} rpm", "",
            f"Signal: `{s['signal']}` at {s['sample_rate_hz']:g} Hz, {s['duration_s']:g} s, the first "
            f"{s['transient_s']:g} s left out, sensor noise {s['noise_rms_m_s2']:g} m/s2 rms. A line is *found* "
            f"when it stands {s['snr_found']:g} times above the median of the envelope spectrum within 30 Hz and "
            f"lies within 0.5 % of the expected frequency.", ""]
    for name, case in doc["cases"].items():
        rows += [f"## {name}", "", f"Parameters: `{json.dumps(case['parameters'])}`; band "
                 f"{case['band_hz'][0]:.0f}-{case['band_hz'][1]:.0f} Hz (spectral kurtosis {case['band_kurtosis']:.2f}), "
                 f"resolution {case['resolution_hz']:.2f} Hz.", "",
                 "| line | expected [Hz] | found [Hz] | ratio | amplitude [m/s2] | over noise | found |",
                 "|---|---:|---:|---:|---:|---:|:-:|"]
        for group in case["fault_lines"].values():
            for line in group:
                rows.append(f"| {line['name']} | {line['expected_hz']:.2f} | {line['found_hz']:.2f} | "
                            f"{line['ratio']:.4f} | {line['amplitude']:.3g} | {line['snr']:.1f} | "
                            f"{'yes' if line['found'] else ''} |")
        sig = case["signature"]
        rows += ["", "Largest envelope lines: " + ", ".join(
            f"{p['f_hz']:.1f} Hz ({p['label'] or '?'})" for p in case["envelope_peaks"]), ""]
        if sig["expected"]:
            rows += [f"Signature {', '.join(sig['expected'])}: "
                     f"{'all shown' if sig['ok'] else 'shown: ' + ', '.join(sig['shown'])}.", ""]
        elif name == "none":
            rows += ["No fault line above the noise floor." if sig["ok"] else
                     f"Lines above the noise floor: {', '.join(sig['shown'])}.", ""]
    return "\n".join(rows) + "\n"


# -- the command line: ``python -m harness faults`` ------------------------------------------

COMMAND = "faults"


def add_parser(commands) -> argparse.ArgumentParser:
    """The sub-command's parser, its options the study's keyword arguments."""
    faults = commands.add_parser(COMMAND, help="one case of each bearing fault, diagnosed by envelope analysis")
    faults.add_argument("--out", dest="out", type=Path, default=Path("out/faults"), help="output folder")
    faults.add_argument("--speed-rpm", dest="speed_rpm", type=float, default=5500.0, help="speed (default 5500 rpm)")
    faults.add_argument("--n-balls", dest="n_balls", type=int, default=9, help="number of balls (default 9)")
    faults.add_argument("--noise", dest="noise", type=float, default=0.02,
                        help="accelerometer noise [m/s2 rms] added to the signal (default 0.02)")
    faults.add_argument("--quiet", dest="quiet", action="store_true", help="no progress display")
    faults.set_defaults(run=run)
    return faults


def run(args) -> int:
    """The command's work, printed."""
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
