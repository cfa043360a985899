"""The units the core converts to SI at its edges."""
import math

RPM = 2.0 * math.pi / 60.0  # rad/s per rpm
