"""The system engineer's job: the coupled system through a compressor speed
profile at a system-level communication step, and what the bearing costs
and how it fares over the cycle (vibration level, contact stress, friction
power and energy, rating lives, the lubricant film and the operating
clearance).

The profile (CSV columns ``time_s``, ``speed_rpm`` and, optional,
``oil_temperature_c``, ``inner_ring_temperature_c``,
``outer_ring_temperature_c``, ``viscosity_factor``, linearly interpolated)
drives MotorLoad's ``speed_command`` and RotorBearing's temperature and
dilution inputs; the bearing's friction torque feeds back to the drive.  A
column left out holds the bearing at its reference temperature (20 degC)
and undiluted.

The built-in default is a 60 s cycle: a start from rest, a pull-down at
8000 rpm, then modulation between 4000 and 6000 rpm, with a cold start that
warms up (see THERMAL_HISTORY).
"""
from __future__ import annotations

import argparse
import csv
import io
import json
import math
import time
from pathlib import Path

import numpy as np

from rotorbearing import RPM
from rotorbearing.bearing.interval_outputs import ENVELOPE_OUTPUTS, OUTPUTS
from rotorbearing.bearing.limits import TEMPERATURE_RANGE, VISCOSITY_FACTOR_RANGE

from harness.engine.run import ENGINES
from harness.errors import UserError
from harness.files import atomic_write
from harness.methods.cli_options import ENGINE_HELP, NATIVE_HELP

#: (time [s], speed [rpm]) of the built-in cycle
DEFAULT_PROFILE = ((0.0, 0.0), (4.0, 8000.0), (25.0, 8000.0), (28.0, 5000.0), (33.0, 6000.0), (38.0, 4000.0),
                   (43.0, 6000.0), (48.0, 4500.0), (53.0, 5500.0), (60.0, 5500.0))
DEFAULT_STEP = 1e-2
MAX_RPM = 30000.0
KELVIN = 273.15
#: the profile's columns: time and speed, then the bearing's conditions (optional in a CSV)
COLUMNS = ("time_s", "speed_rpm", "oil_temperature_c", "inner_ring_temperature_c", "outer_ring_temperature_c",
           "viscosity_factor")
#: a condition column left out: the reference temperature, no refrigerant dissolved
CONDITION_DEFAULTS = (20.0, 20.0, 20.0, 1.0)
#: the RotorBearing inputs the condition columns drive (temperatures in K)
CONDITION_INPUTS = ("oil_temperature", "inner_ring_temperature", "outer_ring_temperature", "viscosity_factor")
#: The built-in cycle's thermal history, illustrative (no measured e-compressor warm-up is at hand to
#: quote): a cold start at -20 degC whose oil warms toward 90 degC with a 20 s time constant (a real
#: warm-up takes minutes; the 60 s cycle is compressed to cross the envelope), the inner ring on the
#: rotor 10 K above the outer ring in the housing once warm (the motor's rotor heats the shaft; 5 to
#: 10 K is the difference bearing catalogues assume when they choose a clearance), and the dilution
#: easing as the warm oil releases refrigerant: the mixture's viscosity from 0.4 of the pure oil's
#: cold to 0.85 warm.
THERMAL_HISTORY = {"start_c": -20.0, "warm_c": 90.0, "time_constant_s": 20.0, "inner_above_outer_k": 10.0,
                   "dilution_cold": 0.4, "dilution_warm": 0.85}
#: min_lambda is the least lambda while running, above this share of the profile's top speed (a start
#: from rest passes through lambda = 0, where no film can build up)
RUNNING_SHARE = 0.1
#: the oil of the drive cycle: ISO VG 68, the viscosity grade of e-compressor POE oils (68 mm^2/s at 40 degC,
#: 8.5 at 100 degC) [m^2/s]
CYCLE_OIL = (68e-6, 8.5e-6)
#: recorded per communication step (besides the speed)
RECORDED = ([f"RotorBearing.{name}" for name in OUTPUTS + ENVELOPE_OUTPUTS]
            + ["RotorBearing.operating_clearance", "RotorBearing.operating_viscosity", "MotorLoad.omega",
               "MotorLoad.torque"])


