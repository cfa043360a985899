"""What a system-level simulation reads from the bearing per communication
interval: vibration statistics over every solver step, the contact stress,
the friction torque and power, the rating life of the run so far, and the
bearing in its operating envelope: the lubricant film, kappa, the modified
rating life and the minimum-load check.

The kernel accumulates the samples at the start of every solver step of an
interval (``kernel.advance``'s ``stats``, weighted by the step length); this
module turns those sums into outputs, so the FMU adapter and any other user
compute them the same way.  It is compiled code over arrays (the constants
packed by ``BearingConstants.as_array``, the run's totals in ``RunTotals.values``)
so that one compiled call takes an FMU's whole communication step (see
``communication``); the native kernel (fmu_src/native/physics/interval_outputs.c)
computes the same, operation for operation.
"""
from __future__ import annotations

import math
from dataclasses import astuple, dataclass

import numpy as np

from .._jit import njit
from . import contact, friction, life, ratings, reference_life
from .hertz import contact_modulus, pressure_coefficient
from .lubrication import FilmConstants, film_thickness_of, rated_viscosity
from .parameters import conformities

#: the interval outputs, in the FMU's order
OUTPUTS = ("x_mean", "y_mean", "x_p2p", "y_p2p", "displacement_rms", "acceleration_rms", "max_ball_load_peak",
           "max_contact_pressure", "friction_torque", "power_loss", "energy_loss", "l10_life", "friction_torque_step")
#: the operating envelope's interval outputs, after the others in the FMU
ENVELOPE_OUTPUTS = ("film_thickness", "lambda_ratio", "viscosity_ratio", "life_modification_factor", "l10m_life",
                    "minimum_load_ratio", "l10r_life", "l10rm_life")
#: where the envelope's outputs start in an array of OUTPUTS + ENVELOPE_OUTPUTS
ENVELOPE_AT = len(OUTPUTS)

#: BearingConstants.as_array's layout: its fields in order, the film's six from C_FILM
(C_PITCH_DIAMETER, C_PRESSURE, C_LOAD_FRICTION, C_F0, C_DYNAMIC_LOAD_RATING, C_STATIC_LOAD_RATING,
 C_FATIGUE_LOAD_LIMIT, C_FILM, C_ROUGHNESS, C_CONTAMINATION, C_SETTLING_TIME, C_INNER_CAPACITY,
 C_OUTER_CAPACITY, C_AXIAL_FACTOR) = (0, 1, 2, 3, 4, 5, 6, 7, 13, 14, 15, 16, 17, 18)
C_SIZE = 19
#: the start transient's time constants the minimum-load warning waits for: the rotor falls through its
#: clearance onto the balls and rings down as exp(-t/tau), to e^-5 (0.7 %) after five of them
SETTLING_TIME_CONSTANTS = 5.0


def settling_time(decay_rate: float) -> float:
    """When the start transient, decaying as exp(-decay_rate t) [1/s], has settled [s]: five time
    constants; never (inf) without damping."""
    return SETTLING_TIME_CONSTANTS / decay_rate if decay_rate > 0.0 else math.inf


def axial_factor(static_rating: float, n_balls: int, ball_diameter: float) -> float:
    """f_0 / C_0 [1/N] of ISO 281's P = X F_r + Y F_a (life.equivalent_factors)."""
    return reference_life.static_factor(static_rating, n_balls, ball_diameter) / static_rating


