"""Bearing kinematics (eqs. 4-5): cage speed and varying-compliance frequency."""
import math


def cage_ratio(inner_race_radius: float, outer_race_radius: float) -> float:
    """omega_cage / omega_rotor for a stationary outer race (eq. 4)."""
    return inner_race_radius / (inner_race_radius + outer_race_radius)


def varying_compliance_frequency(omega: float, n_balls: int, inner_race_radius: float,
                                 outer_race_radius: float) -> float:
    """Ball-passage (varying-compliance) frequency N*omega_cage [Hz] (eq. 5)."""
    return ball_passage_frequency(omega, n_balls, cage_ratio(inner_race_radius, outer_race_radius))


def ball_passage_frequency(omega: float, n_balls: int, ratio: float) -> float:
    """``varying_compliance_frequency`` at the cage ratio ``ratio`` (plain arithmetic: compiled
    code compiles it too)."""
    return abs(n_balls * omega * ratio) / (2.0 * math.pi)


def rotation_frequency(omega: float) -> float:
    """Rotor rotation frequency [Hz]."""
    return abs(omega) / (2.0 * math.pi)
