"""The rotor–bearing parameters (RotorBearing): one frozen dataclass, SI units, validated here.

The rotor's fields and its bearing's, flat (the FMU's names): the bearing's fields are those of
``BallBearingParameters`` (their defaults and descriptions come from there, and ``bearing`` gives
them as one), which checks them; this module checks the rotor's.  Defaults are the paper's Table 1
(NSK 6002 deep-groove ball bearing, 11 balls, 5500 rpm).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from functools import cached_property

from ..bearing import parameters as bearing_parameters
from ..bearing.parameters import BallBearingParameters, bearing_field
from ..errors import ParameterError, check_fields
from ..stepping import MAX_SOLVER_STEPS_PER_STEP, STEP_LIMIT_RANGE
from ..units import RPM


def _meta(unit: str, doc: str) -> dict:
    return {"unit": unit, "doc": doc}


@dataclass(frozen=True)
class RotorBearingParameters:
    """Rigid rotor on a deep-groove ball bearing, two degrees of freedom."""

    rotor_mass: float = field(default=1.2, metadata=_meta("kg", "rotor mass m"))
    damping: float = bearing_field("damping")
    radial_load: float = field(default=6.0, metadata=_meta("N", "constant radial load W along +x"))
    contact_stiffness: float = bearing_field("contact_stiffness")
    n_balls: int = bearing_field("n_balls")
    inner_race_radius: float = bearing_field("inner_race_radius")
    outer_race_radius: float = bearing_field("outer_race_radius")
    ball_diameter: float = bearing_field("ball_diameter")
    radial_clearance: float = bearing_field("radial_clearance")
    unbalance: float = field(
        default=0.0, metadata=_meta("kg.m", "rotor unbalance (mass x eccentricity); force = unbalance*omega^2"))
    omega: float = field(default=5500 * RPM, metadata=_meta("rad/s", "rotor speed"))
    solver_step: float = field(default=1e-5, metadata=_meta("s", "fixed RK4 step"))
    x_start: float = field(default=1e-6, metadata=_meta("m", "initial displacement along the load"))
    y_start: float = field(default=1e-6, metadata=_meta("m", "initial displacement across the load"))
    vx_start: float = field(default=0.0, metadata=_meta("m/s", "initial velocity along the load"))
    vy_start: float = field(default=0.0, metadata=_meta("m/s", "initial velocity across the load"))
    displacement_limit: float = field(
        default=1e-4, metadata=_meta("m", "a displacement beyond this stops the run as diverged"))
    # -- friction, contact stress and life (outputs only: they do not act on the radial motion)
    lubricant_viscosity: float = bearing_field("lubricant_viscosity")
    viscous_friction_factor: float = bearing_field("viscous_friction_factor")
    dynamic_load_rating: float = bearing_field("dynamic_load_rating")
    static_load_rating: float = bearing_field("static_load_rating")
    groove_conformity: float = bearing_field("groove_conformity")
    inner_groove_conformity: float = bearing_field("inner_groove_conformity")
    outer_groove_conformity: float = bearing_field("outer_groove_conformity")
    ball_modulus: float = bearing_field("ball_modulus")
    ball_poisson: float = bearing_field("ball_poisson")
    ball_density: float = bearing_field("ball_density")
    ring_modulus: float = bearing_field("ring_modulus")
    ring_poisson: float = bearing_field("ring_poisson")
    # -- surface faults (rotorbearing/bearing/faults.py): none by default
    defect_location: int = bearing_field("defect_location")
    defect_width: float = bearing_field("defect_width")
    defect_depth: float = bearing_field("defect_depth")
    defect_angle: float = bearing_field("defect_angle")
    outer_waviness_order: int = bearing_field("outer_waviness_order")
    outer_waviness_amplitude: float = bearing_field("outer_waviness_amplitude")
    inner_waviness_order: int = bearing_field("inner_waviness_order")
    inner_waviness_amplitude: float = bearing_field("inner_waviness_amplitude")
    # -- the operating envelope (rotorbearing/bearing/clearance.py, lubrication.py, life.py)
    reference_temperature: float = bearing_field("reference_temperature")
    thermal_expansion: float = bearing_field("thermal_expansion")
    # -- the rings' fits (rotorbearing/bearing/fits.py)
    bore_diameter: float = bearing_field("bore_diameter")
    outside_diameter: float = bearing_field("outside_diameter")
    shaft_fit_interference: float = bearing_field("shaft_fit_interference")
    shaft_bore_diameter: float = bearing_field("shaft_bore_diameter")
    shaft_modulus: float = bearing_field("shaft_modulus")
    shaft_poisson: float = bearing_field("shaft_poisson")
    shaft_thermal_expansion: float = bearing_field("shaft_thermal_expansion")
    housing_fit_interference: float = bearing_field("housing_fit_interference")
    housing_outer_diameter: float = bearing_field("housing_outer_diameter")
    housing_modulus: float = bearing_field("housing_modulus")
    housing_poisson: float = bearing_field("housing_poisson")
    housing_thermal_expansion: float = bearing_field("housing_thermal_expansion")
    viscosity_40: float = bearing_field("viscosity_40")
    viscosity_100: float = bearing_field("viscosity_100")
    surface_roughness: float = bearing_field("surface_roughness")
    pressure_viscosity_coefficient: float = bearing_field("pressure_viscosity_coefficient")
    lubricant_density: float = bearing_field("lubricant_density")
    contamination_factor: float = bearing_field("contamination_factor")
    fatigue_load_limit: float = bearing_field("fatigue_load_limit")
    max_solver_steps_per_step: int = field(
        default=MAX_SOLVER_STEPS_PER_STEP,
        metadata=_meta("", "a communication step of more solver steps than this is refused (about 10 s of work "
                           "at the default)"))
    # -- the contact in three dimensions (rotorbearing/bearing/contact_3d.py): off by default
    contact_model: int = field(
        default=0, metadata=_meta("", "the balls' contact: 0 the paper's radial contact (two degrees of freedom), "
                                      "1 in three dimensions (groove curvature centres, contact angles, the axial "
                                      "degree of freedom z)"))
    axial_load: float = field(
        default=0.0, metadata=_meta("N", "constant axial load on the rotor along +z (contact_model 1)"))
    axial_preload: float = field(
        default=0.0, metadata=_meta("N", "the wave spring's force at z = 0: the rotor's other, floating bearing "
                                         "pushes it along +z against this bearing (contact_model 1)"))
    preload_spring_stiffness: float = field(
        default=0.0, metadata=_meta("N/m", "the wave spring's stiffness: its force falls by this per metre the "
                                           "rotor moves along +z (contact_model 1)"))
    z_start: float = field(default=0.0, metadata=_meta("m", "initial axial displacement (contact_model 1)"))
    vz_start: float = field(default=0.0, metadata=_meta("m/s", "initial axial velocity (contact_model 1)"))
    # -- the quasi-static fidelity (rotorbearing/one_bearing/kernel_quasi_static.py): off by default
    fidelity: int = field(
        default=0, metadata=_meta("", "0: the balls' dynamics, RK4 at solver_step (the paper's model); 1: "
                                      "quasi-static, each communication step the rotor in its bearing's equilibrium "
                                      "under the step's loads over the angles it sweeps (friction, film, kappa, "
                                      "lives and the minimum load as before; no vibration: acceleration_rms 0, the "
                                      "displacement's spread the equilibrium's), for long drive cycles at long steps"))

    def __post_init__(self):
        validate(self)

    # -- derived quantities -------------------------------------------------
    @property
    def speed_rpm(self) -> float:
        return self.omega / RPM

    @cached_property
    def bearing(self) -> BallBearingParameters:
        """The bearing's fields as one BallBearingParameters (what the bearing physics takes)."""
        return BallBearingParameters(**{name: getattr(self, name) for name in bearing_parameters.FIELDS})

    def replace(self, **changes) -> "RotorBearingParameters":
        """A copy with some fields changed (validated again)."""
        unknown = sorted(set(changes) - set(field_names()))
        if unknown:
            raise ParameterError(
                f"unknown parameter {unknown[0]!r}; known parameters: {', '.join(field_names())}")
        return dataclasses.replace(self, **changes)


