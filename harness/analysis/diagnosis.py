"""Diagnosis of a bearing fault from a vibration signal by envelope analysis:
the kinematic frequencies, the envelope spectrum's lines named after them,
and the fault lines found."""
from __future__ import annotations

import math
from dataclasses import dataclass

from harness.analysis import signals as an


TRANSIENT = 0.3         # s left out (the start's transient decays as exp(-c t / 2m), 83 /s)
SNR_FOUND = 6.0         # a line counts as found this far above the noise floor about it


def kinematic_frequencies(params) -> dict[str, float]:
    """FTF, BPFO, BPFI, BSF [Hz] of the bearing at its speed, with the model's cage ratio."""
    from rotorbearing.bearing.faults import model_frequencies
    f = model_frequencies(abs(params.omega) / (2 * math.pi), params.n_balls, params.inner_race_radius,
                          params.outer_race_radius, params.ball_diameter)
    return {"FTF": f.ftf, "BPFO": f.bpfo, "BPFI": f.bpfi, "BSF": f.bsf}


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
