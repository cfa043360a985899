"""One ball bearing's contact in three dimensions, as a rotor model's kernel calls it at every RK4
stage (``contact_model`` 1): the force and moment of the balls on an inner ring displaced radially
(x, y) and axially (z), its tilt held at 0 (the rotor's other support holds it).

The geometry is rotorbearing/bearing/quasi_static.py's (Harris's groove curvature centres, A apart
unloaded): ball j, at angle theta_j = beta_j + psi, has its inner groove centre moved radially by
u_j = x cos(theta_j) + y sin(theta_j) and axially by z; the centres are
A_j = sqrt((A - gamma + u_j)^2 + z^2) apart, the ball is compressed by delta_j = A_j - A along the
line at the contact angle alpha_j and carries Q_j = K delta_j^1.5. The balls' restoring force is
sum Q_j (cos a cos theta, cos a sin theta, sin a), and their moment about the bearing's centre the
tilt's generalised force, R_i sum Q_j sin a (sin theta, -cos theta) (R_i: ``centre_radius``).
cos a = (A - gamma + u_j)/A_j and sin a = z/A_j: no trigonometry per ball. A test holds this
equal to ``quasi_static.ball_state`` at the tilt 0.

Pure functions of numbers and arrays, compiled by numba (see ``_jit``); ``bearing_force_3d`` is
inlined into the RK4 stages (``inline="always"``).
"""
import math

import numpy as np

from .._jit import njit


#: the exponents of a contact's capacity in g = D cos(alpha) / d_m (reference_life.py: Q_c goes as
#: (1 -+ g)^1.39 / (1 +- g)^(1/3)), raised to each race's life exponent: 3 (the rotating inner race), 10/3
#: (the stationary outer race)
INNER_EXPONENT, OUTER_EXPONENT, OUTER_ROOT_EXPONENT = 3.0 * 1.39, (10.0 / 3.0) * 1.39, (10.0 / 3.0) * (1.0 / 3.0)


#: each ball's capacity weights as series in e = 1 - cos(alpha) (``life_weights``), of this degree, used while
#: g_0 e / (1 - g_0) <= WEIGHT_SERIES_REACH: a truncation below 1e-13 (the first term left out is 5e-14 at the
#: reach, alpha = 40 degrees for the 6002); past it exp and log, exactly
WEIGHT_SERIES_DEGREE = 12
WEIGHT_SERIES_REACH = 0.06
#: life_weights' layout: g_0, the series' reach in e, the inner race's coefficients, the outer race's
W_G0, W_REACH, W_INNER = 0, 1, 2
W_OUTER = W_INNER + WEIGHT_SERIES_DEGREE + 1
W_SIZE = W_OUTER + WEIGHT_SERIES_DEGREE + 1


def _binomial(power: float, scale: float) -> list[float]:
    """The coefficients of (1 + scale e)^power in e up to WEIGHT_SERIES_DEGREE."""
    terms = [1.0]
    for k in range(1, WEIGHT_SERIES_DEGREE + 1):
        terms.append(terms[k - 1] * ((power - (k - 1)) / k) * scale)
    return terms


def life_weights(ball_to_pitch: float) -> np.ndarray:
    """The constants of ``bearing_force_3d_life``'s weights for D/d_m = g_0 (layout W_*), in the arithmetic
    bearing_run.c repeats: with g = g_0 (1 - e), a = g_0/(1 - g_0), b = g_0/(1 + g_0),
    w_i = (1 + a e)^-4.17 (1 - b e) and w_e = (1 - b e)^-4.63 (1 + a e)^(10/9)."""
    g0 = ball_to_pitch
    a = g0 / (1.0 - g0)
    b = g0 / (1.0 + g0)
    inner = _binomial(-INNER_EXPONENT, a)
    inner_weight = [inner[0]] + [inner[k] - b * inner[k - 1] for k in range(1, WEIGHT_SERIES_DEGREE + 1)]
    shrink, grow = _binomial(-OUTER_EXPONENT, -b), _binomial(OUTER_ROOT_EXPONENT, a)
    outer_weight = []
    for k in range(WEIGHT_SERIES_DEGREE + 1):
        total = 0.0
        for m in range(k + 1):
            total += shrink[m] * grow[k - m]
        outer_weight.append(total)
    return np.array([g0, WEIGHT_SERIES_REACH / a, *inner_weight, *outer_weight])


@njit(inline="always")
def _series(weights, at, e):
    """The weight series starting at weights[at] at e (Horner)."""
    value = weights[at + WEIGHT_SERIES_DEGREE]
    for k in range(WEIGHT_SERIES_DEGREE - 1, -1, -1):
        value = value * e + weights[at + k]
    return value