@dataclass(frozen=True)
class BearingConstants:
    """What the outputs need of the parameters, computed once."""
    pitch_diameter: float          # m
    pressure: float                # Pa per N^(1/3): p_max = pressure * Q^(1/3)
    load_friction: float           # N.m per N^1.5: M1 = load_friction * Fr^1.5
    f0: float
    dynamic_load_rating: float     # N, the one used (given, or from the geometry)
    static_load_rating: float      # N, likewise
    fatigue_load_limit: float      # N, likewise
    film: FilmConstants
    roughness: float               # m
    contamination: float           # e_C
    settling_time: float           # s, after which the minimum-load warning judges the load (``settling_time``)
    inner_capacity: float          # N^3: Z Q_ci^3, the rotating inner race's at the contact angle 0
    outer_capacity: float          # N^(10/3): Z Q_ce^(10/3), the stationary outer race's
    axial_factor: float            # 1/N: f_0 / C_0, of ISO 281's P = X F_r + Y F_a (life.equivalent_factors)

    @classmethod
    def of(cls, p, settling: float) -> "BearingConstants":
        """Of one bearing's parameters ``p`` (a BallBearingParameters, or any with its fields), in a rotor
        whose start transient has settled after ``settling`` [s]."""
        dm = p.inner_race_radius + p.outer_race_radius
        c, c0, cu = ratings.ratings_used(p)
        n = int(p.n_balls)
        f = conformities(p)
        q_ci, q_ce = reference_life.free_capacities(c, n, p.ball_diameter, dm, f)
        return cls(dm, pressure_coefficient(p.ball_diameter, dm, *f, contact_modulus(p)),
                   friction.load_torque_coefficient(dm, c0), p.viscous_friction_factor, c, c0, cu,
                   FilmConstants.of(p), p.surface_roughness, p.contamination_factor, settling,
                   n * q_ci ** reference_life.ROTATING, n * q_ce ** reference_life.STATIONARY,
                   axial_factor(c0, n, p.ball_diameter))

    def as_array(self) -> np.ndarray:
        """The constants as compiled code takes them (layout C_*)."""
        values = (self.pitch_diameter, self.pressure, self.load_friction, self.f0, self.dynamic_load_rating,
                  self.static_load_rating, self.fatigue_load_limit, *astuple(self.film), self.roughness,
                  self.contamination, self.settling_time, self.inner_capacity, self.outer_capacity,
                  self.axial_factor)
        assert len(values) == C_SIZE
        return np.array(values, dtype=np.float64)


#: RunTotals.values' layout: energy [J], sum Fr^3 dphi [N^3 rad], sum dphi [rad], duration [s], sum over
#: intervals of sum Fr^3 dphi / a_ISO [N^3 rad], 1 once the minimum-load warning was given; the reference
#: life's race damages (contact.ST_INNER_DAMAGE, ST_OUTER_DAMAGE summed over the run [N^3 rad, N^(10/3) rad]),
#: the same over each interval's a_ISO (the inner race's) and a_ISO^(10/9) (the outer's); 1 once the axial-load
#: warning was given; 1 once the lost housing fit's warning was given
(T_ENERGY, T_CUBE_LOAD_REVOLUTIONS, T_REVOLUTIONS, T_DURATION, T_MODIFIED_DAMAGE, T_WARNED_MINIMUM_LOAD,
 T_INNER_DAMAGE, T_OUTER_DAMAGE, T_MODIFIED_INNER_DAMAGE, T_MODIFIED_OUTER_DAMAGE, T_WARNED_AXIAL_LOAD,
 T_WARNED_FIT_LOST) = range(12)
T_SIZE = 12

#: the interval accumulator's layout (merge_interval): the statistics of the interval's steps (contact.ST_*)
#: about the displacement its first step started from; that displacement (x, y) [m]; the viscous friction's
#: torque [N.m] and power [W], means over the interval; its slowest speed [rad/s]; its duration [s]; its count of
#: steps (0: no interval yet).  A container that steps a model at an inner step gathers its steps into its own
#: interval with the model's accumulate_interval input.
I_X_REF = contact.STATS_SIZE
I_Y_REF, I_VISCOUS_TORQUE, I_VISCOUS_POWER, I_SLOWEST, I_DURATION, I_STEPS = range(I_X_REF + 1, I_X_REF + 7)
I_SIZE = I_X_REF + 7


class RunTotals:
    """Sums over the whole run: energy, and the load history of the rating lives (layout T_*), in
    ``values``, an array the compiled step updates in place (a view into its work array, or its own)."""

    def __init__(self, values: np.ndarray | None = None):
        self.values = np.zeros(T_SIZE) if values is None else values
        self.values[:] = 0.0

    def as_list(self):
        return self.values.tolist()

    def restore(self, values):
        self.values[:] = [float(v) for v in values]


