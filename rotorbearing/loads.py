"""What drives a rotor, for every rotor model: the inputs held over a step, and the unbalance's reaction."""
import math
from dataclasses import dataclass

from ._jit import njit


@dataclass
class Inputs:
    """What drives the rotor over a step (held constant during it)."""
    omega: float = 5500 * 2.0 * math.pi / 60.0   # rad/s, at the start of the step
    alpha: float = 0.0        # rad/s2, the speed is omega + alpha*t over the step
    F_ext_x: float = 0.0      # N, fixed in space
    F_ext_y: float = 0.0      # N, fixed in space
    F_rot: float = 0.0        # N, fixed in the rotor
    F_rot_phase: float = 0.0  # rad, relative to the rotor angle


@njit
def unbalance_force(unbalance, omega, alpha):
    """Reaction of an unbalance on the rotor, in rotor axes (along and ahead of
    the unbalance): U*(omega^2, -alpha).  The mass at angle theta accelerates
    by e*(alpha*t_hat - omega^2*r_hat); the rotor feels minus that."""
    return unbalance * omega * omega, -unbalance * alpha
