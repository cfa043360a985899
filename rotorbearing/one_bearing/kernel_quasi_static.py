"""RotorBearing's quasi-static step (fidelity 1): instead of the balls' dynamics, the rotor in the
equilibrium of its bearing under the step's loads, over the angles the step sweeps.

A long communication step (a drive cycle at 0.1 s) holds many revolutions and ball passages; the
step's statistics are those of the equilibria at ROTOR_SAMPLES rotor angles over a revolution (where a
force turns with the rotor: the unbalance, F_rot) and CAGE_SAMPLES cage angles over a ball pitch
(the varying compliance), each weighted alike, at the step's mean speed.  The friction, the film,
kappa, the lives and the minimum-load check follow from them as from the dynamic run's; the
displacement's spread is the equilibrium's over those angles (no resonance, no transient) and the
acceleration's is zero.  The state ends at the equilibrium of the step's end angles, at rest."""
from __future__ import annotations

import math

from .._jit import njit
from ..bearing.contact import accumulate, bearing_force_life
from ..bearing.static_contact import static_equilibrium
from ..loads import unbalance_force
from ..stepping import BEYOND_LIMIT, NO_EQUILIBRIUM, OK

#: the rotor's angles over a revolution, where a force turns with it, and the cage's over a ball pitch
ROTOR_SAMPLES = 8
CAGE_SAMPLES = 4


@njit
def quasi_static_advance(s, duration, omega, alpha, cage_ratio, clearance, stiffness, fix_x, fix_y, rot_a, rot_b,
                         unbalance, ball_cos, ball_sin, limit, stats):
    """Advance ``s`` by ``duration`` [s] in the bearing's equilibrium (see the module), the statistics of
    the samples into ``stats`` (x, y about the state at the start).  Returns the status: NO_EQUILIBRIUM
    when an equilibrium was not found, BEYOND_LIMIT when it lies beyond ``limit`` [m] (``s`` then
    unchanged)."""
    x_ref, y_ref = s[0], s[1]
    stiffness_cbrt = stiffness ** (1.0 / 3.0)
    mean_speed = omega + 0.5 * alpha * duration
    ua, ub = unbalance_force(unbalance, mean_speed, alpha)
    ra, rb = rot_a + ua, rot_b + ub
    n_rotor = ROTOR_SAMPLES if (ra != 0.0 or rb != 0.0) else 1
    w = duration / (n_rotor * CAGE_SAMPLES)
    pitch = 2.0 * math.pi / ball_cos.size
    x, y = x_ref, y_ref
    for i in range(n_rotor):
        phi = 2.0 * math.pi * i / n_rotor
        cphi, sphi = math.cos(phi), math.sin(phi)
        load_x = fix_x + ra * cphi - rb * sphi
        load_y = fix_y + ra * sphi + rb * cphi
        for j in range(CAGE_SAMPLES):
            psi = pitch * j / CAGE_SAMPLES
            cpsi, spsi = math.cos(psi), math.sin(psi)
            x, y, converged = static_equilibrium(load_x, load_y, x, y, cpsi, spsi, clearance, stiffness, ball_cos,
                                                 ball_sin)
            if not converged:
                return NO_EQUILIBRIUM
            if not (abs(x) < limit and abs(y) < limit):
                return BEYOND_LIMIT
            fbx, fby, _, largest, cubes, thirds = bearing_force_life(x, y, cpsi, spsi, clearance, stiffness,
                                                                     ball_cos, ball_sin)
            accumulate(stats, w, x - x_ref, y - y_ref, 0.0, 0.0, fbx, fby, largest, mean_speed, cubes,
                       thirds * stiffness_cbrt, 0.0, 0.0)
    turned = omega * duration + 0.5 * alpha * duration * duration
    phi_end, psi_end = s[4] + turned, s[5] + cage_ratio * turned
    ua, ub = unbalance_force(unbalance, omega + alpha * duration, alpha)
    ra, rb = rot_a + ua, rot_b + ub
    cphi, sphi = math.cos(phi_end), math.sin(phi_end)
    x, y, converged = static_equilibrium(fix_x + ra * cphi - rb * sphi, fix_y + ra * sphi + rb * cphi, x, y,
                                         math.cos(psi_end), math.sin(psi_end), clearance, stiffness, ball_cos, ball_sin)
    if not converged:
        return NO_EQUILIBRIUM
    if not (abs(x) < limit and abs(y) < limit):
        return BEYOND_LIMIT
    s[0], s[1], s[2], s[3], s[4], s[5] = x, y, 0.0, 0.0, phi_end, psi_end
    return OK
