"""The parameters of the rigid rotor on two ball bearings (TwoBearingRotor), SI units, validated here.

The rotor's own parameters are fields of ``TwoBearingRotorParameters``; each bearing is a
``BallBearingParameters`` (``BEARING_FIELDS``: the contact, geometry, damping, friction, ratings,
faults and operating envelope), named outside with the prefix ``bearing_a.`` or ``bearing_b.``.

Defaults: the paper's rotor mass (1.2 kg) and bearing (NSK 6002, Table 1) at both stations,
40 mm either side of the centre of mass; the inertias are those of a solid steel cylinder of
that mass 80 mm long (49.4 mm across: I_p = m r^2/2, I_t = m (3 r^2 + L^2)/12), an estimate
of an e-compressor motor's rotor, not a measured one.  Each bearing's damping is half the
paper's 200 N.s/m, so that the rotor's total damping is the paper's.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

from ..bearing.parameters import FIELDS as BEARING_FIELDS, BallBearingParameters
from ..errors import ParameterError, check_fields
from ..stepping import MAX_SOLVER_STEPS_PER_STEP, STEP_LIMIT_RANGE
from ..units import RPM

BEARINGS = ("bearing_a", "bearing_b")
#: each bearing's damping by default: the rotor's total is the paper's 200 N.s/m
BEARING_DAMPING = 100.0
#: the smallest bearing spacing accepted [m]: closer, the rotor's tilt has next to no support
MIN_SPACING = 1e-3


def _meta(unit: str, doc: str) -> dict:
    return {"unit": unit, "doc": doc}


def default_bearing() -> BallBearingParameters:
    return BallBearingParameters(damping=BEARING_DAMPING)


_CYLINDER_RADIUS = math.sqrt(1.2 / (7850.0 * math.pi * 0.08))   # m: 1.2 kg of steel, 80 mm long


@dataclass(frozen=True)
class TwoBearingRotorParameters:
    """Rigid rotor, four degrees of freedom (x, y, tilt_x, tilt_y), on two deep-groove ball bearings."""

    rotor_mass: float = field(default=1.2, metadata=_meta("kg", "rotor mass m"))
    transverse_inertia: float = field(
        default=round(1.2 * (3.0 * _CYLINDER_RADIUS ** 2 + 0.08 ** 2) / 12.0, 6),
        metadata=_meta("kg.m2", "transverse moment of inertia I_t about the centre of mass"))
    polar_inertia: float = field(
        default=round(0.5 * 1.2 * _CYLINDER_RADIUS ** 2, 6),
        metadata=_meta("kg.m2", "polar moment of inertia I_p (the gyroscopic terms: I_p * omega)"))
    bearing_a_position: float = field(
        default=-0.04, metadata=_meta("m", "axial position of bearing a from the centre of mass (signed)"))
    bearing_b_position: float = field(
        default=0.04, metadata=_meta("m", "axial position of bearing b from the centre of mass (signed, greater "
                                          "than bearing a's)"))
    load_position: float = field(
        default=0.0, metadata=_meta("m", "axial position of radial_load and F_ext_x, F_ext_y"))
    radial_load: float = field(default=6.0, metadata=_meta("N", "constant radial load W along +x at load_position"))
    static_unbalance: float = field(
        default=0.0, metadata=_meta("kg.m", "static unbalance U_s (mass x eccentricity) at unbalance_position, at "
                                            "the rotor's zero angle; force U_s*omega^2"))
    unbalance_position: float = field(
        default=0.0, metadata=_meta("m", "axial position of static_unbalance and of the F_rot input"))
    couple_unbalance: float = field(
        default=0.0, metadata=_meta("kg.m2", "couple unbalance U_c (opposite unbalances times their axial "
                                             "distance); moment U_c*omega^2"))
    couple_unbalance_phase: float = field(
        default=0.0, metadata=_meta("rad", "angle of the couple unbalance's unbalance at +z from the rotor's zero"))
    solver_step: float = field(default=1e-5, metadata=_meta("s", "fixed RK4 step"))
    x_start: float = field(default=1e-6, metadata=_meta("m", "initial displacement of the centre along the load"))
    y_start: float = field(default=1e-6, metadata=_meta("m", "initial displacement of the centre across the load"))
    vx_start: float = field(default=0.0, metadata=_meta("m/s", "initial velocity of the centre along the load"))
    vy_start: float = field(default=0.0, metadata=_meta("m/s", "initial velocity of the centre across the load"))
    tilt_x_start: float = field(default=0.0, metadata=_meta("rad", "initial tilt about x"))
    tilt_y_start: float = field(default=0.0, metadata=_meta("rad", "initial tilt about y"))
    tilt_rate_x_start: float = field(default=0.0, metadata=_meta("rad/s", "initial tilt rate about x"))
    tilt_rate_y_start: float = field(default=0.0, metadata=_meta("rad/s", "initial tilt rate about y"))
    displacement_limit: float = field(
        default=1e-4, metadata=_meta("m", "a displacement of the centre or a bearing station beyond this stops the "
                                          "run as diverged"))
    max_solver_steps_per_step: int = field(
        default=MAX_SOLVER_STEPS_PER_STEP,
        metadata=_meta("", "a communication step of more solver steps than this is refused"))
    bearing_a: BallBearingParameters = field(default_factory=default_bearing)
    bearing_b: BallBearingParameters = field(default_factory=default_bearing)

    def __post_init__(self):
        validate(self)

    @property
    def spacing(self) -> float:
        return self.bearing_b_position - self.bearing_a_position

    @classmethod
    def from_flat(cls, values: dict) -> "TwoBearingRotorParameters":
        """From flat names: the rotor's, and ``bearing_a.<field>``, ``bearing_b.<field>``."""
        return cls().replace(**values)

    def flat(self) -> dict:
        """Every parameter by its flat name (see ``from_flat``)."""
        values = {name: getattr(self, name) for name in ROTOR_FIELDS}
        for bearing in BEARINGS:
            part = getattr(self, bearing)
            values.update({f"{bearing}.{name}": getattr(part, name) for name in BEARING_FIELDS})
        return values

    def replace(self, **changes) -> "TwoBearingRotorParameters":
        """A copy with some parameters changed, by flat name (validated again)."""
        rotor, bearings = {}, {b: {} for b in BEARINGS}
        for name, value in changes.items():
            prefix, dot, rest = name.partition(".")
            if dot and prefix in bearings and rest in BEARING_FIELDS:
                bearings[prefix][rest] = value
            elif not dot and name in ROTOR_FIELDS:
                rotor[name] = value
            else:
                raise ParameterError(f"unknown parameter {name!r}; known parameters: the rotor's "
                                     f"{', '.join(ROTOR_FIELDS)}, and per bearing bearing_a.<name> and "
                                     f"bearing_b.<name> with <name> one of {', '.join(BEARING_FIELDS)}")
        for bearing, part in bearings.items():
            if part:
                rotor[bearing] = _bearing_with(getattr(self, bearing), bearing, part)
        return dataclasses.replace(self, **rotor)


