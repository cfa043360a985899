"""TwoBearingRotor, the rigid rotor on two ball bearings: its parameters, kernel, model and FMU step."""
from . import fmu_step, kernel, model, parameters
