"""The bearing's characteristic frequencies (rolling-element kinematics, no
slip, contact angle 0): cage (FTF), ball pass outer (BPFO) and inner (BPFI)
race, ball spin (BSF), from the ball and pitch diameters.

The paper's cage ratio R_in/(R_in+R_out) (eq. 4) takes the ball centre at the
mean of the race radii and the inner-race contact speed as the cage's
driver; the classical FTF ratio (1 - D/Pd)/2 uses the ball diameter and the
pitch diameter Pd = R_in + R_out.  For the 6002 they differ by 1.6 %.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class BearingFrequencies:
    ftf: float     # Hz
    bpfo: float
    bpfi: float
    bsf: float


def characteristic_frequencies(f_rot: float, n_balls: int, ball_diameter: float, pitch_diameter: float):
    ratio = ball_diameter / pitch_diameter
    return BearingFrequencies(
        ftf=0.5 * f_rot * (1 - ratio),
        bpfo=0.5 * n_balls * f_rot * (1 - ratio),
        bpfi=0.5 * n_balls * f_rot * (1 + ratio),
        bsf=0.5 * f_rot / ratio * (1 - ratio ** 2))
