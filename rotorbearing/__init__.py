"""Rotor on a deep-groove ball bearing (NSK 6002) of an EV air-conditioning
compressor motor: Hertzian contact, radial clearance, varying compliance,
fixed-step RK4.  The one implementation of the physics."""
__version__ = "0.1.0"

from . import clearance, communication, interval, lubrication, motor, ratings, unbalance
from . import two_bearing, two_bearing_communication, two_bearing_model, two_bearing_parameters
from .kinematics import cage_ratio, rotation_frequency, varying_compliance_frequency
from .model import DivergenceError, Inputs, RotorBearingModel, simulate
from .split import split_duration
from .parameters import RPM, ParameterError, RotorBearingParameters

__all__ = [
    "clearance", "interval", "lubrication", "motor", "ratings", "unbalance", "RPM", "DivergenceError", "Inputs",
    "ParameterError", "RotorBearingModel",
    "RotorBearingParameters", "cage_ratio", "rotation_frequency", "simulate", "split_duration",
    "varying_compliance_frequency",
]
