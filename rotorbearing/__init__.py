"""Rotor on deep-groove ball bearings (NSK 6002) of an EV air-conditioning compressor motor:
Hertzian contact, radial clearance, varying compliance, fixed-step RK4.  The one implementation
of the physics.

- ``bearing/``: one ball bearing (its contact, faults, Hertz, clearance, lubrication, friction,
  ratings, life, frequencies, interval outputs);
- ``one_bearing/``, ``two_bearing/``: the rotor models RotorBearing and TwoBearingRotor, each its
  parameters, kernel, model and FMU step;
- ``drive/``: the motor and the unbalance; ``analysis/``: rotor modes, Lyapunov exponents;
  ``reference/``: the independent oracles (the plain equations, the monolithic coupled run);
- below them all: ``errors``, ``units``, ``loads`` (what drives a rotor) and ``stepping``.
"""
__version__ = "0.1.0"

from . import bearing, drive, one_bearing, two_bearing
from .bearing.parameters import BallBearingParameters
from .bearing.kinematics import cage_ratio, rotation_frequency, varying_compliance_frequency
from .errors import ParameterError
from .loads import Inputs
from .one_bearing.model import RotorBearingModel, simulate
from .one_bearing.parameters import RotorBearingParameters
from .stepping import DivergenceError, split_duration
from .two_bearing.model import TwoBearingInputs, TwoBearingRotorModel
from .two_bearing.parameters import TwoBearingRotorParameters
from .units import RPM

__all__ = [
    "bearing", "drive", "one_bearing", "two_bearing", "RPM", "BallBearingParameters", "DivergenceError", "Inputs", "ParameterError",
    "RotorBearingModel", "RotorBearingParameters", "TwoBearingInputs", "TwoBearingRotorModel",
    "TwoBearingRotorParameters", "cage_ratio", "rotation_frequency", "simulate", "split_duration",
    "varying_compliance_frequency",
]
