"""RotorBearing, the paper's rotor on one ball bearing: its parameters, kernel, model and FMU step."""
from . import fmu_step, kernel, model, parameters
