"""Bifurcation diagrams and response curves by continuation.

One branch is a sequence of constant-parameter runs, each starting from the
previous run's final state (rotor and cage angles included), swept up and
then down, so that coexisting solutions, jumps and hysteresis show.  The
branches (ball counts x directions) run in parallel on Dask.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from harness.errors import UserError
from harness.methods.sweep_store import check_samples, point_parameters


@dataclass(frozen=True)
class BranchSettings:
    settle: float = 0.3           # s run before sampling, at each value (after the first)
    first_settle: float = 1.0     # s before sampling at the branch's first value
    revolutions: int = 60         # revolutions sampled per value
    output_interval: float = 1e-4
    section: str = "revolution"   # or "ball-passage": once per varying-compliance period


def run_branch(name: str, values, base: dict, direction: str, settings: BranchSettings):
    """[(value, poincare_x [m] array, p2p_x, p2p_y, mean_x)] along ``values`` (continuation)."""
    import rotorbearing as rb
    from harness.analysis import signals as an
    ordered = list(values) if direction == "up" else list(values)[::-1]
    state, rows = None, []
    for i, value in enumerate(ordered):
        point = {**base, name: value}
        params = point_parameters(point)
        settle = settings.first_settle if i == 0 else settings.settle
        stop = branch_stop_time(params, settle, settings)
        r = rb.simulate(params, stop_time=stop, output_interval=settings.output_interval, state0=state)
        last = r[-1]
        state = [last["x"], last["y"], last["vx"], last["vy"], last["rotor_angle"], last["cage_angle"]]
        if "z" in r.dtype.names:           # the three-dimensional contact's axial motion goes on too
            state += [last["z"], last["vz"]]
        if settings.section == "revolution":
            angle, period, rate = r["rotor_angle"], 2 * math.pi, params.omega
        else:
            ratio = rb.cage_ratio(params.inner_race_radius, params.outer_race_radius)
            angle, period, rate = r["cage_angle"], 2 * math.pi / params.n_balls, params.omega * ratio
        sec = an.poincare_section(r["time"], r["x"], r["y"], r["vx"], r["vy"], angle, period,
                                  np.full(len(r), rate), transient=settle)
        settled = r["time"] >= settle
        rows.append((value, sec.x, float(np.ptp(r["x"][settled])), float(np.ptp(r["y"][settled])),
                     float(np.mean(r["x"][settled]))))
    return rows


def branch_stop_time(params, settle: float, settings: BranchSettings) -> float:
    """settle + the sampled revolutions at ``params``' speed; a standing rotor is
    refused (no revolutions, so no Poincaré section)."""
    f_rot = abs(params.omega) / (2 * math.pi)
    if f_rot == 0.0:
        raise UserError(f"speed_rpm = {params.speed_rpm!r} is not allowed in a bifurcation diagram: the Poincaré "
                        f"section samples the rotor once per revolution, and a standing rotor makes none")
    n = math.ceil((settle + settings.revolutions / f_rot) / settings.output_interval)
    check_samples(n, f"speed_rpm = {params.speed_rpm!r}: settling + {settings.revolutions} revolutions",
                  settings.output_interval)
    return n * settings.output_interval


# -- jumps of a response curve ---------------------------------------------------------
#: a change of the peak-to-peak by more than this factor between neighbouring values is a jump
JUMP_FACTOR = 1.5
#: up and down branches that differ by more than this (relative) hold two responses there
COEXIST_TOLERANCE = 0.1
#: a change between two peak-to-peaks that both lie below this [m] is no jump: a bearing whose every
#: ball stays loaded (a preload) vibrates at 1e-13 m, where the ratio of neighbours is a ripple's
#: (the paper's jumps are between responses of 0.04 to 1 um)
JUMP_FLOOR = 1e-12


@dataclass(frozen=True)
class Jump:
    direction: str           # the branch it was seen on: up or down
    before: float            # parameter value before and after the jump (in the branch's order)
    after: float
    p2p_x_um: tuple          # peak-to-peak of x before and after [µm]
    p2p_y_um: tuple

    @property
    def at(self) -> float:
        return 0.5 * (self.before + self.after)


def response_jumps(branches: dict, factor: float = JUMP_FACTOR) -> list[Jump]:
    """The jumps of ``{"up": rows, "down": rows}`` (rows as ``run_branch`` returns them, in the
    branch's order): where
    the peak-to-peak of x or y changes by more than ``factor`` from one value to the next (one of
    them above JUMP_FLOOR)."""
    jumps = []
    for direction, rows in branches.items():
        for a, b in zip(rows, rows[1:]):
            ratios = [max(a[k], b[k]) / max(min(a[k], b[k]), 1e-300) if max(a[k], b[k]) > JUMP_FLOOR else 1.0
                      for k in (2, 3)]
            if max(ratios) > factor:
                jumps.append(Jump(direction, float(a[0]), float(b[0]), (a[2] * 1e6, b[2] * 1e6),
                                  (a[3] * 1e6, b[3] * 1e6)))
    return jumps


def coexisting(branches: dict, value: float, tolerance: float = COEXIST_TOLERANCE) -> bool:
    """Whether the up and down branches hold different responses at ``value`` (one of their values)."""
    at = {d: next(r for r in rows if math.isclose(r[0], value, rel_tol=1e-12, abs_tol=1e-12))
          for d, rows in branches.items()}
    up, down = at["up"], at["down"]
    return any(abs(up[k] - down[k]) > tolerance * max(up[k], down[k]) and max(up[k], down[k]) > JUMP_FLOOR
               for k in (2, 3))


def continuation_values(value: float, span: float, step: float) -> list:
    """``value`` ± ``span`` in steps of ``step``, with exactly ``value`` in the middle."""
    count = int(round(2 * span / step)) + 1
    values = [value - span + k * step for k in range(count)]
    values[count // 2] = value            # exactly the value asked about
    return values


#: the modules whose code, besides the core's, determines a branch (see result_cache)
BRANCH_MODULES = ("harness.methods.continuation", "harness.analysis.signals", "harness.analysis.kernels",
                  "harness.methods.sweep_store")


def branch_key(name: str, values, base: dict, direction: str, settings: BranchSettings) -> str:
    from harness.methods import result_cache
    inputs = {"name": name, "values": list(values), "base": base, "direction": direction,
              "settings": dataclasses.asdict(settings)}
    return result_cache.key("branch", inputs, BRANCH_MODULES)


def cached_branch_rows(name: str, values, base: dict, direction: str, settings: BranchSettings):
    """``run_branch``'s rows from the result cache, or None when they are not there."""
    from harness.methods import result_cache
    ordered = list(values) if direction == "up" else list(values)[::-1]

    def check(payload):
        if len(payload) != len(ordered):
            raise ValueError("another number of values")
        rows = []
        for value, row in zip(ordered, payload):
            stored, section, p2p_x, p2p_y, mean_x = row
            figures = [float(v) for v in (stored, p2p_x, p2p_y, mean_x)]
            xs = np.array(section, dtype=float)
            if figures[0] != value or xs.ndim != 1 or not np.all(np.isfinite(xs)) \
                    or not all(map(math.isfinite, figures)) or min(figures[1:3]) < 0.0:
                raise ValueError("a row that run_branch cannot have written")
            rows.append((value, xs, *figures[1:]))
        return rows
    return result_cache.load("branch", branch_key(name, values, base, direction, settings), check)


def store_branch_rows(name: str, values, base: dict, direction: str, settings: BranchSettings, rows) -> None:
    from harness.methods import result_cache
    payload = [[float(r[0]), [float(x) for x in r[1]], r[2], r[3], r[4]] for r in rows]
    result_cache.store("branch", branch_key(name, values, base, direction, settings), payload)


def cached_branch(name: str, values, base: dict, direction: str, settings: BranchSettings):
    """``run_branch``, from the result cache when it holds these inputs (computed and kept there otherwise)."""
    rows = cached_branch_rows(name, values, base, direction, settings)
    if rows is None:
        rows = run_branch(name, values, base, direction, settings)
        store_branch_rows(name, values, base, direction, settings, rows)
    return rows


def branch_jumps(branches: dict, value: float, span: float, step: float, name: str = "speed_rpm") -> dict:
    """The jumps of the ``{"up": rows, "down": rows}`` continuation over ``value`` ± ``span``,
    the nearest one and whether two responses coexist at ``value``."""
    jumps = sorted(response_jumps(branches), key=lambda j: abs(j.at - value))
    return {"parameter": name, "value": value, "span": span, "step": step, "jumps": jumps,
            "nearest": jumps[0] if jumps else None, "coexisting": coexisting(branches, value)}


def jumps_near(n_balls: int, value: float, span: float, step: float, sets: dict | None = None,
               name: str = "speed_rpm", settings: BranchSettings | None = None) -> dict:
    """Continuation up and down over ``value`` ± ``span`` in steps of ``step`` for one ball
    count (in this process, each branch from the result cache when it holds it); the jumps
    found, the nearest one and whether two responses coexist at ``value``."""
    settings = settings or BranchSettings()
    values = continuation_values(value, span, step)
    base = {**(sets or {}), "n_balls": n_balls}
    branches = {d: cached_branch(name, values, base, d, settings) for d in ("up", "down")}
    return branch_jumps(branches, value, span, step, name)