@njit(inline="always")
def bearing_force_3d_life(x, y, z, cpsi, spsi, clearance, stiffness, groove_distance, lever, ball_cos, ball_sin,
                          weights, life):
    """``bearing_force_3d``, and with ``life`` the reference life's sums of the balls' loads
    (contact.accumulate): sum Q^3 w_i [N^3] and sum Q^3 delta^0.5 w_e [N^3 m^0.5] (K^(1/3) times it is
    sum Q^(10/3) w_e), w the ball's (Q_c(0) / Q_c(alpha))^e at its contact angle:
    w_i = ((1 - g_0)/(1 - g))^4.17 (1 + g)/(1 + g_0), w_e = ((1 + g_0)/(1 + g))^4.63 ((1 - g)/(1 - g_0))^(10/9),
    g = g_0 cos(alpha), from the series of ``weights`` (``life_weights``) within their reach, else exactly;
    without ``life`` both 0."""
    u = x * cpsi + y * spsi
    v = y * cpsi - x * spsi
    centred = groove_distance - clearance
    zz = z * z
    # a ball whose centres are closer than A (1e-12 spare over A^2's rounding) is out of contact: no sqrt
    reach = groove_distance * groove_distance * (1.0 - 1e-12)
    fu = 0.0
    fv = 0.0
    fz = 0.0
    mu = 0.0
    mv = 0.0
    n_loaded = 0
    max_load = 0.0
    cubes = 0.0
    thirds = 0.0
    for j in range(ball_cos.size):
        radial = centred + u * ball_cos[j] + v * ball_sin[j]
        squared = radial * radial + zz
        if squared <= reach:
            continue
        distance = math.sqrt(squared)
        deflection = distance - groove_distance
        # radial > 0: the inner groove's centre has not passed the outer's (beyond any real displacement)
        if deflection > 0.0 and radial > 0.0:
            root = math.sqrt(deflection)
            load = stiffness * deflection * root
            along = load / distance
            radial_part = along * radial
            axial_part = along * z
            fu += radial_part * ball_cos[j]
            fv += radial_part * ball_sin[j]
            fz += axial_part
            mu += axial_part * ball_cos[j]
            mv += axial_part * ball_sin[j]
            n_loaded += 1
            if load > max_load:
                max_load = load
            if life:
                cosine = radial / distance
                e = 1.0 - cosine
                if e <= weights[W_REACH]:
                    inner_weight = _series(weights, W_INNER, e)
                    outer_weight = _series(weights, W_OUTER, e)
                else:
                    g0 = weights[W_G0]
                    g = g0 * cosine
                    inner = math.log(1.0 - g0) - math.log(1.0 - g)     # log((1 - g_0) / (1 - g))
                    outer = math.log(1.0 + g0) - math.log(1.0 + g)     # log((1 + g_0) / (1 + g))
                    inner_weight = math.exp(INNER_EXPONENT * inner - outer)
                    outer_weight = math.exp(OUTER_EXPONENT * outer - OUTER_ROOT_EXPONENT * inner)
                cube = load * load * load
                cubes += cube * inner_weight
                thirds += cube * root * outer_weight
    # the sums over theta_j = beta_j + psi from those over beta_j: one rotation
    return (fu * cpsi - fv * spsi, fu * spsi + fv * cpsi, fz, lever * (mu * spsi + mv * cpsi),
            -lever * (mu * cpsi - mv * spsi), n_loaded, max_load, cubes, thirds)


@njit(inline="always")
def bearing_force_3d(x, y, z, cpsi, spsi, clearance, stiffness, groove_distance, lever, ball_cos, ball_sin):
    """The balls' restoring force and moment on the inner ring (acting on the rotor as minus these):
    (Fx, Fy, Fz [N], Mx, My [N.m], loaded balls, largest ball load [N]); (cpsi, spsi) of the cage
    angle, ``groove_distance`` A [m], ``lever`` R_i [m]."""
    fx, fy, fz, mx, my, n_loaded, max_load, _, _ = bearing_force_3d_life(
        x, y, z, cpsi, spsi, clearance, stiffness, groove_distance, lever, ball_cos, ball_sin, ball_cos[:0], False)
    return fx, fy, fz, mx, my, n_loaded, max_load


@njit
def ball_loads_3d(x, y, z, cpsi, spsi, clearance, stiffness, groove_distance, ball_cos, ball_sin, loads, angles):
    """Each ball's load [N] into ``loads`` (0 out of contact) and its contact angle [rad] into
    ``angles`` (atan2(z, A - gamma + u_j): the angle its line of contact would have, loaded or not)."""
    u = x * cpsi + y * spsi
    v = y * cpsi - x * spsi
    centred = groove_distance - clearance
    zz = z * z
    for j in range(ball_cos.size):
        radial = centred + u * ball_cos[j] + v * ball_sin[j]
        distance = math.sqrt(radial * radial + zz)
        deflection = distance - groove_distance
        loaded = deflection > 0.0 and radial > 0.0
        loads[j] = stiffness * deflection * math.sqrt(deflection) if loaded else 0.0
        angles[j] = math.atan2(z, radial)


@njit
def contact_angle_range(loads, angles):
    """(smallest, largest) contact angle [rad] of the loaded balls; (0, 0) when none is loaded."""
    low = math.inf
    high = -math.inf
    for j in range(loads.size):
        if loads[j] > 0.0:
            if angles[j] < low:
                low = angles[j]
            if angles[j] > high:
                high = angles[j]
    if low > high:
        return 0.0, 0.0
    return low, high