def initial_outputs(x: float, y: float, load: float, radial_load: float, omega: float, viscosity: float,
                    constants: BearingConstants) -> dict:
    """OUTPUTS and ENVELOPE_OUTPUTS before any step: the state itself, nothing spread yet, at the
    start state's largest ball load and radial bearing load [N], the speed [rad/s] and viscosity
    [m^2/s]; no life used yet."""
    out = np.empty(len(OUTPUTS) + len(ENVELOPE_OUTPUTS))
    write_initial(x, y, load, radial_load, omega, viscosity, constants.as_array(), out, 0)
    return dict(zip(OUTPUTS + ENVELOPE_OUTPUTS, out.tolist()))


@njit
def write_initial(x, y, load, radial_load, omega, viscosity, c, out, at):
    """``initial_outputs`` into out[at:] (OUTPUTS, then ENVELOPE_OUTPUTS)."""
    out[at] = x
    out[at + 1] = y
    for k in range(2, 6):
        out[at + k] = 0.0
    out[at + 6] = load
    out[at + 7] = c[C_PRESSURE] * load ** (1.0 / 3.0)
    out[at + 8] = 0.0
    out[at + 9] = 0.0
    out[at + 10] = 0.0
    out[at + 11] = life.UNLOADED_LIFE_H
    out[at + 12] = 0.0
    e = at + ENVELOPE_AT
    film = _film(load, omega, viscosity, c)
    kappa = _kappa(viscosity, abs(omega), c[C_PITCH_DIAMETER])
    out[e] = film
    out[e + 1] = film / c[C_ROUGHNESS]
    out[e + 2] = kappa
    out[e + 3] = life.life_modification_factor(kappa, c[C_CONTAMINATION], c[C_FATIGUE_LOAD_LIMIT], radial_load)
    out[e + 4] = life.UNLOADED_LIFE_H
    out[e + 5] = _minimum_load_ratio(radial_load, abs(omega), viscosity, c[C_PITCH_DIAMETER])
    out[e + 6] = life.UNLOADED_LIFE_H
    out[e + 7] = life.UNLOADED_LIFE_H


@njit
def _film(load, omega, viscosity, c):
    return film_thickness_of(load, omega, viscosity, c[C_FILM], c[C_FILM + 1], c[C_FILM + 2], c[C_FILM + 3],
                             c[C_FILM + 4], c[C_FILM + 5])


@njit
def write_envelope(stats, interval, viscosity, c, totals, out, at):
    """The envelope's outputs of the interval in ``interval`` (merge_interval's, this step's merged into it by
    write_interval) into out[at:] (ENVELOPE_OUTPUTS), and the run's modified-life damage updated with this
    step's ``stats`` and a_ISO; nothing when the step had no solver step (see write_interval).

    The film is the Hamrock–Dowson film at the interval's largest ball load and lowest speed,
    its smallest over the interval at constant speed and a lower bound on a ramp; kappa, a_ISO
    and the minimum load are at the interval's mean speed and its loads' means (cube mean per
    revolution for the life, plain mean for the minimum load).  The damage takes each step's own
    a_ISO, so the lives do not depend on how steps are gathered into intervals."""
    w = stats[contact.ST_WEIGHT]
    if w == 0.0:
        return
    kappa, a_iso = _kappa_and_life_factor(stats, viscosity, c)
    totals[T_MODIFIED_DAMAGE] += stats[contact.ST_FR3_SPEED] / a_iso
    # each race's damage over a_ISO to the power that makes a constant a_ISO multiply L10r (reference_life_from_history)
    totals[T_MODIFIED_INNER_DAMAGE] += stats[contact.ST_INNER_DAMAGE] / a_iso
    totals[T_MODIFIED_OUTER_DAMAGE] += stats[contact.ST_OUTER_DAMAGE] / a_iso ** life.RACES_EXPONENT
    if interval[I_STEPS] > 1.0:      # the interval's own, over all its steps
        kappa, a_iso = _kappa_and_life_factor(interval, viscosity, c)
    film = _film(interval[contact.ST_LOAD_PEAK], interval[I_SLOWEST], viscosity, c)
    out[at] = film
    out[at + 1] = film / c[C_ROUGHNESS]
    out[at + 2] = kappa
    out[at + 3] = a_iso
    out[at + 4] = life.modified_life_from_history(c[C_DYNAMIC_LOAD_RATING], totals[T_MODIFIED_DAMAGE],
                                                  totals[T_DURATION])
    mean_speed = interval[contact.ST_SPEED] / interval[contact.ST_WEIGHT]
    out[at + 5] = _minimum_load_ratio(interval[contact.ST_FR] / interval[contact.ST_WEIGHT], mean_speed, viscosity,
                                      c[C_PITCH_DIAMETER])
    out[at + 6] = life.reference_life_from_history(totals[T_INNER_DAMAGE], totals[T_OUTER_DAMAGE], totals[T_REVOLUTIONS],
                                                   totals[T_DURATION], c[C_INNER_CAPACITY], c[C_OUTER_CAPACITY])
    out[at + 7] = life.reference_life_from_history(totals[T_MODIFIED_INNER_DAMAGE], totals[T_MODIFIED_OUTER_DAMAGE],
                                                   totals[T_REVOLUTIONS], totals[T_DURATION], c[C_INNER_CAPACITY],
                                                   c[C_OUTER_CAPACITY])


