"""The system engineer's job: the coupled system through a compressor speed
profile at a system-level communication step, and what the bearing costs
and how it fares over the cycle (vibration level, contact stress, friction
power and energy, rating life).

The profile (CSV columns ``time_s``, ``speed_rpm``, linearly interpolated)
drives MotorLoad's ``speed_command``; the bearing's friction torque feeds back
to the drive.  The built-in default is a 60 s cycle: a start from rest, a
pull-down at 8000 rpm, then modulation between 4000 and 6000 rpm.
"""
from __future__ import annotations

import csv
import io
import json
import math
import time
from pathlib import Path

import numpy as np

from rotorbearing import RPM
from rotorbearing.interval import OUTPUTS

from .errors import UserError
from .results import _atomic

#: (time [s], speed [rpm]) of the built-in cycle
DEFAULT_PROFILE = ((0.0, 0.0), (4.0, 8000.0), (25.0, 8000.0), (28.0, 5000.0), (33.0, 6000.0), (38.0, 4000.0),
                   (43.0, 6000.0), (48.0, 4500.0), (53.0, 5500.0), (60.0, 5500.0))
DEFAULT_STEP = 1e-2
MAX_RPM = 30000.0
#: recorded per communication step (besides the speed)
RECORDED = [f"RotorBearing.{name}" for name in OUTPUTS] + ["MotorLoad.omega", "MotorLoad.torque"]


def read_profile(path) -> np.ndarray:
    """(n, 2) array of time [s], speed [rpm] from a CSV with columns time_s, speed_rpm."""
    path = Path(path)
    if not path.is_file():
        raise UserError(f"profile {str(path)!r} does not exist")
    try:
        rows = list(csv.DictReader(io.StringIO(path.read_text(encoding="utf-8-sig"))))
    except (OSError, UnicodeDecodeError, csv.Error) as error:
        raise UserError(f"profile {path}: cannot be read as CSV: {error}") from None
    if not rows or not {"time_s", "speed_rpm"} <= set(rows[0]):
        raise UserError(f"profile {path}: needs the columns time_s and speed_rpm (found "
                        f"{', '.join(rows[0]) if rows else 'no rows'})")
    values = []
    for line, row in enumerate(rows, start=2):
        try:
            t, n = float(row["time_s"]), float(row["speed_rpm"])
        except (TypeError, ValueError):
            raise UserError(f"profile {path}, line {line}: time_s = {row['time_s']!r}, speed_rpm = "
                            f"{row['speed_rpm']!r} are not both numbers") from None
        values.append((t, n))
    return check_profile(np.array(values), str(path))


def check_profile(profile: np.ndarray, where: str = "profile") -> np.ndarray:
    profile = np.asarray(profile, dtype=float)
    if profile.ndim != 2 or profile.shape[1] != 2 or len(profile) < 2:
        raise UserError(f"{where}: needs at least two points (time_s, speed_rpm)")
    t, n = profile[:, 0], profile[:, 1]
    if not np.all(np.isfinite(profile)):
        raise UserError(f"{where}: every time_s and speed_rpm must be a finite number")
    if t[0] != 0.0:
        raise UserError(f"{where}: time_s must start at 0, not {t[0]!r}")
    bad = np.flatnonzero(np.diff(t) <= 0.0)
    if bad.size:
        raise UserError(f"{where}: time_s must increase; {t[bad[0] + 1]!r} s follows {t[bad[0]]!r} s")
    if np.any(np.abs(n) > MAX_RPM):
        worst = float(n[np.argmax(np.abs(n))])
        raise UserError(f"{where}: speed_rpm = {worst!r} is not allowed: must be within ±{MAX_RPM:g} rpm")
    return profile


