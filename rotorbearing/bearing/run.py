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

from .clearance import clearance_holds, operating_clearance_and_fits
from .fits import FitState, housing_fit_lost_temperature
from .interval_outputs import I_SIZE, I_STEPS, T_WARNED_FIT_LOST, BearingConstants, RunTotals, initial_outputs, \
    minimum_load_warning
from .limits import TEMPERATURE_RANGE
from .lubrication import operating_viscosity
from ..stepping import restored_floats

#: the envelope inputs, in the order ``set_conditions`` takes them
CONDITIONS = ("inner_ring_temperature", "outer_ring_temperature", "oil_temperature", "viscosity_factor")
#: the calculated parameters a bearing reports (the ratings its lives use) and its operating point
CALCULATED = ("dynamic_load_rating_used", "static_load_rating_used", "fatigue_load_limit_used")
CONDITION_OUTPUTS = ("operating_clearance", "operating_viscosity", "fit_clearance_reduction", "shaft_fit_pressure",
                     "housing_fit_pressure")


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
        self.fits = FitState(0.0, 0.0, bearing.housing_fit_interference, 0.0)   # at the operating point
        self.outer_ring_temperature = bearing.reference_temperature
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
        self.clearance, self.fits = operating_clearance_and_fits(self.bearing, inner, outer)
        self.viscosity = operating_viscosity(self.bearing, oil, factor)
        self.outer_ring_temperature = outer
        self._conditions = conditions
        return True

    def condition_outputs(self) -> dict:
        fits = self.fits
        return dict(zip(CONDITION_OUTPUTS, (self.clearance, self.viscosity, fits.clearance_reduction,
                                            fits.shaft_pressure, fits.housing_pressure)))

    def fit_warning(self) -> str | None:
        """The one warning of a run whose outer ring's fit in the housing is lost at the operating point held
        over the step (the native models' rb_warn_fit_lost), or None."""
        p = self.bearing
        if not (p.housing_fit_interference > 0.0 and self.fits.housing_fit_lost) \
                or self.totals.values[T_WARNED_FIT_LOST] != 0.0:
            return None
        self.totals.values[T_WARNED_FIT_LOST] = 1.0
        return (f"housing_fit_pressure = 0: the outer ring's fit in the housing is lost at outer_ring_temperature = "
                f"{self.outer_ring_temperature:.5g} K (the housing, expanding by housing_thermal_expansion, lets go "
                f"of housing_fit_interference = {p.housing_fit_interference:.4g} m at "
                f"{housing_fit_lost_temperature(p):.5g} K); the ring may creep in its seat (this warning is given "
                f"once per run)")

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


def restored_interval(values) -> list[float]:
    """A saved interval accumulator (interval_outputs.I_*): I_SIZE finite floats, a whole count of steps of
    no less than 0 (ValueError otherwise, as bearing_run.c's rb_restored_interval)."""
    gathered = restored_floats(values, I_SIZE, "the state's interval statistics are not valid")
    steps = gathered[I_STEPS]
    if not (steps >= 0.0 and steps == int(steps)):
        raise ValueError("the state's interval statistics are not valid")
    return gathered