def field_names() -> list[str]:
    return [f.name for f in dataclasses.fields(RotorBearingParameters)]


def unit_of(name: str) -> str:
    return _FIELDS[name].metadata["unit"]


def doc_of(name: str) -> str:
    return _FIELDS[name].metadata["doc"]


# -- validation ---------------------------------------------------------------
#: the rotor's fields (the others are its bearing's)
ROTOR_LEVEL = tuple(name for name in field_names() if name not in bearing_parameters.FIELDS)

# name -> (lower, lower inclusive, upper, upper inclusive).  The lower bounds of rotor_mass and
# solver_step keep every result finite: 1/rotor_mass and the step count of a communication step
# overflow near 0.  That of displacement_limit refuses a value near 0 by its own range, with a
# message naming it, rather than by a relation to another.
_ROTOR_RANGES = {
    "rotor_mass": (1e-6, True, 1e4, True),
    "radial_load": (-1e6, True, 1e6, True),
    "unbalance": (0.0, True, 1.0, True),
    "omega": (-1e5, True, 1e5, True),
    "solver_step": (1e-9, True, 1e-3, True),
    "x_start": (-1e-3, True, 1e-3, True),
    "y_start": (-1e-3, True, 1e-3, True),
    "vx_start": (-10.0, True, 10.0, True),
    "vy_start": (-10.0, True, 10.0, True),
    "displacement_limit": (1e-9, True, 1e-2, True),
    "axial_load": (-1e6, True, 1e6, True),
    "axial_preload": (0.0, True, 1e5, True),
    "preload_spring_stiffness": (0.0, True, 1e9, True),
    "z_start": (-1e-3, True, 1e-3, True),
    "vz_start": (-10.0, True, 10.0, True),
}
_ROTOR_INTEGER_RANGES = {
    "max_solver_steps_per_step": STEP_LIMIT_RANGE,
    "contact_model": (0, 1),
    "fidelity": (0, 1),
}
#: what only the three-dimensional contact acts on: 0 with the radial one
AXIAL_ONLY = ("axial_load", "axial_preload", "preload_spring_stiffness", "z_start", "vz_start")

