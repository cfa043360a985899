"""The models a sweep can run, one entry each in MODELS: how a point's parameters become the
core's, how a point runs (the core kernel or the model's FMU), where its bearing stations are in
the run, and its largest Lyapunov exponent.

- ``rotor-bearing``: the paper's rotor on one bearing (``rotorbearing.RotorBearingParameters``,
  ``rotorbearing.simulate``, the RotorBearing FMU); one station, the rotor itself.
- ``two-bearing``: the rigid rotor on two bearings (``TwoBearingRotorParameters`` by flat name,
  ``bearing_a.radial_clearance``, ...; ``two_bearing_model.simulate``, the TwoBearingRotor FMU);
  a station at each bearing, its columns prefixed ``bearing_a.`` and ``bearing_b.``.

The names are those of ``harness simulate --model`` (``harness.engine.builtin_system.BY_MODEL``).
A point is a dict of parameter values by name plus ``speed_rpm`` (default 5500); a per-bearing
parameter keeps RotorBearing's name after its prefix, so ``n_balls`` takes whole numbers and
``contact_stiffness`` may be ``"geometry"`` (from Hertz theory) wherever they stand.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Callable

import numpy as np

DEFAULT_SPEED_RPM = 5500.0
DEFAULT_MODEL = "rotor-bearing"
#: the figures of each station in a sweep's row, then the rotor's
STATION_METRICS = ("mean_x_um", "p2p_x_um", "p2p_y_um", "dominant_f_hz", "motion_class")
ROTOR_METRICS = ("lyapunov",)


def field_of(name: str) -> str:
    """A parameter's RotorBearing field (``bearing_a.n_balls`` -> ``n_balls``)."""
    return name.rpartition(".")[2]


@dataclass(frozen=True)
class SweepModel:
    name: str
    fmu: str                                  # the FMU that runs a point with ``via_fmu``
    stations: tuple[str, ...]                 # the column prefixes of the bearing stations in a run
    parameter_names: Callable[[], list]       # every parameter a point may give (not speed_rpm)
    known: Callable[[], str]                  # those names, in words, for an error message
    build: Callable[[dict, float], object]    # (values by name, speed [rad/s]) -> the point's (validated) model
    speed: Callable[[object], float]          # the point's speed [rad/s]
    simulate: Callable                        # (point, stop_time, output_interval, state0) -> the run
    lyapunov: Callable                        # (point, transient, measure) -> 1/s
    fmu_values: Callable[[object], dict]      # the FMU's parameter and input start values of a point
    fmu_columns: tuple[str, ...]              # the FMU outputs a point's run records
    finish: Callable                          # (run, point) -> the run with each station's velocities

    @property
    def metrics(self) -> tuple[str, ...]:
        return tuple(f"{s}{m}" for s in self.stations for m in STATION_METRICS) + ROTOR_METRICS

    @property
    def text_metrics(self) -> tuple[str, ...]:
        return tuple(f"{s}motion_class" for s in self.stations)


def with_geometry_stiffness(values: dict, defaults) -> dict:
    """``values`` with each ``[prefix.]contact_stiffness = "geometry"`` computed from that bearing's ball
    diameter and race radii (given, or ``defaults``'): Hertz theory (``rotorbearing.bearing.hertz``)."""
    from rotorbearing.bearing.hertz import stiffness_for
    values = dict(values)
    for name, value in values.items():
        if field_of(name) == "contact_stiffness" and value == "geometry":
            prefix = name[:-len("contact_stiffness")]
            geometry = [values.get(prefix + f, getattr(defaults, f))
                        for f in ("ball_diameter", "inner_race_radius", "outer_race_radius")]
            values[name] = stiffness_for(*geometry)
    return values


# -- the rotor on one bearing -------------------------------------------------------------
def _rb_names() -> list:
    from rotorbearing.one_bearing.parameters import field_names
    return [n for n in field_names() if n != "omega"]


def _rb_build(values: dict, omega: float):
    import rotorbearing as rb
    return rb.RotorBearingParameters(**with_geometry_stiffness(values, rb.RotorBearingParameters()), omega=omega)


def _rb_simulate(params, stop_time, output_interval, state0=None):
    import rotorbearing as rb
    return rb.simulate(params, stop_time=stop_time, output_interval=output_interval, state0=state0)


def _rb_lyapunov(params, transient, measure):
    from rotorbearing.analysis.lyapunov import rotor_lyapunov
    return rotor_lyapunov(params, transient=transient, measure=measure)


def _rb_fmu_values(params) -> dict:
    return {f.name: getattr(params, f.name) for f in dataclasses.fields(params)}


