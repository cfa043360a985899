"""One ball bearing: its contact (the balls' Hertzian forces, faults, waviness), limits, Hertz
stresses, clearance, lubrication, friction, load ratings, life, characteristic frequencies,
kinematics, and the interval outputs of a run.  Below every rotor model; uses no rotor."""
from . import (clearance, contact, faults, frequencies, friction, hertz, interval_outputs, kinematics, life, limits,
               lubrication, ratings)