#: every field's range, the bearing's from BallBearingParameters, in the fields' order
RANGES = {name: {**_ROTOR_RANGES, **bearing_parameters.RANGES}[name] for name in field_names()
          if name in _ROTOR_RANGES or name in bearing_parameters.RANGES}
#: the Integer parameters: name -> (lowest, highest), both allowed
INTEGER_RANGES = {name: {**_ROTOR_INTEGER_RANGES, **bearing_parameters.INTEGER_RANGES}[name]
                  for name in field_names()
                  if name in _ROTOR_INTEGER_RANGES or name in bearing_parameters.INTEGER_RANGES}


def validate(p: RotorBearingParameters) -> None:
    """Check every field, then the bearing's relations, then the rotor's; raise ParameterError on the
    first fault (the native RotorBearing checks in this order)."""
    check_fields(p, RANGES, INTEGER_RANGES, unit_of)
    p.bearing    # its own checks: geometry, defect, envelope
    check_contact_model(p)
    check_fidelity(p)
    for name in ("x_start", "y_start", "z_start"):
        if abs(getattr(p, name)) >= p.displacement_limit:
            raise ParameterError(
                f"{name} = {getattr(p, name)!r} is not allowed: must be smaller in magnitude than "
                f"displacement_limit = {p.displacement_limit!r} [m]")


def check_contact_model(p) -> None:
    """The relations of contact_model: the axial parameters need the three-dimensional contact, which
    takes no surface fault and needs the clearance inside the grooves' play."""
    if p.contact_model == 0:
        for name in AXIAL_ONLY:
            if getattr(p, name) != 0.0:
                raise ParameterError(
                    f"{name} = {getattr(p, name)!r} is not allowed with contact_model = 0: must be 0 (the paper's "
                    f"radial contact has no axial motion; set contact_model = 1)")
        return
    for name in ("defect_location", "outer_waviness_amplitude", "inner_waviness_amplitude"):
        if getattr(p, name) != 0:
            raise ParameterError(
                f"{name} = {getattr(p, name)!r} is not allowed with contact_model = 1: must be 0 (surface faults "
                f"act on the radial contact, contact_model = 0)")
    inner, outer = bearing_parameters.conformities(p)
    groove_distance = (inner + outer - 1.0) * p.ball_diameter
    if p.radial_clearance >= groove_distance:
        raise ParameterError(
            f"radial_clearance = {p.radial_clearance!r} is not allowed with contact_model = 1: must be smaller than "
            f"the grooves' curvature centres' distance (f_i + f_o - 1) ball_diameter = {groove_distance:.6g} [m] "
            f"(f_i, f_o the races' groove conformities)")


#: what the quasi-static fidelity does not solve: the three-dimensional contact, the surface faults
QUASI_STATIC_EXCLUDES = ("contact_model", "defect_location", "outer_waviness_amplitude", "inner_waviness_amplitude")


def check_fidelity(p) -> None:
    """fidelity 1 solves the paper's radial contact without faults (their effect is the balls' dynamics)."""
    if p.fidelity == 0:
        return
    for name in QUASI_STATIC_EXCLUDES:
        if getattr(p, name) != 0:
            raise ParameterError(
                f"{name} = {getattr(p, name)!r} is not allowed with fidelity = 1: must be 0 (the quasi-static "
                f"equilibrium is that of the radial contact without surface faults; set fidelity = 0)")


_FIELDS = {f.name: f for f in dataclasses.fields(RotorBearingParameters)}
