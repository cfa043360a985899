"""The radial bearing in equilibrium: the displacement at which its balls carry a load, the cage held
(the paper's contact, eqs. 8-9: ball j compressed by x cos(psi_j) + y sin(psi_j) - clearance).

What the quasi-static fidelity (fidelity 1) solves instead of the balls' dynamics; the native kernel
(fmu_src/native/physics/static_contact.c) computes the same, operation for operation."""
from __future__ import annotations

import math

from .._jit import njit

#: Newton's iterations at most, and the residual (over the load) at which the equilibrium is taken: far
#: below what any output resolves (6e-11 N of the paper's 6 N), two or three iterations from the last sample
MAX_ITERATIONS = 60
FORCE_TOLERANCE = 1e-11
#: halvings of a Newton step whose residual does not fall (the load zone changing under it)
MAX_HALVINGS = 40
#: Levenberg's regularisation, of the stiffness's trace: one loaded ball is stiff along its line only
REGULARISATION = 1e-12


@njit(inline="always")
def _force_and_stiffness(u, v, clearance, stiffness, ball_cos, ball_sin):
    """The balls' force (fu, fv) at the displacement (u, v) in the cage's axes and its stiffness
    (kuu, kuv, kvv): sum over the loaded balls of 1.5 K delta^0.5 n n^T."""
    fu = fv = kuu = kuv = kvv = 0.0
    for j in range(ball_cos.size):
        c, s = ball_cos[j], ball_sin[j]
        deflection = u * c + v * s - clearance
        if deflection > 0.0:
            root = math.sqrt(deflection)
            load = stiffness * deflection * root
            k = 1.5 * stiffness * root
            fu += load * c
            fv += load * s
            kuu += k * c * c
            kuv += k * c * s
            kvv += k * s * s
    return fu, fv, kuu, kuv, kvv


@njit
def _newton(lu, lv, u, v, magnitude, clearance, stiffness, ball_cos, ball_sin):
    """Newton's method on the balls' force in the cage's axes from (u, v), each step halved until the
    residual falls: (u, v, whether the residual reached FORCE_TOLERANCE)."""
    fu, fv, kuu, kuv, kvv = _force_and_stiffness(u, v, clearance, stiffness, ball_cos, ball_sin)
    ru, rv = fu - lu, fv - lv
    residual = math.sqrt(ru * ru + rv * rv)
    converged = residual <= FORCE_TOLERANCE * magnitude
    for _ in range(MAX_ITERATIONS):
        if converged or kuu + kvv == 0.0:
            break
        mu = REGULARISATION * (kuu + kvv)
        a, b, d = kuu + mu, kuv, kvv + mu
        det = a * d - b * b
        du = -(d * ru - b * rv) / det
        dv = -(a * rv - b * ru) / det
        scale = 1.0
        nru, nrv, trial, nkuu, nkuv, nkvv = ru, rv, residual, kuu, kuv, kvv
        for _ in range(MAX_HALVINGS):
            fu, fv, nkuu, nkuv, nkvv = _force_and_stiffness(u + scale * du, v + scale * dv, clearance, stiffness,
                                                            ball_cos, ball_sin)
            nru, nrv = fu - lu, fv - lv
            trial = math.sqrt(nru * nru + nrv * nrv)
            if trial < residual:
                break
            scale *= 0.5
        if not trial < residual:
            break               # no step lowers it: a start the method cannot leave
        u += scale * du
        v += scale * dv
        ru, rv, residual, kuu, kuv, kvv = nru, nrv, trial, nkuu, nkuv, nkvv
        converged = residual <= FORCE_TOLERANCE * magnitude
    return u, v, converged


@njit
def _two_ball_start(lu, lv, magnitude, clearance, stiffness, ball_cos, ball_sin):
    """Where the two balls either side of the load's line are both compressed by one ball's deflection under
    the load: the stiffness there has full rank, which a start with one ball loaded lacks (its line is
    stiff, the tangent free until the next ball touches)."""
    n = ball_cos.size
    pitch = 2.0 * math.pi / n
    angle = math.atan2(lv, lu)
    if angle < 0.0:
        angle += 2.0 * math.pi
    j = int(math.floor(angle / pitch)) % n
    k = (j + 1) % n
    reach = clearance + (magnitude / stiffness) ** (2.0 / 3.0)
    det = ball_cos[j] * ball_sin[k] - ball_sin[j] * ball_cos[k]
    return reach * (ball_sin[k] - ball_sin[j]) / det, reach * (ball_cos[j] - ball_cos[k]) / det


@njit
def static_equilibrium(load_x, load_y, x, y, cpsi, spsi, clearance, stiffness, ball_cos, ball_sin):
    """The displacement (x, y) [m] at which the balls carry the load (load_x, load_y) [N] with the cage at
    the angle psi (its cos and sin), by Newton's method from (x, y), and again from the load's side of the
    clearance where that start does not reach it; (0, 0) without a load (the centre of the clearance).
    Returns (x, y, whether the residual reached FORCE_TOLERANCE)."""
    magnitude = math.sqrt(load_x * load_x + load_y * load_y)
    if magnitude == 0.0:
        return 0.0, 0.0, True
    lu = load_x * cpsi + load_y * spsi          # the load in the cage's axes
    lv = load_y * cpsi - load_x * spsi
    u, v, converged = _newton(lu, lv, x * cpsi + y * spsi, y * cpsi - x * spsi, magnitude, clearance, stiffness,
                              ball_cos, ball_sin)
    if not converged:
        u, v = _two_ball_start(lu, lv, magnitude, clearance, stiffness, ball_cos, ball_sin)
        u, v, converged = _newton(lu, lv, u, v, magnitude, clearance, stiffness, ball_cos, ball_sin)
    return u * cpsi - v * spsi, u * spsi + v * cpsi, converged