def _bearing_with(bearing: BallBearingParameters, prefix: str, changes: dict) -> BallBearingParameters:
    """The bearing with ``changes``; a refusal names the parameter with its prefix."""
    try:
        return bearing.replace(**changes)
    except ParameterError as error:
        text = str(error)
        for name in sorted(changes, key=len, reverse=True):
            if text.startswith(f"{name} = "):
                raise ParameterError(f"{prefix}.{text}") from None
        raise ParameterError(f"{prefix}: {text}") from None


ROTOR_FIELDS = tuple(f.name for f in dataclasses.fields(TwoBearingRotorParameters) if f.name not in BEARINGS)
_FIELDS = {f.name: f for f in dataclasses.fields(TwoBearingRotorParameters)}

RANGES = {
    "rotor_mass": (1e-6, True, 1e4, True),
    "transverse_inertia": (1e-9, True, 1e3, True),
    "polar_inertia": (0.0, True, 2e3, True),
    "bearing_a_position": (-1.0, True, 1.0, True),
    "bearing_b_position": (-1.0, True, 1.0, True),
    "load_position": (-1.0, True, 1.0, True),
    "radial_load": (-1e6, True, 1e6, True),
    "static_unbalance": (0.0, True, 1.0, True),
    "unbalance_position": (-1.0, True, 1.0, True),
    "couple_unbalance": (0.0, True, 1.0, True),
    "couple_unbalance_phase": (-1e3, True, 1e3, True),
    "solver_step": (1e-9, True, 1e-3, True),
    "x_start": (-1e-3, True, 1e-3, True),
    "y_start": (-1e-3, True, 1e-3, True),
    "vx_start": (-10.0, True, 10.0, True),
    "vy_start": (-10.0, True, 10.0, True),
    "tilt_x_start": (-0.1, True, 0.1, True),
    "tilt_y_start": (-0.1, True, 0.1, True),
    "tilt_rate_x_start": (-1e3, True, 1e3, True),
    "tilt_rate_y_start": (-1e3, True, 1e3, True),
    "displacement_limit": (1e-9, True, 1e-2, True),
}
INTEGER_RANGES = {"max_solver_steps_per_step": STEP_LIMIT_RANGE}


