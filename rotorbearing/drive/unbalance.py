"""The rotor's unbalance as a force, from an unbalance or an ISO balance grade.

A point unbalance U = m*e at angle rotor_angle + phase pushes the rotor with
U*(omega^2*r_hat - alpha*t_hat): the centripetal term along the unbalance,
and, while the rotor accelerates, a tangential term lagging it (the rotor
has to drive the eccentric mass forward; the mass pushes back).

ISO 21940-11 gives the permissible residual unbalance of a balance grade G
(e*omega = G, in mm/s) at the maximum service speed omega_s:
U = m * G / omega_s.

A couple unbalance U_c [kg.m2] is a pair of opposite point unbalances U_c/d at
axial positions +d/2 and -d/2, the one at +d/2 at rotor_angle + couple_phase:
no net force, a moment whose "force pair" vector follows the same law,
U_c*(omega^2*r_hat - alpha*t_hat), and acts about the fixed axes as
My = its x component, Mx = -its y component (for a rotor that tilts).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..loads import unbalance_force
from ..errors import ParameterError, check_real
from ..units import RPM


def _meta(unit, doc):
    return {"unit": unit, "doc": doc}


@dataclass(frozen=True)
class UnbalanceParameters:
    unbalance: float = field(default=0.0, metadata=_meta("kg.m", "unbalance m*e (0 when balance_grade is used)"))
    balance_grade: float = field(
        default=0.0, metadata=_meta("mm/s", "ISO 21940-11 balance grade G, e.g. 2.5 or 6.3 (0 = use unbalance)"))
    rotor_mass: float = field(default=1.2, metadata=_meta("kg", "rotor mass, for the balance grade"))
    service_speed_rpm: float = field(
        default=5500.0, metadata=_meta("rpm", "maximum service speed, for the balance grade"))
    phase: float = field(default=0.0, metadata=_meta("rad", "angle of the unbalance from the rotor's zero"))
    couple_unbalance: float = field(
        default=0.0, metadata=_meta("kg.m2", "couple unbalance U_c: opposite unbalances U_c/d at axial +d/2 and -d/2"))
    couple_phase: float = field(
        default=0.0, metadata=_meta("rad", "angle of the couple's unbalance at +d/2 from the rotor's zero"))

    def __post_init__(self):
        for name, (lo, lo_inc, hi, hi_inc) in UNBALANCE_RANGES.items():
            unit = self.__dataclass_fields__[name].metadata["unit"]
            object.__setattr__(self, name, check_real(name, getattr(self, name), lo, lo_inc, hi, hi_inc, unit))
        if self.unbalance > 0.0 and self.balance_grade > 0.0:
            raise ParameterError(
                f"unbalance = {self.unbalance!r} and balance_grade = {self.balance_grade!r} are both set: "
                f"give one of them (the other 0)")

    @property
    def effective_unbalance(self) -> float:
        """U [kg.m]: the given unbalance, or the grade's permissible one."""
        if self.balance_grade > 0.0:
            return self.rotor_mass * self.balance_grade * 1e-3 / (self.service_speed_rpm * RPM)
        return self.unbalance


UNBALANCE_RANGES = {
    "unbalance": (0.0, True, 1.0, True),
    "balance_grade": (0.0, True, 4000.0, True),
    "rotor_mass": (0.0, False, 1e4, True),
    "service_speed_rpm": (1.0, True, 1e6, True),   # a balance grade's unbalance is divided by it
    "phase": (-1e3, True, 1e3, True),
    "couple_unbalance": (0.0, True, 1.0, True),
    "couple_phase": (-1e3, True, 1e3, True),
}


def rotor_frame_force(unbalance: float, phase: float, omega: float, alpha: float):
    """(F_rot [N], F_rot_phase [rad]): amplitude and direction relative to the rotor angle."""
    along, ahead = unbalance_force(unbalance, omega, alpha)
    return math.hypot(along, ahead), phase + math.atan2(ahead, along)


def rotor_frame_moment(couple_unbalance: float, couple_phase: float, omega: float, alpha: float):
    """(M_rot [N.m], M_rot_phase [rad]): the couple's moment, the law of rotor_frame_force applied to the
    couple; M_rot_phase is the direction of its force-pair vector relative to the rotor angle (the moment
    about the fixed axes is My = M_rot*cos(rotor_angle + M_rot_phase), Mx = -M_rot*sin(...))."""
    return rotor_frame_force(couple_unbalance, couple_phase, omega, alpha)


def fixed_frame_force(unbalance: float, phase: float, omega: float, alpha: float, rotor_angle: float):
    """(F_x, F_y) [N] in the bearing's fixed axes."""
    return to_fixed_frame(*rotor_frame_force(unbalance, phase, omega, alpha), rotor_angle)


def to_fixed_frame(amplitude: float, direction: float, rotor_angle: float):
    """A force of ``amplitude`` along rotor_angle + ``direction``, in fixed axes."""
    return amplitude * math.cos(rotor_angle + direction), amplitude * math.sin(rotor_angle + direction)