def default_profile() -> np.ndarray:
    """The built-in cycle with its thermal history, on a 0.5 s grid (the columns of COLUMNS)."""
    h = THERMAL_HISTORY
    t = np.arange(0.0, DEFAULT_PROFILE[-1][0] + 0.25, 0.5)
    speed = np.interp(t, *np.array(DEFAULT_PROFILE).T)
    warmed = 1.0 - np.exp(-t / h["time_constant_s"])
    oil = h["start_c"] + (h["warm_c"] - h["start_c"]) * warmed
    inner = oil + 0.5 * h["inner_above_outer_k"] * warmed
    outer = oil - 0.5 * h["inner_above_outer_k"] * warmed
    dilution = h["dilution_cold"] + (h["dilution_warm"] - h["dilution_cold"]) * warmed
    return np.column_stack([t, speed, oil, inner, outer, dilution])


def read_profile(path) -> np.ndarray:
    """(n, 6) array of the columns of COLUMNS from a CSV with columns time_s, speed_rpm and,
    optional, the bearing's conditions (each left out holds its default)."""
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
    present = [name for name in COLUMNS if name in rows[0]]
    values = []
    for line, row in enumerate(rows, start=2):
        try:
            given = {name: float(row[name]) for name in present}
        except (TypeError, ValueError):
            raise UserError(f"profile {path}, line {line}: " + ", ".join(f"{n} = {row[n]!r}" for n in present)
                            + " are not all numbers") from None
        values.append([given.get(name, default) for name, default in zip(COLUMNS, (0.0, 0.0) + CONDITION_DEFAULTS)])
    return check_profile(np.array(values), str(path))


def check_profile(profile: np.ndarray, where: str = "profile") -> np.ndarray:
    """The profile as (n, 6) columns of COLUMNS; a (n, 2) one of time and speed gets the default conditions."""
    profile = np.asarray(profile, dtype=float)
    if profile.ndim != 2 or profile.shape[1] not in (2, len(COLUMNS)) or len(profile) < 2:
        raise UserError(f"{where}: needs at least two points (time_s, speed_rpm)")
    if profile.shape[1] == 2:
        profile = np.column_stack([profile, np.tile(CONDITION_DEFAULTS, (len(profile), 1))])
    t, n = profile[:, 0], profile[:, 1]
    if not np.all(np.isfinite(profile)):
        raise UserError(f"{where}: every value must be a finite number")
    if t[0] != 0.0:
        raise UserError(f"{where}: time_s must start at 0, not {t[0]!r}")
    bad = np.flatnonzero(np.diff(t) <= 0.0)
    if bad.size:
        raise UserError(f"{where}: time_s must increase; {t[bad[0] + 1]!r} s follows {t[bad[0]]!r} s")
    if np.any(np.abs(n) > MAX_RPM):
        worst = float(n[np.argmax(np.abs(n))])
        raise UserError(f"{where}: speed_rpm = {worst!r} is not allowed: must be within ±{MAX_RPM:g} rpm")
    lo, hi = (limit - KELVIN for limit in TEMPERATURE_RANGE)
    for column, name in zip(profile[:, 2:5].T, COLUMNS[2:5]):
        outside = np.flatnonzero((column < lo) | (column > hi))
        if outside.size:
            raise UserError(f"{where}: {name} = {float(column[outside[0]])!r} is not allowed: must be in "
                            f"[{lo:g}, {hi:g}] degC")
    factor = profile[:, 5]
    outside = np.flatnonzero((factor < VISCOSITY_FACTOR_RANGE[0]) | (factor > VISCOSITY_FACTOR_RANGE[1]))
    if outside.size:
        raise UserError(f"{where}: viscosity_factor = {float(factor[outside[0]])!r} is not allowed: must be in "
                        f"[{VISCOSITY_FACTOR_RANGE[0]:g}, {VISCOSITY_FACTOR_RANGE[1]:g}]")
    return profile