@njit
def _kappa_and_life_factor(stats, viscosity, c):
    """kappa and a_ISO of the statistics ``stats``: at their mean speed and cube mean load per revolution."""
    mean_speed = stats[contact.ST_SPEED] / stats[contact.ST_WEIGHT]
    kappa = _kappa(viscosity, mean_speed, c[C_PITCH_DIAMETER])
    equivalent = (stats[contact.ST_FR3_SPEED] / stats[contact.ST_SPEED]) ** (1.0 / 3.0) \
        if stats[contact.ST_SPEED] > 0.0 else 0.0
    return kappa, life.life_modification_factor(kappa, c[C_CONTAMINATION], c[C_FATIGUE_LOAD_LIMIT], equivalent)


@njit
def _kappa(viscosity, speed, pitch_diameter):
    """nu / nu1 at the speed [rad/s]; at standstill 0 (no film builds up)."""
    if not speed > 0.0:
        return 0.0
    return viscosity / rated_viscosity(speed * 60.0 / (2.0 * math.pi), pitch_diameter)


#: minimum_load_ratio reported at standstill, where no minimum load applies
UNLOADED_RATIO = 1e12


@njit
def _minimum_load_ratio(radial_load, speed, viscosity, pitch_diameter):
    minimum = ratings.minimum_load(viscosity, speed * 60.0 / (2.0 * math.pi), pitch_diameter)
    if not minimum > 0.0:
        return UNLOADED_RATIO
    ratio = radial_load / minimum
    return ratio if ratio < UNLOADED_RATIO else UNLOADED_RATIO


@njit
def minimum_load_warning_due(ratio, stats, totals, c):
    """Whether the run's one minimum-load warning is due after this interval (and it is then marked
    given): the interval's ``ratio`` below 1, on an interval that began after the start transient
    settled (its load then is the running one, not the fall onto the balls at the start)."""
    began = totals[T_DURATION] - stats[contact.ST_WEIGHT]
    if ratio < 1.0 and totals[T_WARNED_MINIMUM_LOAD] == 0.0 and began >= c[C_SETTLING_TIME]:
        totals[T_WARNED_MINIMUM_LOAD] = 1.0
        return True
    return False


@njit
def axial_load_warning_due(axial_force, stats, totals, c):
    """Whether the run's one axial-load warning is due after this interval (and it is then marked given): the
    balls' axial force [N] at its end beyond reference_life.AXIAL_LIMIT C_0, on an interval that began after the
    start transient settled (as ``minimum_load_warning_due``)."""
    began = totals[T_DURATION] - stats[contact.ST_WEIGHT]
    if (abs(axial_force) > reference_life.AXIAL_LIMIT * c[C_STATIC_LOAD_RATING] and totals[T_WARNED_AXIAL_LOAD] == 0.0
            and began >= c[C_SETTLING_TIME]):
        totals[T_WARNED_AXIAL_LOAD] = 1.0
        return True
    return False


