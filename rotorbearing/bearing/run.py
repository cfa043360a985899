"""One ball bearing through a run, as an FMU steps it (the native models' ``RbBearingRun``).

A rotor model's FMU run holds one ``BearingRun`` per bearing: the constants its outputs take from
its parameters, its operating clearance and viscosity from the envelope inputs (computed again
only when those change), the run's totals (a view into the compiled step's work array, which
updates them), its outputs before any step, its one minimum-load warning, and the checks of a
restored state's part of it.
"""
from __future__ import annotations

import math

import numpy as np

from .clearance import clearance_holds, operating_clearance
from .interval_outputs import BearingConstants, RunTotals, initial_outputs, minimum_load_warning
from .limits import TEMPERATURE_RANGE
from .lubrication import operating_viscosity

#: the envelope inputs, in the order ``set_conditions`` takes them
CONDITIONS = ("inner_ring_temperature", "outer_ring_temperature", "oil_temperature", "viscosity_factor")
#: the calculated parameters a bearing reports (the ratings its lives use) and its operating point
CALCULATED = ("dynamic_load_rating_used", "static_load_rating_used", "fatigue_load_limit_used")
CONDITION_OUTPUTS = ("operating_clearance", "operating_viscosity")


class BearingRun:
    """Bearing ``bearing`` (a BallBearingParameters) through one run, its totals in ``totals``, in a rotor
    whose start transient has settled after ``settling`` [s] (interval_outputs.settling_time)."""

    def __init__(self, bearing, totals: np.ndarray, settling: float):
        self.bearing = bearing
        self.constants = BearingConstants.of(bearing, settling)
        self.constants_array = self.constants.as_array()
        self.totals = RunTotals(totals)
        self.clearance = bearing.radial_clearance     # m, the contact's: the operating one once conditions are set
        self.viscosity = 0.0                          # m^2/s, the oil's at the operating point
        self._conditions = None

    def calculated(self) -> dict:
        """The ratings used (given, or from the geometry), by CALCULATED's names."""
        c = self.constants
        return dict(zip(CALCULATED, (c.dynamic_load_rating, c.static_load_rating, c.fatigue_load_limit)))

    def set_conditions(self, conditions: tuple) -> bool:
        """The operating clearance and viscosity of the envelope inputs ``conditions`` (inner and
        outer ring temperature [K], oil temperature [K], viscosity factor), held over the next step;
        whether they changed (they are computed again only then)."""
        if conditions == self._conditions:
            return False
        inner, outer, oil, factor = conditions
        self.clearance = operating_clearance(self.bearing, inner, outer)
        self.viscosity = operating_viscosity(self.bearing, oil, factor)
        self._conditions = conditions
        return True

    def condition_outputs(self) -> dict:
        return dict(zip(CONDITION_OUTPUTS, (self.clearance, self.viscosity)))

    def initial_outputs(self, x: float, y: float, max_ball_load: float, force_x: float, force_y: float,
                        omega: float) -> dict:
        """The interval's and the envelope's outputs before any step, at the bearing's start
        displacement (x, y) [m], its largest ball load and force [N], and the speed [rad/s]."""
        return initial_outputs(x, y, max_ball_load, math.sqrt(force_x ** 2 + force_y ** 2), omega, self.viscosity,
                               self.constants)

    @staticmethod
    def warning(ratio: float) -> str:
        """The one warning of a run whose radial load fell below the minimum load (ratio < 1)."""
        return minimum_load_warning(ratio)

    def restore(self, totals: list[float], clearance: float, viscosity: float) -> None:
        """Continue from a saved run's totals (finite floats: the caller checked them), operating
        clearance [m] and viscosity [m^2/s]: totals of no less than 0, a viscosity above 0 and a
        clearance the ring temperatures allowed can make (ValueError otherwise); the clearance and
        viscosity are held from now on, until the envelope inputs change."""
        if min(totals) < 0.0:
            raise ValueError("the state's totals are not valid")
        if not (viscosity > 0.0 and clearance_holds(self.bearing, clearance, TEMPERATURE_RANGE, TEMPERATURE_RANGE)):
            raise ValueError("the state's operating clearance or viscosity is not valid")
        self.totals.restore(totals)
        self.clearance, self.viscosity = clearance, viscosity
