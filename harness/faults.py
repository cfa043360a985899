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

import json
import math
import time as _time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import analysis as an
from .errors import UserError
from .results import _atomic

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
SAMPLE_RATE = 1e5       # Hz (the solver step 1e-5 s)
NOISE = 0.02            # m/s2 rms, the accelerometer's noise floor (the defect-free signal is 0.28 m/s2 rms)
DURATION = 1.3          # s recorded
TRANSIENT = 0.3         # s left out (the start's transient decays as exp(-c t / 2m), 83 /s)
SNR_FOUND = 6.0         # a line counts as found this far above the noise floor about it


def kinematic_frequencies(params) -> dict[str, float]:
    """FTF, BPFO, BPFI, BSF [Hz] of the bearing at its speed, with the model's cage ratio."""
    from rotorbearing.faults import model_frequencies
    f = model_frequencies(abs(params.omega) / (2 * math.pi), params.n_balls, params.inner_race_radius,
                          params.outer_race_radius, params.ball_diameter)
    return {"FTF": f.ftf, "BPFO": f.bpfo, "BPFI": f.bpfi, "BSF": f.bsf}


def acceleration_signal(params, duration: float = DURATION, sample_rate: float = SAMPLE_RATE,
                        noise: float = NOISE, seed: int = 0):
    """(time, ax, ay) of a constant-speed run sampled at ``sample_rate`` (a whole fraction
    of the solver step's rate), white noise of ``noise`` rms from ``seed`` added."""
    import rotorbearing as rb
    interval = 1.0 / sample_rate
    steps = round(interval / params.solver_step)
    if steps < 1 or not math.isclose(steps * params.solver_step, interval, rel_tol=1e-9):
        raise UserError(f"sample_rate = {sample_rate!r} is not allowed: 1/sample_rate must be a whole multiple "
                        f"of solver_step = {params.solver_step!r} s")
    interval = steps * params.solver_step
    n = math.ceil(duration / interval - 1e-9)
    result = rb.simulate(params, stop_time=n * interval, output_interval=interval)
    rng = np.random.default_rng(seed)
    ax = result["ax"] + noise * rng.standard_normal(result.size)
    ay = result["ay"] + noise * rng.standard_normal(result.size)
    return result["time"], ax, ay


@dataclass
class Diagnosis:
    envelope: an.EnvelopeSpectrum
    spectrum: an.Spectrum
    frequencies: dict
    f_rot: float
    envelope_peaks: list
    fault_lines: dict

    def report(self) -> dict:
        return {"band_hz": [self.envelope.band.low, self.envelope.band.high],
                "band_kurtosis": self.envelope.band.kurtosis, "resolution_hz": self.envelope.resolution,
                "f_rot_hz": self.f_rot, "kinematic_hz": self.frequencies,
                "envelope_peaks": [p.__dict__ for p in self.envelope_peaks], "fault_lines": self.fault_lines}


def diagnose(time, signal, f_rot: float, frequencies: dict[str, float], transient: float = TRANSIENT,
             band=None, harmonics: int = 3, peaks: int = 8) -> Diagnosis:
    """Envelope spectrum of ``signal`` (band by spectral kurtosis, or ``band``), its
    largest lines (labelled as multiples and combinations of the kinematic
    frequencies), and the fault lines: the lines found nearest to each kinematic
    frequency and its harmonics, with the inner race's f_rot sidebands and the
    ball's FTF sidebands about 2 BSF."""
    envelope = an.envelope_spectrum(time, signal, band=band, transient=transient)
    spectrum = an.amplitude_spectrum(time, signal, transient)
    as_spectrum = an.Spectrum(envelope.frequency, envelope.amplitude, envelope.resolution)
    found = an.find_peaks(as_spectrum, count=peaks, f_min=max(10.0, 3 * envelope.resolution))
    tolerance = 1.5 * envelope.resolution
    for p in found:
        p.label = label_fault_frequency(p.f_hz, f_rot, frequencies, tolerance)
    lines = an.fault_lines(as_spectrum, frequencies, f_rot, harmonics=harmonics,
                           sidebands={"BPFI": f_rot, "BSF": frequencies["FTF"]})
    for group in lines.values():
        for line in group:
            line["found"] = bool(line["snr"] >= SNR_FOUND and abs(line["ratio"] - 1.0) <= 0.005)
    return Diagnosis(envelope, spectrum, frequencies, f_rot, found, lines)


def label_fault_frequency(f: float, f_rot: float, frequencies: dict[str, float], tolerance: float) -> str:
    """Name ``f`` as k X, or k X +- m Y (X a kinematic frequency, Y f_rot or FTF), the
    simplest that fits within ``tolerance`` Hz; '' when none does."""
    bases = {**frequencies, "f_rot": f_rot}
    best = None
    for name, base in bases.items():
        for k in range(1, 7):
            for side_name, side in (("", 0.0), ("f_rot", f_rot), ("FTF", frequencies["FTF"])):
                if side_name in (name, "FTF" if name == "f_rot" else None):
                    continue
                for m in ((0,) if not side_name else (-2, -1, 1, 2)):
                    value = k * base + m * side
                    if abs(f - value) <= tolerance:
                        cost = k + abs(m) + (0.5 if name == "f_rot" else 0.0)
                        head = ("" if k == 1 else f"{k} ") + name
                        label = head if m == 0 else f"{head} {'+' if m > 0 else '-'} " + \
                            (f"{abs(m)} " if abs(m) > 1 else "") + side_name
                        if best is None or cost < best[0]:
                            best = (cost, label)
    return best[1] if best else ""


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
    _atomic(out / "faults_report.json", lambda f: f.write(json.dumps(doc, indent=2).encode()))
    _atomic(out / "faults_report.md", lambda f: f.write(report_markdown(doc).encode()))
    if figure:
        from .figures import close, faults_figure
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