def axial_load_warning(axial_force: float, static_rating: float) -> str:
    """The FMU's one warning when the balls' axial force first passes the light series' limit."""
    limit = reference_life.AXIAL_LIMIT * static_rating
    return (f"bearing_force_z = {axial_force:.4g} N: the axial load is above {reference_life.AXIAL_LIMIT:g} C0 = "
            f"{limit:.4g} N, the limit of a light-series deep-groove ball bearing such as the 6002; the balls ride "
            f"up the groove's shoulder, where the contact and the lives lose their meaning (this warning is given "
            f"once per run)")


def minimum_load_warning(ratio: float) -> str:
    """The FMU's one warning when the radial load first falls below the minimum load."""
    return (f"minimum_load_ratio = {ratio:.3g}: the radial load is below the bearing's minimum load F_rm (SKF: "
            f"0.025 (nu n/1000)^(2/3) (d_m/100)^2 kN); the balls risk skidding, where the no-slip kinematics and "
            f"the rating lives lose their meaning (this warning is given once per run)")


@njit
def write_interval(stats, x_ref, y_ref, omega, alpha, duration, viscosity, c, totals, interval, continues, out, at):
    """One step's statistics from the kernel's sums: the run's totals updated, the step merged into
    ``interval`` (a new interval unless ``continues``: merge_interval) and that interval's outputs
    into out[at:] (OUTPUTS).  A step that starts an interval gives the outputs of its own.

    A step without a solver step (shorter than split_duration's 1e-9 of one, e.g. the leftover a
    master's rounding makes) has no sample: it changes nothing, and the outputs keep their last
    values (such a step that would start an interval ends the one before)."""
    w = stats[contact.ST_WEIGHT]
    if w == 0.0:
        if not continues:
            interval[I_STEPS] = 0.0
        return
    # the speed term follows the speed, omega + alpha*t over the interval: Simpson's rule (exact at constant speed)
    s0, s1, s2 = omega, omega + 0.5 * alpha * duration, omega + alpha * duration
    dm, f0 = c[C_PITCH_DIAMETER], c[C_F0]
    v0 = friction.viscous_torque(s0, viscosity, dm, f0)
    v1 = friction.viscous_torque(s1, viscosity, dm, f0)
    v2 = friction.viscous_torque(s2, viscosity, dm, f0)
    m0 = (v0 + 4.0 * v1 + v2) / 6.0
    p0 = (v0 * abs(s0) + 4.0 * v1 * abs(s1) + v2 * abs(s2)) / 6.0
    torque = m0 + c[C_LOAD_FRICTION] * stats[contact.ST_FR15] / w
    power = p0 + c[C_LOAD_FRICTION] * stats[contact.ST_FR15_SPEED] / w
    totals[T_ENERGY] += power * duration
    totals[T_CUBE_LOAD_REVOLUTIONS] += stats[contact.ST_FR3_SPEED]
    totals[T_REVOLUTIONS] += stats[contact.ST_SPEED]
    totals[T_DURATION] += w
    totals[T_INNER_DAMAGE] += stats[contact.ST_INNER_DAMAGE]
    totals[T_OUTER_DAMAGE] += stats[contact.ST_OUTER_DAMAGE]
    slowest = 0.0 if omega * s2 <= 0.0 else min(abs(omega), abs(s2))
    merge_interval(interval, stats, x_ref, y_ref, m0, p0, slowest, duration, continues)
    s = interval
    w = s[contact.ST_WEIGHT]
    mx, my = s[contact.ST_X] / w, s[contact.ST_Y] / w
    var = _positive(s[contact.ST_XX] / w - mx * mx) + _positive(s[contact.ST_YY] / w - my * my)
    mean_ax, mean_ay = s[contact.ST_AX] / w, s[contact.ST_AY] / w
    var_a = _positive(s[contact.ST_AXX] / w - mean_ax * mean_ax) + _positive(s[contact.ST_AYY] / w - mean_ay * mean_ay)
    peak = s[contact.ST_LOAD_PEAK]
    out[at] = s[I_X_REF] + mx
    out[at + 1] = s[I_Y_REF] + my
    out[at + 2] = s[contact.ST_X_MAX] - s[contact.ST_X_MIN]
    out[at + 3] = s[contact.ST_Y_MAX] - s[contact.ST_Y_MIN]
    out[at + 4] = math.sqrt(var)
    out[at + 5] = math.sqrt(var_a)
    out[at + 6] = peak
    out[at + 7] = c[C_PRESSURE] * peak ** (1.0 / 3.0)
    out[at + 8] = s[I_VISCOUS_TORQUE] + c[C_LOAD_FRICTION] * s[contact.ST_FR15] / w
    out[at + 9] = s[I_VISCOUS_POWER] + c[C_LOAD_FRICTION] * s[contact.ST_FR15_SPEED] / w
    out[at + 10] = totals[T_ENERGY]
    out[at + 11] = life.life_from_history(c[C_DYNAMIC_LOAD_RATING], totals[T_CUBE_LOAD_REVOLUTIONS],
                                          totals[T_REVOLUTIONS], totals[T_DURATION])
    out[at + 12] = torque     # the step's own: what a drive coupled at this step takes