def unit_of(name: str) -> str:
    return _FIELDS[name].metadata["unit"]


def doc_of(name: str) -> str:
    return _FIELDS[name].metadata["doc"]


def station_starts(p: TwoBearingRotorParameters):
    """The start displacements (x, y) [m] of each bearing station, a then b."""
    return tuple((p.x_start + z * p.tilt_y_start, p.y_start - z * p.tilt_x_start)
                 for z in (p.bearing_a_position, p.bearing_b_position))


def validate(p: TwoBearingRotorParameters) -> None:
    """Check every rotor field and the relations; the bearings check their own fields."""
    check_fields(p, RANGES, INTEGER_RANGES, unit_of)
    for bearing in BEARINGS:
        if not isinstance(getattr(p, bearing), BallBearingParameters):
            raise ParameterError(f"{bearing} = {getattr(p, bearing)!r} is not allowed: must be a "
                                 f"BallBearingParameters (a RotorBearingParameters' is its .bearing)")
    if p.polar_inertia > 2.0 * p.transverse_inertia:
        raise ParameterError(
            f"polar_inertia = {p.polar_inertia!r} is not allowed: a rigid body's polar moment of inertia is at most "
            f"twice its transverse one, 2*transverse_inertia = {2.0 * p.transverse_inertia!r} [kg.m2]")
    if not p.spacing >= MIN_SPACING:
        raise ParameterError(
            f"bearing_b_position = {p.bearing_b_position!r} is not allowed: must be at least {MIN_SPACING:g} m "
            f"beyond bearing_a_position = {p.bearing_a_position!r} [m]")
    for name in ("x_start", "y_start"):
        if abs(getattr(p, name)) >= p.displacement_limit:
            raise ParameterError(
                f"{name} = {getattr(p, name)!r} is not allowed: must be smaller in magnitude than "
                f"displacement_limit = {p.displacement_limit!r} [m]")
    for bearing, (xs, ys) in zip(BEARINGS, station_starts(p)):
        if not (abs(xs) < p.displacement_limit and abs(ys) < p.displacement_limit):
            raise ParameterError(
                f"tilt_x_start = {p.tilt_x_start!r}, tilt_y_start = {p.tilt_y_start!r} are not allowed with these "
                f"positions: {bearing}'s station would start at ({xs:.6g}, {ys:.6g}) m, beyond "
                f"displacement_limit = {p.displacement_limit!r} [m]")


def default_omega() -> float:
    """The inputs' default speed [rad/s]: the paper's 5500 rpm."""
    return 5500 * RPM