def run_drive_cycle(out, profile=None, step: float = DEFAULT_STEP, balance_grade: float = 2.5, n_balls: int = 11,
                    progress: bool = True, native: bool = False, figure: bool = True) -> dict:
    """Run the cycle; write drive_cycle.csv, drive_cycle.json, drive_cycle.png into ``out``."""
    from . import simulate
    profile = check_profile(np.array(DEFAULT_PROFILE) if profile is None else profile)
    if not (math.isfinite(step) and 1e-5 <= step <= 0.1):
        raise UserError(f"step = {step!r} is not allowed: must be in [1e-05, 0.1] [s]")
    duration = float(profile[-1, 0])
    if duration < 2 * step:
        raise UserError(f"the profile lasts {duration:g} s: at least two steps of {step:g} s are needed")
    times, speeds = profile[:, 0], profile[:, 1] * RPM

    def command(t):
        return float(np.interp(t, times, speeds))

    top = float(np.max(np.abs(profile[:, 1]))) or 1.0
    parameters = {"MotorLoad.use_speed_command": 1, "RotorBearing.n_balls": n_balls,
                  "Unbalance.balance_grade": balance_grade, "Unbalance.service_speed_rpm": top}
    from .system import default_ssp
    default_ssp(native=native)        # built before the clock starts
    start = time.perf_counter()
    result = simulate(stop_time=duration, step=step, parameters=parameters, outputs=RECORDED,
                      progress=progress, native=native, inputs={"MotorLoad.speed_command": command})
    wall = time.perf_counter() - start
    table = _table(result)
    summary = _summary(table, duration, step, wall, balance_grade, n_balls, native)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    _write_csv(table, out / "drive_cycle.csv")
    _atomic(out / "drive_cycle.json", lambda f: f.write(json.dumps(summary, indent=2).encode()))
    if figure:
        from .figures import close, drive_cycle_figure
        close(drive_cycle_figure(table, profile, out / "drive_cycle.png"))
    return summary


def _table(result) -> dict[str, np.ndarray]:
    table = {"time_s": result["time"], "speed_rpm": result["MotorLoad.omega"] / RPM,
             "motor_torque_nm": result["MotorLoad.torque"]}
    units = {"x_mean": "m", "y_mean": "m", "x_p2p": "m", "y_p2p": "m", "displacement_rms": "m",
             "acceleration_rms": "m_s2", "max_ball_load_peak": "n", "max_contact_pressure": "pa",
             "friction_torque": "nm", "power_loss": "w", "energy_loss": "j", "l10_life": "h"}
    for name in OUTPUTS:
        table[f"{name}_{units[name]}"] = result[f"RotorBearing.{name}"]
    return table


def _write_csv(table, path):
    names = list(table)
    rows = np.column_stack([table[n] for n in names])

    def write(f):
        text = io.StringIO()
        text.write(",".join(names) + "\n")
        np.savetxt(text, rows, delimiter=",", fmt="%.10g")
        f.write(text.getvalue().encode())
    _atomic(path, write)


def _summary(table, duration, step, wall, balance_grade, n_balls, native) -> dict:
    stepping = table["time_s"] > 0.0          # the first row is the initial state, before any interval
    power = table["power_loss_w"][stepping]
    return {"duration_s": duration, "step_s": step, "n_balls": n_balls, "balance_grade_mm_s": balance_grade,
            "native": native,
            "energy_loss_j": float(table["energy_loss_j"][-1]),
            "mean_power_loss_w": float(power.mean()),
            "max_power_loss_w": float(power.max()),
            "max_displacement_rms_um": float(table["displacement_rms_m"][stepping].max() * 1e6),
            "max_acceleration_rms_m_s2": float(table["acceleration_rms_m_s2"][stepping].max()),
            "max_contact_pressure_mpa": float(table["max_contact_pressure_pa"].max() / 1e6),
            "max_ball_load_n": float(table["max_ball_load_peak_n"].max()),
            "l10_life_h": float(table["l10_life_h"][-1]),
            "wall_time_s": wall, "real_time_factor": duration / wall}
