"""The rigid rotor on two ball bearings, linearised: statics, stiffness, modes, Campbell diagram.

Coordinates q = (x, y, tilt_x, tilt_y): the centre of mass [m] and the tilts about x and y
[rad].  A point of the axis at z (signed, from the centre of mass) moves by

    x_s = x + z tilt_y,     y_s = y - z tilt_x,      i.e.  (x_s, y_s) = T(z) q,
    T(z) = [[1, 0, 0, z], [0, 1, -z, 0]],

and a force (fx, fy) at z is the generalised force T(z)^T (fx, fy) = (fx, fy, -z fy, z fx).
The equations, linearised about the static equilibrium,

    M q'' + (C + Omega G) q' + K q = 0,
    M = diag(m, m, It, It),   K = sum_s T(z_s)^T K_s T(z_s),   C = sum_s c_s T(z_s)^T T(z_s),
    G[2, 3] = Ip,  G[3, 2] = -Ip     (It tilt_x'' = Mx - Ip Omega tilt_y',
                                       It tilt_y'' = My + Ip Omega tilt_x'),

are those of rotorbearing/two_bearing/kernel.py's model about its equilibrium.  For Omega > 0 the
forward whirl (tilt_x + i tilt_y = e^{i nu t}, nu > 0) is stiffened: It nu^2 - Ip Omega nu -
k_theta = 0.

**Statics.**  The rotor is rigid on two supports, so the bearing forces follow from the load
alone (the lever rule), whatever the bearings' stiffness: a load W at z_L takes
W (z_b - z_L)/(z_b - z_a) at bearing a and W (z_L - z_a)/(z_b - z_a) at bearing b.  Each
station's deflection then solves bearing_force(x_s, y_s) = its share (rotorbearing.bearing.contact's
Hertz sum), by Newton's method on the convex contact potential sum 2/5 K delta_j^2.5 (its
gradient is the force, so a Newton step with backtracking always converges, also when, with
clearance and a light load, only two or three balls carry).

**Stiffness.**  K_s = d(F)/d(x_s, y_s), analytically: sum over the loaded balls of
1.5 K sqrt(delta_j) e_j e_j^T (e_j the ball's direction).  The balls orbit with the cage, so the
force at a fixed deflection is periodic in the cage angle with one ball pitch, 2 pi/N.  By
default (``cage_angle=None``) the analysis is that of the *pitch-averaged* bearing: the
deflection is the one at which the force averaged over one ball pitch equals the share, and the
stiffness is the Jacobian averaged over the pitch at that deflection, which is the derivative
of the averaged force (a uniform rule of ``ANGLES_PER_PITCH`` cage angles).  That is the mean
stiffness of the time-periodic (varying-compliance) system; its modulation is what the
varying-compliance lines of the Campbell diagram excite.  With a cage angle given, the
equilibrium and stiffness are those of the balls frozen at that angle.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from ..bearing import contact
from ..bearing.kinematics import cage_ratio

#: cage angles of the uniform rule over one ball pitch (the force is periodic with the pitch)
ANGLES_PER_PITCH = 64
#: Newton's tolerance: the force's residual relative to the share
FORCE_RTOL = 1e-12
MAX_NEWTON_STEPS = 200
KINDS = ("cylindrical", "conical")
WHIRLS = ("backward", "forward")
#: the four branches of the Campbell diagram, in this order
MODE_LABELS = tuple(f"{kind} {whirl}" for kind in KINDS for whirl in WHIRLS)


class StaticsError(ArithmeticError):
    """No static equilibrium (a bearing without stiffness, or Newton's method did not converge)."""


@dataclass(frozen=True)
class Support:
    """One bearing station: where it sits and what its Hertz contact is."""
    position: float            # m, z of the bearing from the centre of mass (signed)
    contact_stiffness: float   # N/m^1.5, K of F = K delta^1.5 per ball
    n_balls: int
    radial_clearance: float    # m (negative: a preload)
    cage_ratio: float          # omega_cage / omega (rotorbearing.bearing.kinematics.cage_ratio)
    damping: float = 0.0       # N.s/m, viscous, at the station

    @classmethod
    def from_bearing(cls, position: float, bearing, damping: bool = True) -> "Support":
        """The station at ``position`` of a bearing's parameters (a RotorBearingParameters)."""
        return cls(position=float(position), contact_stiffness=bearing.contact_stiffness,
                   n_balls=int(bearing.n_balls), radial_clearance=bearing.radial_clearance,
                   cage_ratio=cage_ratio(bearing.inner_race_radius, bearing.outer_race_radius),
                   damping=bearing.damping if damping else 0.0)

    def f_vc_per_speed(self) -> float:
        """Varying-compliance frequency [Hz] per rad/s of rotor speed: N omega_cage / (2 pi omega)."""
        return self.n_balls * self.cage_ratio / (2.0 * math.pi)


@dataclass(frozen=True)
class RigidRotor:
    """The rigid rotor on its two supports, and its constant load."""
    mass: float                 # kg
    transverse_inertia: float   # kg.m^2, It about a diameter through the centre of mass
    polar_inertia: float        # kg.m^2, Ip about the spin axis
    supports: tuple             # (Support a, Support b)
    load: tuple = (0.0, 0.0)    # N, (Fx, Fy) fixed in space
    load_position: float = 0.0  # m, z of the load

    @classmethod
    def from_parameters(cls, p, damping: bool = True) -> "RigidRotor":
        """From a TwoBearingRotorParameters (its rotor fields and its bearing_a, bearing_b)."""
        supports = (Support.from_bearing(p.bearing_a_position, p.bearing_a, damping),
                    Support.from_bearing(p.bearing_b_position, p.bearing_b, damping))
        return cls(mass=p.rotor_mass, transverse_inertia=p.transverse_inertia, polar_inertia=p.polar_inertia,
                   supports=supports, load=(p.radial_load, 0.0), load_position=p.load_position)


# -- statics ---------------------------------------------------------------------------

def lever_rule(load, load_position: float, position_a: float, position_b: float) -> np.ndarray:
    """The static bearing forces [N] of a rigid rotor: rows a and b, columns x and y.

    Force balance F_a + F_b = W and moment balance z_a F_a + z_b F_b = z_L W."""
    span = position_b - position_a
    if not span != 0.0:
        raise StaticsError(f"the bearings sit at the same position z = {position_a!r} m: no lever")
    w = np.asarray(load, dtype=float)
    share_b = (load_position - position_a) / span
    return np.array([(1.0 - share_b) * w, share_b * w])


def _cage_angles(n_balls: int, cage_angle) -> np.ndarray:
    if cage_angle is not None:
        return np.array([float(cage_angle)])
    return 2.0 * math.pi / n_balls * np.arange(ANGLES_PER_PITCH) / ANGLES_PER_PITCH


def _contacts(support: Support, deflection, angles):
    """(mean force, mean Jacobian, mean potential) of the Hertz contacts at ``deflection`` over the
    cage angles ``angles``; the force from rotorbearing.bearing.contact.bearing_force, the Jacobian and the
    potential sum 2/5 K delta^2.5 from the same sum written here."""
    x, y = float(deflection[0]), float(deflection[1])
    ball_cos, ball_sin = contact.ball_tables(support.n_balls)
    force = np.zeros(2)
    for psi in angles:
        fx, fy, _, _ = contact.bearing_force(x, y, math.cos(psi), math.sin(psi), support.radial_clearance,
                                            support.contact_stiffness, ball_cos, ball_sin)
        force += (fx, fy)
    theta = 2.0 * np.pi * np.arange(support.n_balls)[None, :] / support.n_balls + angles[:, None]
    c, s = np.cos(theta), np.sin(theta)
    delta = np.clip(x * c + y * s - support.radial_clearance, 0.0, None)
    k = 1.5 * support.contact_stiffness * np.sqrt(delta)
    jacobian = np.array([[np.sum(k * c * c), np.sum(k * c * s)], [np.sum(k * c * s), np.sum(k * s * s)]])
    potential = 0.4 * support.contact_stiffness * np.sum(delta ** 2.5)
    n = len(angles)
    return force / n, jacobian / n, potential / n


def static_deflection(support: Support, share, cage_angle=None) -> np.ndarray:
    """The station's deflection (x_s, y_s) [m] at which its bearing carries ``share`` (Fx, Fy) [N]:
    pitch-averaged (``cage_angle=None``, see the module) or with the balls at ``cage_angle``.

    Newton's method on the potential Phi(d) - share.d (convex: its gradient is the force minus the
    share), with backtracking; without load and with clearance any point inside the clearance is
    an equilibrium, and (0, 0) is returned."""
    share = np.asarray(share, dtype=float)
    angles = _cage_angles(support.n_balls, cage_angle)
    size = float(np.hypot(*share))
    if size == 0.0:
        return np.zeros(2)
    if not support.contact_stiffness > 0.0:
        raise StaticsError(f"a bearing of contact stiffness {support.contact_stiffness!r} N/m^1.5 carries no load")
    # all of the share on one ball: too deep a start, so that several balls carry
    d = share / size * (max(support.radial_clearance, 0.0) + (size / support.contact_stiffness) ** (2.0 / 3.0))

    force, jacobian, potential = _contacts(support, d, angles)
    for _ in range(MAX_NEWTON_STEPS):
        residual = share - force
        if np.hypot(*residual) <= FORCE_RTOL * size:
            return d
        scale = np.trace(jacobian)
        if scale > 0.0:
            step = np.linalg.solve(jacobian + 1e-12 * scale * np.eye(2), residual)
        else:                   # no ball touches: move along the share
            step = share / size * (size / support.contact_stiffness) ** (2.0 / 3.0)
        # a step is taken when it lowers the residual (near the root, where the potential's change
        # is below its roundoff) or the objective by Armijo's rule (far from it); else halved
        value, t = potential - share @ d, 1.0
        while True:
            trial = _contacts(support, d + t * step, angles)
            if np.hypot(*(share - trial[0])) < np.hypot(*residual) or t < 1e-12 or \
                    trial[2] - share @ (d + t * step) <= value - 1e-4 * t * (residual @ step):
                break
            t *= 0.5
        d = d + t * step
        force, jacobian, potential = trial
    raise StaticsError(f"no static equilibrium found for a share of ({share[0]:.6g}, {share[1]:.6g}) N "
                       f"in {MAX_NEWTON_STEPS} Newton steps")


def support_stiffness(support: Support, deflection, cage_angle=None) -> np.ndarray:
    """The 2x2 stiffness d(Fx, Fy)/d(x_s, y_s) [N/m] at ``deflection``: pitch-averaged
    (``cage_angle=None``) or at ``cage_angle``; the analytic derivative of the Hertz sum."""
    return _contacts(support, deflection, _cage_angles(support.n_balls, cage_angle))[1]


@dataclass(frozen=True)
class Equilibrium:
    """The static state of the rotor on its two bearings."""
    forces: np.ndarray       # N, (2, 2): each bearing's static force (Fx, Fy), the lever rule
    deflections: np.ndarray  # m, (2, 2): each station's (x_s, y_s)
    stiffness: np.ndarray    # N/m, (2, 2, 2): each bearing's 2x2 stiffness there
    q: np.ndarray            # (x, y, tilt_x, tilt_y) [m, m, rad, rad] of the centre of mass
    cage_angles: tuple       # the cage angle of each bearing, or (None, None): pitch-averaged


def transform(z: float) -> np.ndarray:
    """T(z): the station's (x_s, y_s) from q = (x, y, tilt_x, tilt_y)."""
    return np.array([[1.0, 0.0, 0.0, z], [0.0, 1.0, -z, 0.0]])


def equilibrium(rotor: RigidRotor, cage_angles=(None, None)) -> Equilibrium:
    """The static equilibrium: the lever rule's forces, each station's deflection and stiffness."""
    a, b = rotor.supports
    forces = lever_rule(rotor.load, rotor.load_position, a.position, b.position)
    deflections = np.array([static_deflection(s, f, angle) for s, f, angle in zip(rotor.supports, forces, cage_angles)])
    stiffness = np.array([support_stiffness(s, d, angle)
                          for s, d, angle in zip(rotor.supports, deflections, cage_angles)])
    # the four station coordinates are T_a q and T_b q: solve for q
    q = np.linalg.solve(np.vstack([transform(a.position), transform(b.position)]), deflections.ravel())
    return Equilibrium(forces=forces, deflections=deflections, stiffness=stiffness, q=q,
                       cage_angles=tuple(cage_angles))


# -- the linear system -----------------------------------------------------------------

@dataclass(frozen=True)
class Matrices:
    """M q'' + (C + Omega G) q' + K q = 0 in q = (x, y, tilt_x, tilt_y)."""
    mass: np.ndarray
    gyroscopic: np.ndarray   # per unit speed [kg.m^2]
    stiffness: np.ndarray
    damping: np.ndarray


def matrices(rotor: RigidRotor, eq: Equilibrium | None = None) -> Matrices:
    eq = eq if eq is not None else equilibrium(rotor)
    m, it, ip = rotor.mass, rotor.transverse_inertia, rotor.polar_inertia
    k = np.zeros((4, 4))
    c = np.zeros((4, 4))
    for support, ks in zip(rotor.supports, eq.stiffness):
        t = transform(support.position)
        k += t.T @ ks @ t
        c += support.damping * (t.T @ t)
    g = np.zeros((4, 4))
    g[2, 3], g[3, 2] = ip, -ip
    return Matrices(mass=np.diag([m, m, it, it]), gyroscopic=g, stiffness=k, damping=c)


@dataclass(frozen=True)
class Mode:
    """One natural mode at one speed."""
    label: str                  # e.g. "conical forward" (see MODE_LABELS)
    frequency_hz: float         # the damped natural frequency |Im lambda| / 2 pi
    damping_ratio: float        # -Re lambda / |lambda| (0 undamped)
    translation_fraction: float  # of the mode's kinetic energy in x, y (cylindrical: > 1/2)
    x_fraction: float           # of the kinetic energy in the motion along x (x and tilt_y)
    whirl_ratio: float          # (F - B)/(F + B) of the forward and backward whirl energies: +1 a
    #                             forward circle, -1 a backward one, 0 a straight line
    orbit_ellipticity: float    # minor over major semi-axis of the orbit at the bearing station that moves
    #                             most (see orbit_ellipticity): 1 a circle, 0 a straight line
    shape: np.ndarray = field(repr=False)  # complex (x, y, tilt_x, tilt_y), unit norm


def _state_matrix(mats: Matrices, speed: float, damping: bool) -> np.ndarray:
    inv_m = np.linalg.inv(mats.mass)
    velocity = speed * mats.gyroscopic + (mats.damping if damping else 0.0)
    return np.block([[np.zeros((4, 4)), np.eye(4)], [-inv_m @ mats.stiffness, -inv_m @ velocity]])


def _energies(mats: Matrices, v: np.ndarray) -> tuple[float, float, float]:
    """(translation fraction, x fraction, whirl ratio) of a mode shape v ~ e^{i nu t}, nu > 0.

    Each pair of coordinates (a, b) moves as Re(a e^{i nu t}) + i Re(b e^{i nu t}) =
    (a + i b)/2 e^{i nu t} + conj(a - i b)/2 e^{-i nu t}: a forward circle of |a + i b|/2 and a
    backward one of |a - i b|/2; (tilt_x, tilt_y) whirls as the stations do (x_s + i y_s =
    -i z (tilt_x + i tilt_y)).  Energies are weighted by m and It."""
    m, it = mats.mass[0, 0], mats.mass[2, 2]
    e = np.array([m, m, it, it]) * np.abs(v) ** 2
    forward = m * abs(v[0] + 1j * v[1]) ** 2 + it * abs(v[2] + 1j * v[3]) ** 2
    backward = m * abs(v[0] - 1j * v[1]) ** 2 + it * abs(v[2] - 1j * v[3]) ** 2
    total = e.sum()
    return (e[0] + e[1]) / total, (e[0] + e[3]) / total, (forward - backward) / (forward + backward)


def orbit_ellipticity(rotor: RigidRotor, v: np.ndarray) -> float:
    """Minor over major semi-axis of the orbit of mode shape ``v`` ~ e^{i nu t} at the bearing station
    that moves most.  The station moves by (x_s, y_s) = T(z) v, its whirl a forward circle of radius
    r_f = |x_s + i y_s|/2 and a backward one of r_b = |x_s - i y_s|/2 (see _energies), so its orbit is
    the ellipse of semi-axes r_f + r_b and |r_f - r_b|."""
    best = None
    for support in rotor.supports:
        xs, ys = transform(support.position) @ v
        forward, backward = abs(xs + 1j * ys) / 2.0, abs(xs - 1j * ys) / 2.0
        major = forward + backward
        if best is None or major > best[0]:
            best = (major, abs(forward - backward))
    return best[1] / best[0] if best[0] > 0.0 else 0.0


def modes(rotor: RigidRotor, speed: float, damping: bool = False, eq: Equilibrium | None = None,
          mats: Matrices | None = None) -> list[Mode]:
    """The natural modes at ``speed`` [rad/s] from the 8x8 state-space eigenproblem, lowest first.

    Labels: the two modes of most translational kinetic energy are the cylindrical ones, the
    other two the conical; of each pair, the one whirling more forward by its shape's whirl ratio
    is the forward mode (on a tie, at rest, the higher).  Where the bearings are much stiffer
    along the load than across it, the modes are flat ellipses (whirl ratio near 0) along x or y:
    the label then names the sense of a nearly straight motion, and ``x_fraction`` says which
    way it moves.  With ``damping`` the bearings' damping is in; an overdamped mode is left out,
    and the labels are then by translation fraction > 1/2 and the sign of the whirl ratio."""
    mats = mats if mats is not None else matrices(rotor, eq)
    values, vectors = np.linalg.eig(_state_matrix(mats, speed, damping))
    found = []
    for lam, vec in zip(values, vectors.T):
        if lam.imag > 0.0:
            shape = vec[:4] / np.linalg.norm(vec[:4])
            found.append((lam, shape, *_energies(mats, shape)))
    if len(found) == 4:
        order = sorted(range(4), key=lambda i: -found[i][2])
        pairs = {KINDS[0]: order[:2], KINDS[1]: order[2:]}
    else:
        pairs = {kind: [i for i in range(len(found)) if (found[i][2] > 0.5) == (kind == KINDS[0])] for kind in KINDS}
    result = []
    for kind, pair in pairs.items():
        pair.sort(key=lambda i: (round(found[i][4], 9), found[i][0].imag))
        for rank, i in enumerate(pair):
            lam, shape, translation, along_x, ratio = found[i]
            whirl = WHIRLS[rank] if len(pair) == 2 else WHIRLS[int(ratio > 0.0)]
            result.append(Mode(label=f"{kind} {whirl}", frequency_hz=lam.imag / (2.0 * math.pi),
                               damping_ratio=-lam.real / abs(lam), translation_fraction=translation,
                               x_fraction=along_x, whirl_ratio=ratio,
                               orbit_ellipticity=orbit_ellipticity(rotor, shape), shape=shape))
    return sorted(result, key=lambda mode: mode.frequency_hz)


def mode_frequency(rotor: RigidRotor, speed: float, label: str, damping: bool = False,
                   mats: Matrices | None = None) -> float:
    """The natural frequency [Hz] of the mode ``label`` at ``speed`` [rad/s]."""
    for mode in modes(rotor, speed, damping, mats=mats):
        if mode.label == label:
            return mode.frequency_hz
    raise StaticsError(f"no {label} mode at {speed!r} rad/s")


# -- the Campbell diagram --------------------------------------------------------------

@dataclass(frozen=True)
class Crossing:
    """Where an excitation line meets a natural frequency."""
    mode: str
    line: str
    speed: float          # rad/s
    frequency_hz: float

    @property
    def speed_rpm(self) -> float:
        return self.speed * 60.0 / (2.0 * math.pi)


@dataclass(frozen=True)
class Campbell:
    speeds: np.ndarray            # rad/s
    frequencies: dict             # mode label -> natural frequency [Hz] at each speed
    x_fractions: dict             # mode label -> its kinetic energy's fraction along x at each speed
    ellipticities: dict           # mode label -> its orbit's minor over major semi-axis at each speed
    lines: dict                   # line name -> its frequency per rad/s of speed [Hz.s/rad]
    crossings: list               # Crossing, by speed

    @property
    def speeds_rpm(self) -> np.ndarray:
        return self.speeds * 60.0 / (2.0 * math.pi)

    def line(self, name: str) -> np.ndarray:
        """The excitation line ``name``'s frequency [Hz] at each speed."""
        return self.lines[name] * self.speeds


def excitation_lines(rotor: RigidRotor, names=("bearing_a", "bearing_b")) -> dict:
    """The 1x line and each bearing's varying-compliance line f_vc = N f_cage with its half and
    its 2x, as frequency per rad/s of speed: "f_vc/2", "f_vc" and "2 f_vc" where the bearings share
    them (the same ball count and cage ratio), else "f_vc/2 bearing_a", "f_vc bearing_a", ... of each.
    The stiffness varies at f_vc, so a mode at f_vc/2 is the principal parametric resonance (the
    Mathieu equation's first instability tongue), at f_vc the varying compliance forces it directly."""
    lines = {"1x": 1.0 / (2.0 * math.pi)}
    per_speed = [support.f_vc_per_speed() for support in rotor.supports]
    shared = len(set(per_speed)) == 1
    for name, value in zip(names, per_speed):
        whose = "" if shared else f" {name}"
        lines[f"f_vc/2{whose}"] = 0.5 * value
        lines[f"f_vc{whose}"] = value
        lines[f"2 f_vc{whose}"] = 2.0 * value
    return lines


def campbell(rotor: RigidRotor, speeds, damping: bool = False, eq: Equilibrium | None = None) -> Campbell:
    """The natural frequencies against speed [rad/s], the excitation lines, and their crossings
    (a sign change of mode minus line between two speeds of the grid, refined by Brent's method
    on the eigenproblem; a line that touches a mode without crossing it is not found)."""
    speeds = np.asarray(speeds, dtype=float)
    mats = matrices(rotor, eq)
    table = {label: np.full(speeds.shape, np.nan) for label in MODE_LABELS}
    along_x = {label: np.full(speeds.shape, np.nan) for label in MODE_LABELS}
    ellipticity = {label: np.full(speeds.shape, np.nan) for label in MODE_LABELS}
    for i, speed in enumerate(speeds):
        for mode in modes(rotor, speed, damping, mats=mats):
            table[mode.label][i] = mode.frequency_hz
            along_x[mode.label][i] = mode.x_fraction
            ellipticity[mode.label][i] = mode.orbit_ellipticity
    lines = excitation_lines(rotor)
    crossings = []
    for label, freq in table.items():
        for name, per_speed in lines.items():
            gap = freq - per_speed * speeds
            for i in np.nonzero(np.sign(gap[:-1]) * np.sign(gap[1:]) < 0)[0]:
                def g(speed, label=label, per_speed=per_speed):
                    return mode_frequency(rotor, speed, label, damping, mats) - per_speed * speed
                speed = brentq(g, speeds[i], speeds[i + 1], xtol=1e-9, rtol=1e-12)
                crossings.append(Crossing(mode=label, line=name, speed=speed, frequency_hz=per_speed * speed))
            for i in np.nonzero(gap == 0.0)[0]:
                crossings.append(Crossing(mode=label, line=name, speed=speeds[i], frequency_hz=freq[i]))
    crossings.sort(key=lambda c: (c.speed, c.mode, c.line))
    return Campbell(speeds=speeds, frequencies=table, x_fractions=along_x, ellipticities=ellipticity, lines=lines,
                    crossings=crossings)