#: sums that merge by adding (merge_interval)
_ADDED = (contact.ST_WEIGHT, contact.ST_AX, contact.ST_AY, contact.ST_AXX, contact.ST_AYY, contact.ST_FR15,
          contact.ST_FR15_SPEED, contact.ST_FR3_SPEED, contact.ST_SPEED, contact.ST_FR, contact.ST_INNER_DAMAGE,
          contact.ST_OUTER_DAMAGE)


@njit
def merge_interval(interval, stats, x_ref, y_ref, m0, p0, slowest, duration, continues):
    """One step's statistics ``stats`` (about the displacement (x_ref, y_ref) it started from), its mean
    viscous torque m0 [N.m] and power p0 [W], its slowest speed [rad/s] and ``duration`` [s] into the
    interval accumulator ``interval`` (layout I_*): copied as they are when the step starts an interval
    (not ``continues``, or no interval yet), else merged, the displacements' sums moved to the
    interval's reference as a merge of two samples' moments does."""
    if not continues or interval[I_STEPS] == 0.0:
        for k in range(contact.STATS_SIZE):
            interval[k] = stats[k]
        interval[I_X_REF] = x_ref
        interval[I_Y_REF] = y_ref
        interval[I_VISCOUS_TORQUE] = m0
        interval[I_VISCOUS_POWER] = p0
        interval[I_SLOWEST] = slowest
        interval[I_DURATION] = duration
        interval[I_STEPS] = 1.0
        return
    sx, sy, w = x_ref - interval[I_X_REF], y_ref - interval[I_Y_REF], stats[contact.ST_WEIGHT]
    interval[contact.ST_XX] += stats[contact.ST_XX] + 2.0 * sx * stats[contact.ST_X] + w * sx * sx
    interval[contact.ST_YY] += stats[contact.ST_YY] + 2.0 * sy * stats[contact.ST_Y] + w * sy * sy
    interval[contact.ST_X] += stats[contact.ST_X] + w * sx
    interval[contact.ST_Y] += stats[contact.ST_Y] + w * sy
    interval[contact.ST_X_MIN] = min(interval[contact.ST_X_MIN], stats[contact.ST_X_MIN] + sx)
    interval[contact.ST_X_MAX] = max(interval[contact.ST_X_MAX], stats[contact.ST_X_MAX] + sx)
    interval[contact.ST_Y_MIN] = min(interval[contact.ST_Y_MIN], stats[contact.ST_Y_MIN] + sy)
    interval[contact.ST_Y_MAX] = max(interval[contact.ST_Y_MAX], stats[contact.ST_Y_MAX] + sy)
    interval[contact.ST_LOAD_PEAK] = max(interval[contact.ST_LOAD_PEAK], stats[contact.ST_LOAD_PEAK])
    for k in _ADDED:
        interval[k] += stats[k]
    before = interval[I_DURATION]
    total = before + duration
    interval[I_VISCOUS_TORQUE] = (interval[I_VISCOUS_TORQUE] * before + m0 * duration) / total
    interval[I_VISCOUS_POWER] = (interval[I_VISCOUS_POWER] * before + p0 * duration) / total
    interval[I_SLOWEST] = min(interval[I_SLOWEST], slowest)
    interval[I_DURATION] = total
    interval[I_STEPS] += 1.0


@njit
def _positive(value):
    """A variance that rounding made slightly negative is zero."""
    return value if value > 0.0 else 0.0
