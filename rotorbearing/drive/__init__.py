"""What drives the rotor: the motor holding a speed (MotorLoad) and the unbalance (Unbalance)."""
from . import motor, unbalance
