"""The paper's cases and how one is analysed: shared by the paper study, the
robustness study and ``harness analyze``.

Each case is the rotor on 9, 10 or 11 balls at 5500 rpm for 3 s, the first
0.5 s left out; its analysis is the paper's section 3 (spectra, Poincaré
sections once per revolution and once per ball passage, motion class).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from harness.analysis import signals as an
from harness.errors import UserError


CASES = (9, 10, 11)
SPEED_RPM = 5500.0
#: settled window of 2.5 s: 229 revolutions, 0.4 Hz resolution
STOP_TIME = 3.0
TRANSIENT = 0.5


@dataclass
class CaseAnalysis:
    n_balls: int
    speed_rpm: float
    unbalance: float
    transient: float
    time: np.ndarray
    x: np.ndarray
    y: np.ndarray
    vx: np.ndarray
    vy: np.ndarray
    f_rot: float
    f_vc: float
    spectrum_x: an.Spectrum
    spectrum_y: an.Spectrum
    peaks_x: list
    peaks_y: list
    section_rev: an.Section
    section_vc: an.Section
    motion_rev: an.MotionClass
    motion_vc: an.MotionClass

    def report(self) -> dict:
        settled = self.time >= self.time[0] + self.transient
        x, y = self.x[settled], self.y[settled]
        peak = lambda p: {"f_hz": round(p.f_hz, 3), "amp_um": round(p.amp * 1e6, 6), "label": p.label}
        return {
            "n_balls": self.n_balls, "speed_rpm": self.speed_rpm, "unbalance_kg_m": self.unbalance,
            "f_vc_hz": round(self.f_vc, 4), "f_rot_hz": round(self.f_rot, 4),
            "mean_x_um": round(float(x.mean()) * 1e6, 6), "mean_y_um": round(float(y.mean()) * 1e6, 6),
            "p2p_x_um": round(float(np.ptp(x)) * 1e6, 6), "p2p_y_um": round(float(np.ptp(y)) * 1e6, 6),
            "amp_fvc_x_um": round(an.amplitude_at(self.spectrum_x, self.f_vc) * 1e6, 6),
            "amp_fvc_y_um": round(an.amplitude_at(self.spectrum_y, self.f_vc) * 1e6, 6),
            "peaks_x": [peak(p) for p in self.peaks_x], "peaks_y": [peak(p) for p in self.peaks_y],
            "motion_class": self.motion_rev.motion_class,
            "motion_class_ball_passage": self.motion_vc.motion_class,
            "indicators": {"revolution": _indicators(self.motion_rev), "ball_passage": _indicators(self.motion_vc)},
            "settled_window_s": [round(float(self.time[settled][0]), 6), round(float(self.time[-1]), 6)],
        }


def _indicators(m: an.MotionClass) -> dict:
    return {"section_points": m.n_points, "distinct_points": m.n_distinct,
            "tolerance_um": m.tolerance * 1e6, "k_01": None if m.k_01 is None else round(m.k_01, 4),
            "lyapunov_per_s": None if m.lyapunov is None else round(m.lyapunov, 3), "decided_by": m.decided_by}


def analyse_case(result: np.ndarray, n_balls: int, transient: float, prefix: str = "RotorBearing.",
                 speed_column: str = "MotorLoad.omega", unbalance: float = 0.0,
                 lyapunov: float | None = None) -> CaseAnalysis:
    """Everything the report and the figure need, from one coupled result
    (``lyapunov``, when known, decides between quasi-periodic and chaotic)."""
    col = lambda name: result[prefix + name]
    t = result["time"]
    omega = result[speed_column]
    settled = t >= t[0] + transient
    f_rot = float(np.mean(omega[settled])) / (2 * math.pi)
    f_vc = float(np.mean(col("f_vc")[settled]))
    x, y, vx, vy = col("x"), col("y"), col("vx"), col("vy")
    spec_x, spec_y = (an.amplitude_spectrum(t, s, transient, pad=4) for s in (x, y))
    rev = an.poincare_section(t, x, y, vx, vy, col("rotor_angle"), 2 * math.pi, omega, transient)
    cage_rate = 2 * math.pi * col("f_vc") / n_balls     # f_vc = N * cage speed / 2 pi
    vc = an.poincare_section(t, x, y, vx, vy, col("cage_angle"), 2 * math.pi / n_balls, cage_rate, transient)
    size = max(np.ptp(x[settled]), np.ptp(y[settled]))
    return CaseAnalysis(
        n_balls, f_rot * 60.0, unbalance, transient, t, x, y, vx, vy, f_rot, f_vc, spec_x, spec_y,
        an.find_peaks(spec_x, f_rot, f_vc), an.find_peaks(spec_y, f_rot, f_vc), rev, vc,
        an.classify(np.c_[rev.x, rev.y], size, lyapunov=lyapunov),
        an.classify(np.c_[vc.x, vc.y], size, lyapunov=lyapunov))


def case_lyapunov(n_balls: int, unbalance: float, transient: float, params=None) -> float:
    """The case's largest Lyapunov exponent [1/s]: at constant speed the coupled
    system is the RotorBearing with the same unbalance inside (shown by the
    coupling tests), so the core computes it (with ``params``, when given, in
    place of the paper's)."""
    import rotorbearing as rb
    from rotorbearing.analysis.lyapunov import rotor_lyapunov
    if params is None:
        params = rb.RotorBearingParameters(n_balls=n_balls, unbalance=unbalance, omega=SPEED_RPM * rb.RPM)
    return rotor_lyapunov(params, transient=transient, measure=2.0)


CASE_COLUMNS = tuple(f"RotorBearing.{v}" for v in ("x", "y", "vx", "vy", "rotor_angle", "cage_angle", "f_vc")) \
    + ("MotorLoad.omega",)


def core_case_result(params, stop_time: float = STOP_TIME, step: float = 1e-4) -> np.ndarray:
    """A case run by the core kernel, laid out as the coupled system's result.

    With a balanced rotor at constant speed the coupled system (MotorLoad
    holding its speed, Unbalance giving no force) is the RotorBearing alone:
    the RotorBearing FMU steps the same kernel with the same inputs, so x, y,
    their velocities and the angles agree bit for bit (a test checks it), and
    its f_vc output is ``varying_compliance_frequency`` at the speed."""
    import rotorbearing as rb
    if params.unbalance != 0.0:
        raise UserError("core_case_result is for a balanced rotor (unbalance = 0)")
    run = rb.simulate(params, stop_time=stop_time, output_interval=step)
    result = np.empty(len(run), dtype=[("time", "f8")] + [(c, "f8") for c in CASE_COLUMNS])
    result["time"] = run["time"]
    for name in ("x", "y", "vx", "vy", "rotor_angle", "cage_angle"):
        result[f"RotorBearing.{name}"] = run[name]
    result["RotorBearing.f_vc"] = rb.varying_compliance_frequency(params.omega, params.n_balls,
                                                                   params.inner_race_radius, params.outer_race_radius)
    result["MotorLoad.omega"] = params.omega
    return result