def run_drive_cycle(out, profile=None, step: float = DEFAULT_STEP, balance_grade: float = 2.5, n_balls: int = 11,
                    progress: bool = True, native: bool = False, figure: bool = True,
                    viscosity_40: float = CYCLE_OIL[0], viscosity_100: float = CYCLE_OIL[1],
                    engine: str = "harness", fidelity: int = 0) -> dict:
    """Run the cycle; write drive_cycle.csv, drive_cycle.json, drive_cycle.png into ``out``.
    The oil's viscosity follows its curve through ``viscosity_40`` and ``viscosity_100`` [m^2/s]
    at the profile's oil temperature (both 0: RotorBearing's lubricant_viscosity holds).
    ``engine`` is one of ``harness.ENGINES``; ``fidelity`` RotorBearing's (1: quasi-static, the cycle's
    friction and lives without the balls' dynamics)."""
    from harness.engine.run import simulate
    profile = check_profile(default_profile() if profile is None else profile)
    if not (math.isfinite(step) and 1e-5 <= step <= 0.1):
        raise UserError(f"step = {step!r} is not allowed: must be in [1e-05, 0.1] [s]")
    duration = float(profile[-1, 0])
    if duration < 2 * step:
        raise UserError(f"the profile lasts {duration:g} s: at least two steps of {step:g} s are needed")
    times, speeds = profile[:, 0], profile[:, 1] * RPM

    def command(t):
        return float(np.interp(t, times, speeds))

    def follows(column, offset):
        return lambda t: float(np.interp(t, times, profile[:, column])) + offset

    conditions = {f"RotorBearing.{name}": follows(2 + i, KELVIN if i < 3 else 0.0)
                  for i, name in enumerate(CONDITION_INPUTS)}
    top = float(np.max(np.abs(profile[:, 1]))) or 1.0
    if fidelity not in (0, 1):
        raise UserError(f"fidelity = {fidelity!r} is not allowed: must be 0 (the balls' dynamics) or 1 (quasi-static)")
    parameters = {"MotorLoad.use_speed_command": 1, "RotorBearing.n_balls": n_balls, "RotorBearing.fidelity": fidelity,
                  "Unbalance.balance_grade": balance_grade, "Unbalance.service_speed_rpm": top,
                  "RotorBearing.viscosity_40": viscosity_40, "RotorBearing.viscosity_100": viscosity_100}
    from harness.engine.system import default_ssp
    default_ssp(native=native)        # built before the clock starts
    start = time.perf_counter()
    result = simulate(stop_time=duration, step=step, parameters=parameters, outputs=RECORDED,
                      progress=progress, native=native, inputs={"MotorLoad.speed_command": command, **conditions},
                      engine=engine)
    wall = time.perf_counter() - start
    table = _table(result)
    summary = _summary(table, duration, step, wall, balance_grade, n_balls, native)
    summary["fidelity"] = fidelity
    summary["viscosity_40_m2_s"], summary["viscosity_100_m2_s"] = viscosity_40, viscosity_100
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    _write_csv(table, out / "drive_cycle.csv")
    atomic_write(out / "drive_cycle.json", lambda f: f.write(json.dumps(summary, indent=2).encode()))
    if figure:
        from harness.analysis.figures import close
        close(drive_cycle_figure(table, profile, out / "drive_cycle.png"))
    return summary


def _table(result) -> dict[str, np.ndarray]:
    table = {"time_s": result["time"], "speed_rpm": result["MotorLoad.omega"] / RPM,
             "motor_torque_nm": result["MotorLoad.torque"]}
    units = {"x_mean": "m", "y_mean": "m", "x_p2p": "m", "y_p2p": "m", "displacement_rms": "m",
             "acceleration_rms": "m_s2", "max_ball_load_peak": "n", "max_contact_pressure": "pa",
             "friction_torque": "nm", "power_loss": "w", "energy_loss": "j", "l10_life": "h",
             "friction_torque_step": "nm",
             "operating_clearance": "m", "operating_viscosity": "m2_s", "film_thickness": "m", "lambda_ratio": "1",
             "viscosity_ratio": "1", "life_modification_factor": "1", "l10m_life": "h", "minimum_load_ratio": "1",
             "l10r_life": "h", "l10rm_life": "h"}
    for name in OUTPUTS + ("operating_clearance", "operating_viscosity") + ENVELOPE_OUTPUTS:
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
    atomic_write(path, write)


