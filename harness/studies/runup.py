"""A motor run-up through the coupled system, and its spectrogram with the
order lines: 1x, f_vc, 2 f_vc and the bearing's FTF, BPFO, BPFI, BSF."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from harness.errors import UserError
from harness.files import atomic_write
from harness.engine.results import write_results


def run_runup(out, start_rpm: float = 0.0, end_rpm: float = 12000.0, duration: float = 4.0, n_balls: int = 11,
              unbalance: float = 1e-6, step: float = 1e-4, window: float = 0.1, progress: bool = True,
              native: bool = False) -> dict:
    from scipy.signal import spectrogram

    from harness.engine.run import simulate
    if not (math.isfinite(duration) and duration > 0):
        raise UserError(f"duration = {duration!r} is not allowed: must be > 0 [s]")
    if not (math.isfinite(window) and 20 * step <= window <= duration / 4):
        raise UserError(f"window = {window!r} is not allowed: must be in [{20 * step:g}, duration/4] [s]")
    lead = 0.05                     # hold the start speed briefly, then ramp
    parameters = {"MotorLoad.speed_start_rpm": start_rpm, "MotorLoad.speed_end_rpm": end_rpm,
                  "MotorLoad.ramp_start": lead, "MotorLoad.ramp_time": duration,
                  "RotorBearing.n_balls": n_balls, "Unbalance.unbalance": unbalance}
    outputs = ["RotorBearing.x", "RotorBearing.y", "MotorLoad.omega", "RotorBearing.f_vc"]
    result = simulate(stop_time=lead + duration, step=step, parameters=parameters, outputs=outputs, progress=progress,
                      native=native)
    out = Path(out)
    write_results(result, out)
    t, x, omega = result["time"], result["RotorBearing.x"], result["MotorLoad.omega"]
    per = int(round(window / step))
    f, centres, power = spectrogram(x - x.mean(), fs=1.0 / step, window="hann", nperseg=per,
                                    noverlap=per * 3 // 4, scaling="spectrum", mode="magnitude")
    amplitude = 2.0 * power                   # one-sided amplitude of a sine, Hann-corrected by scipy
    speed_rpm = np.interp(centres + t[0], t, omega) * 60 / (2 * math.pi)
    atomic_write(out / "runup.npz", lambda fh: np.savez(fh, frequency_hz=f, speed_rpm=speed_rpm, time_s=centres + t[0],
                                                   amplitude_m=amplitude))
    from harness.analysis.figures import close, runup_figure, save_figure
    fig = runup_figure(f, speed_rpm, amplitude, n_balls)
    save_figure(fig, out / "runup.png")
    close(fig)
    return {"rows": len(result), "segments": len(centres), "speed_rpm": (float(speed_rpm[0]), float(speed_rpm[-1]))}
