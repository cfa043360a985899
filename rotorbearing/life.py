"""Basic rating life, ISO 281:2007, of a radial ball bearing:

    L10 = (C/P)^3  [millions of revolutions],   L10h = 1e6 L10 / (60 n)  [h]

For a load that varies, P is the equivalent load of the same life: the cube
mean of the radial load, each moment weighted by the revolutions it lasts,
P = (sum Fr^3 dN / sum dN)^(1/3), and n the mean speed (ISO 281, 7.3;
Harris & Kotzalas, *Essential Concepts*, ch. 11).  The NSK 6002's catalogue
ratings (NSK *Rolling Bearings* catalogue, single-row deep-groove ball
bearings, bore 15 mm: 15 x 32 x 9 mm) are Cr = 5.60 kN and C0r = 2.83 kN.
"""
from __future__ import annotations

import math

#: L10 [h] reported before any load or rotation (an unloaded bearing does not wear)
UNLOADED_LIFE_H = 1e12


def rating_life_hours(dynamic_load_rating: float, equivalent_load: float, speed_rpm: float) -> float:
    """L10h [h] at a constant equivalent load [N] and speed [rpm]."""
    if not (equivalent_load > 0.0 and abs(speed_rpm) > 0.0):
        return UNLOADED_LIFE_H
    return min((dynamic_load_rating / equivalent_load) ** 3 * 1e6 / (60.0 * abs(speed_rpm)), UNLOADED_LIFE_H)


def life_from_history(dynamic_load_rating: float, cube_load_revolutions: float, revolutions: float,
                      duration: float) -> float:
    """L10h [h] from sums over the run: sum Fr^3 dphi [N^3 rad], sum dphi [rad], and its duration [s]."""
    if not (revolutions > 0.0 and duration > 0.0):
        return UNLOADED_LIFE_H
    equivalent = (cube_load_revolutions / revolutions) ** (1.0 / 3.0)
    mean_rpm = revolutions / duration * 60.0 / (2.0 * math.pi)
    return rating_life_hours(dynamic_load_rating, equivalent, mean_rpm)