def _summary(table, duration, step, wall, balance_grade, n_balls, native) -> dict:
    stepping = table["time_s"] > 0.0          # the first row is the initial state, before any interval
    power = table["power_loss_w"][stepping]
    running = stepping & (np.abs(table["speed_rpm"]) > RUNNING_SHARE * np.abs(table["speed_rpm"]).max())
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
            "min_lambda": float(table["lambda_ratio_1"][running].min()),
            "time_lambda_below_1_s": float(np.count_nonzero(table["lambda_ratio_1"][stepping] < 1.0) * step),
            "min_operating_clearance_um": float(table["operating_clearance_m"].min() * 1e6),
            "l10m_life_h": float(table["l10m_life_h"][-1]),
            "l10r_life_h": float(table["l10r_life_h"][-1]),
            "l10rm_life_h": float(table["l10rm_life_h"][-1]),
            "time_below_minimum_load_s": float(np.count_nonzero(table["minimum_load_ratio_1"][stepping] < 1.0) * step),
            "wall_time_s": wall, "real_time_factor": duration / wall}


# -- the command line: ``python -m harness drive-cycle`` ------------------------------------------

COMMAND = "drive-cycle"


def add_parser(commands) -> argparse.ArgumentParser:
    """The sub-command's parser, its options the study's keyword arguments."""
    cycle = commands.add_parser(COMMAND, help="the coupled system through a compressor speed profile: "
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
    cycle.add_argument("--step", dest="step", type=float, default=DEFAULT_STEP,
                       help=f"communication step [s] (default {DEFAULT_STEP:g})")
    cycle.add_argument("--balance-grade", dest="balance_grade", type=float, default=2.5,
                       help="the rotor's ISO 21940-11 balance grade G [mm/s] at the profile's top speed "
                            "(default 2.5)")
    cycle.add_argument("--n-balls", dest="n_balls", type=int, default=11, help="number of balls (default 11)")
    cycle.add_argument("--out", dest="out", type=Path, default=Path("out/cycle"), help="output folder")
    cycle.add_argument("--quiet", dest="quiet", action="store_true", help="no progress display")
    cycle.add_argument("--native", dest="native", action="store_true", help=NATIVE_HELP)
    cycle.add_argument("--engine", dest="engine", choices=ENGINES, default="harness", help=ENGINE_HELP)
    cycle.add_argument("--fidelity", dest="fidelity", type=int, choices=(0, 1), default=0,
                       help="RotorBearing's fidelity: 0 the balls' dynamics (default), 1 quasi-static (the friction "
                            "and lives without the vibration, for long cycles at steps up to 0.1 s)")
    cycle.set_defaults(run=run)
    return cycle


def run(args) -> int:
    """The command's work, printed."""
    profile = read_profile(args.profile) if args.profile is not None else None
    s = run_drive_cycle(args.out, profile=profile, step=args.step, balance_grade=args.balance_grade,
                        n_balls=args.n_balls, progress=not args.quiet, native=args.native,
                        viscosity_40=args.viscosity_40, viscosity_100=args.viscosity_100, engine=args.engine,
                        fidelity=args.fidelity)
    print(f"drive cycle of {s['duration_s']:g} s: friction energy {s['energy_loss_j']:.1f} J (mean "
          f"{s['mean_power_loss_w']:.2f} W), vibration up to {s['max_displacement_rms_um']:.3f} µm rms, contact "
          f"pressure up to {s['max_contact_pressure_mpa']:.0f} MPa, L10 {s['l10_life_h']:.3g} h, L10m "
          f"{s['l10m_life_h']:.3g} h, L10r {s['l10r_life_h']:.3g} h, L10rm {s['l10rm_life_h']:.3g} h; least lambda {s['min_lambda']:.2f}, least operating clearance "
          f"{s['min_operating_clearance_um']:.2f} µm, {s['time_below_minimum_load_s']:g} s below the minimum load; "
          f"{s['real_time_factor']:.0f}x real time")
    print(f"wrote {args.out}/drive_cycle.csv, drive_cycle.json, drive_cycle.png")
    return 0


def drive_cycle_figure(table, profile, filename=None):
    """Speed and oil temperature, vibration level, friction power, operating clearance, the
    lubricant film (lambda and kappa) and the rating lives over a drive cycle, one panel each,
    sharing the time axis."""
    from harness.analysis.figures import UM, plt, save_figure
    t = table["time_s"]
    after = t > 0.0
    fig, axes = plt.subplots(6, 1, figsize=(11, 13.5), sharex=True, constrained_layout=True)
    ax = axes[0]
    ax.plot(profile[:, 0], profile[:, 1], color="0.6", lw=2.5, label="profile (speed command)")
    ax.plot(t, table["speed_rpm"], color="C0", lw=1.0, label="rotor speed")
    ax.set_ylabel("speed [rpm]")
    ax.legend(loc="lower right", fontsize=8)
    twin = ax.twinx()
    twin.plot(profile[:, 0], profile[:, 2], color="C3", lw=1.0, ls="--")
    twin.set_ylabel("oil temperature [°C]", color="C3")
    ax = axes[1]
    ax.plot(t[after], table["displacement_rms_m"][after] * UM, color="C1", lw=0.9, label="displacement rms")
    ax.set_ylabel("displacement rms [µm]", color="C1")
    twin = ax.twinx()
    twin.plot(t[after], table["acceleration_rms_m_s2"][after], color="C2", lw=0.7, alpha=0.8)
    twin.set_ylabel("acceleration rms [m/s²]", color="C2")
    ax.set_title("vibration level over each communication step", fontsize=9, loc="left")
    ax = axes[2]
    ax.plot(t[after], table["power_loss_w"][after], color="C3", lw=1.0)
    ax.set_ylabel("friction power [W]")
    energy = table["energy_loss_j"][-1]
    ax.set_title(f"bearing friction (Palmgren): {energy:.0f} J over the cycle", fontsize=9, loc="left")
    ax = axes[3]
    clearance = table["operating_clearance_m"] * UM
    ax.plot(t, clearance, color="C5", lw=1.2)
    ax.axhline(0.0, color="0.4", lw=0.8, ls=":")
    ax.set_ylabel("operating clearance [µm]")
    ax.set_title(f"radial clearance at the ring temperatures (below 0: a preload); least {clearance.min():.2f} µm",
                 fontsize=9, loc="left")
    ax = axes[4]
    ax.semilogy(t[after], table["lambda_ratio_1"][after], color="C0", lw=1.0, label="λ = film / roughness")
    ax.semilogy(t[after], table["viscosity_ratio_1"][after], color="C6", lw=1.0, label="κ = ν / ν1 (ISO 281)")
    for level in (1.0, 3.0):
        ax.axhline(level, color="0.5", lw=0.6, ls=":")
    ax.set_ylabel("λ, κ")
    ax.legend(loc="upper left", fontsize=8)
    running = after & (np.abs(table["speed_rpm"]) > 0.1 * np.abs(table["speed_rpm"]).max())
    ax.set_title(f"lubricant film (Hamrock–Dowson) at the most loaded ball: least λ running "
                 f"{table['lambda_ratio_1'][running].min():.2f} (below 1 boundary, 1–3 mixed lubrication)",
                 fontsize=9, loc="left")
    ax = axes[5]
    ax.semilogy(t[after], table["l10_life_h"][after], color="C4", lw=1.0, label="L10 (basic)")
    ax.semilogy(t[after], table["l10m_life_h"][after], color="C8", lw=1.0, label="L10m (a_ISO, modified)")
    ax.semilogy(t[after], table["l10r_life_h"][after], color="C4", lw=1.0, ls="--",
                label="L10r (ISO/TS 16281, from the ball loads)")
    ax.semilogy(t[after], table["l10rm_life_h"][after], color="C8", lw=1.0, ls="--", label="L10rm (a_ISO)")
    ax.set_ylabel("life so far [h]")
    ax.set_xlabel("time [s]")
    ax.legend(loc="upper right", fontsize=8, ncol=2)
    ax.set_title(f"rating lives from the history so far: L10 {table['l10_life_h'][-1]:.3g} h, L10m "
                 f"{table['l10m_life_h'][-1]:.3g} h (ISO 281); L10r {table['l10r_life_h'][-1]:.3g} h, L10rm "
                 f"{table['l10rm_life_h'][-1]:.3g} h (ISO/TS 16281) at the end", fontsize=9, loc="left")
    for a in axes:
        a.grid(alpha=0.3)
    if filename is not None:
        save_figure(fig, filename)
    return fig
