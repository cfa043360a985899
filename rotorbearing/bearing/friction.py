"""Bearing friction torque, Palmgren's model, as given for radial ball bearings by
Palmgren, *Ball and Roller Bearing Engineering* (3rd ed., 1959), and Harris &
Kotzalas, *Rolling Bearing Analysis* (5th ed., 2007), ch. 3 of *Advanced
Concepts*:

    M = M0 + M1
    M0 = 1e-7 f0 (nu n)^(2/3) dm^3    [N.mm]  for nu n >= 2000,
    M0 = 160e-7 f0 dm^3               [N.mm]  below
    M1 = f1 P1 dm,  f1 = 0.0007 (P0/C0)^0.5   (deep-groove ball bearings)

with nu the lubricant's kinematic viscosity [mm^2/s], n the speed [rpm],
dm the pitch diameter [mm], P1 = P0 = Fr for a purely radial load, C0 the
static load rating.  f0, the viscous term's factor, is 0.7 to 2 for a
deep-groove ball bearing lubricated with grease (the lower values for a
bearing run in, the higher just after greasing).  The viscous term is the
churning of the lubricant and grows with speed; the load term is the
micro-slip and elastic hysteresis of the contacts.

Everything here is SI: nu [m^2/s], omega [rad/s], dm [m], loads [N],
torques [N.m].
"""
from __future__ import annotations

import math

from .._jit import njit

#: Palmgren's load factor of deep-groove ball bearings, f1 = F1 * (P0/C0)^0.5
LOAD_FACTOR = 0.0007
#: nu*n [cSt * rpm] below which the viscous term no longer falls with speed
VISCOUS_LIMIT = 2000.0


@njit
def viscous_torque(omega: float, viscosity: float, pitch_diameter: float, f0: float) -> float:
    """M0 [N.m], Palmgren's viscous (speed) term; the same for either direction."""
    nu_n = viscosity * 1e6 * abs(omega) * 60.0 / (2.0 * math.pi)       # cSt * rpm
    dm3 = (pitch_diameter * 1e3) ** 3                                     # mm^3
    if nu_n >= VISCOUS_LIMIT:
        return 1e-7 * f0 * nu_n ** (2.0 / 3.0) * dm3 * 1e-3
    return 160e-7 * f0 * dm3 * 1e-3


@njit
def load_torque_coefficient(pitch_diameter: float, static_load_rating: float) -> float:
    """c [N.m per N^1.5] with M1 = c * Fr^1.5 (f1 = 0.0007 (Fr/C0)^0.5, P1 = Fr)."""
    return LOAD_FACTOR * pitch_diameter / math.sqrt(static_load_rating)


def friction_torque(omega: float, radial_load: float, viscosity: float, pitch_diameter: float, f0: float,
                    static_load_rating: float) -> float:
    """M = M0 + M1 [N.m] at one operating point."""
    return (viscous_torque(omega, viscosity, pitch_diameter, f0)
            + load_torque_coefficient(pitch_diameter, static_load_rating) * abs(radial_load) ** 1.5)