# -- the rigid rotor on two bearings -------------------------------------------------------
@dataclass(frozen=True)
class TwoBearingPoint:
    """A two-bearing point: the rotor's parameters and its constant speed."""
    params: object            # rotorbearing.two_bearing.parameters.TwoBearingRotorParameters
    omega: float              # rad/s


def _tb_names() -> list:
    from rotorbearing.two_bearing.parameters import TwoBearingRotorParameters
    return list(TwoBearingRotorParameters().flat())


def _tb_known() -> str:
    from rotorbearing.two_bearing.parameters import BEARING_FIELDS, ROTOR_FIELDS
    return (f"speed_rpm, the rotor's {', '.join(ROTOR_FIELDS)}, and per bearing bearing_a.<name> and "
            f"bearing_b.<name> with <name> one of {', '.join(BEARING_FIELDS)}")


def _tb_build(values: dict, omega: float) -> TwoBearingPoint:
    from rotorbearing.two_bearing.parameters import TwoBearingRotorParameters, default_bearing
    return TwoBearingPoint(TwoBearingRotorParameters.from_flat(with_geometry_stiffness(values, default_bearing())),
                           omega)


def _tb_simulate(point: TwoBearingPoint, stop_time, output_interval, state0=None):
    from rotorbearing.two_bearing.model import TwoBearingInputs, simulate
    return simulate(point.params, stop_time=stop_time, output_interval=output_interval,
                    inputs=TwoBearingInputs(omega=point.omega), state0=state0)


def _tb_lyapunov(point: TwoBearingPoint, transient, measure):
    from rotorbearing.analysis.lyapunov import two_bearing_lyapunov
    from rotorbearing.two_bearing.model import TwoBearingInputs
    return two_bearing_lyapunov(point.params, TwoBearingInputs(omega=point.omega), transient=transient,
                                measure=measure)


def _tb_fmu_values(point: TwoBearingPoint) -> dict:
    return {**point.params.flat(), "omega": point.omega}


def _tb_finish(run, point: TwoBearingPoint):
    """The run with each station's velocity (vx + z tilt_rate_y, vy - z tilt_rate_x) beside its x and y."""
    from rotorbearing.two_bearing.parameters import BEARINGS
    p = point.params
    positions = dict(zip(BEARINGS, (p.bearing_a_position, p.bearing_b_position)))
    added = [(f"{b}.{v}", "f8") for b in BEARINGS for v in ("vx", "vy")]
    out = np.empty(len(run), dtype=run.dtype.descr + added)
    for name in run.dtype.names:
        out[name] = run[name]
    for b, z in positions.items():
        out[f"{b}.vx"] = run["vx"] + z * run["tilt_rate_y"]
        out[f"{b}.vy"] = run["vy"] - z * run["tilt_rate_x"]
    return out


_TB_STATIONS = ("bearing_a.", "bearing_b.")
MODELS = {m.name: m for m in (
    SweepModel("rotor-bearing", "RotorBearing", ("",), _rb_names, lambda: ", ".join(["speed_rpm"] + _rb_names()),
               _rb_build, lambda p: p.omega, _rb_simulate, _rb_lyapunov, _rb_fmu_values,
               ("x", "y", "vx", "vy", "rotor_angle", "cage_angle"), lambda run, point: run),
    SweepModel("two-bearing", "TwoBearingRotor", _TB_STATIONS, _tb_names, _tb_known, _tb_build,
               lambda p: p.omega, _tb_simulate, _tb_lyapunov, _tb_fmu_values,
               ("x", "y", "vx", "vy", "tilt_x", "tilt_y", "tilt_rate_x", "tilt_rate_y", "rotor_angle")
               + tuple(f"{s}{c}" for s in _TB_STATIONS for c in ("x", "y", "cage_angle")), _tb_finish),
)}


def sweep_model(name: str) -> SweepModel:
    """The model ``name`` (a key of MODELS), or a UserError that lists them."""
    from harness.errors import UserError
    if name not in MODELS:
        raise UserError(f"model = {name!r} is not allowed: must be one of {', '.join(MODELS)}")
    return MODELS[name]


def point_model(point: dict, model: str = DEFAULT_MODEL):
    """The core's (validated) parameters of a sweep point of ``model``: for rotor-bearing a
    RotorBearingParameters, for two-bearing a TwoBearingPoint."""
    from rotorbearing.units import RPM
    values = dict(point)
    speed = values.pop("speed_rpm", DEFAULT_SPEED_RPM)
    return sweep_model(model).build(values, speed * RPM)
