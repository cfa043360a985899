"""The three-dimensional contact in the rotor's kernel (contact_model 1): its force against the
quasi-static calculator's geometry, its settled response against the quasi-static equilibrium, its
axial natural frequency against the linearisation, and its radial limit against the paper's kernel."""
import math

import numpy as np
import pytest
from scipy.optimize import brentq

import rotorbearing as rb
from rotorbearing.bearing import contact, quasi_static as qs
from rotorbearing.bearing.contact_3d import bearing_force_3d
from rotorbearing.errors import ParameterError
from rotorbearing.one_bearing.model import RotorBearingInputs, RotorBearingModel, axial_constants, simulate

PRELOADED = dict(contact_model=1, axial_preload=50.0, damping=200.0)


def _kernel_force(p, q, cage_angle):
    groove_distance, lever, _ = axial_constants(p)
    ball_cos, ball_sin = contact.ball_tables(p.n_balls)
    fx, fy, fz, mx, my, n, largest = bearing_force_3d(q[0], q[1], q[2], math.cos(cage_angle), math.sin(cage_angle),
                                                      p.radial_clearance, p.contact_stiffness, groove_distance, lever,
                                                      ball_cos, ball_sin)
    return np.array([fx, fy, fz, mx, my]), n, largest


@pytest.mark.parametrize("clearance", [0.0, 2e-6, -1e-6])
def test_kernel_force_is_the_calculators_at_no_tilt(clearance):
    """The kernel's per-ball arithmetic (no trigonometry) against quasi_static.ball_state's (atan2, numpy)
    at 200 displacements: a sign of the moment, a lever or an axial projection wrong fails it."""
    p = rb.RotorBearingParameters(contact_model=1, radial_clearance=clearance)
    g = qs.BearingGeometry.of(p)
    rng = np.random.default_rng(3)
    rounding = 16 * np.finfo(float).eps * g.groove_distance     # of a deflection: A_j - A, both A-sized
    worst = 0.0
    for _ in range(200):
        q = np.array([*rng.uniform(-6e-6, 6e-6, 2), rng.uniform(-6e-5, 6e-5), 0.0, 0.0])
        cage = rng.uniform(0, 2 * math.pi)
        state = qs.ball_state(g, q, cage)
        force, n_loaded, largest = _kernel_force(p, q, cage)
        # each ball's load to dQ/d(delta) times the deflection's rounding
        bound = float(np.sum(1.5 * p.contact_stiffness * np.sqrt(np.maximum(state.deflections, 0.0)))) * rounding
        if bound == 0.0:                    # no ball loaded: no force at all
            assert np.all(force == 0.0) and np.all(state.force == 0.0)
            continue
        worst = max(worst, np.max(np.abs(force[:3] - state.force[:3])) / bound,
                    np.max(np.abs(force[3:] - state.force[3:])) / (bound * g.centre_radius))
        assert n_loaded == np.count_nonzero(state.loads > 0.0)
        deflection = (largest / p.contact_stiffness) ** (2 / 3)
        assert abs(deflection - max(np.max(state.deflections), 0.0)) <= rounding
    assert worst < 1.0


def test_settled_response_is_the_quasi_static_equilibrium():
    """With the rotor still (no unbalance) the run settles where the calculator's equilibrium is, with its
    tilt held: the rotor's x and z, the balls' axial force and their moment, to 1e-9."""
    p = rb.RotorBearingParameters(**PRELOADED, axial_load=-20.0)
    r = simulate(p, stop_time=0.3, output_interval=1e-3)
    last = r[-1]
    g = qs.BearingGeometry.of(p)
    state = qs.equilibrium(g, (p.radial_load, 0.0, 30.0, 0.0, 0.0), float(last["cage_angle"]),
                           free=(True, True, True, False, False))
    assert last["x"] == pytest.approx(state.displacement[0], rel=1e-9)
    assert last["z"] == pytest.approx(state.displacement[2], rel=1e-9)
    assert last["bearing_force_z"] == pytest.approx(30.0, rel=1e-9)
    assert last["bearing_force_x"] == pytest.approx(p.radial_load, rel=1e-9)
    assert last["bearing_moment_y"] == pytest.approx(state.force[4], rel=1e-7)
    loaded = state.loads > 0.0
    assert last["contact_angle_min"] == pytest.approx(np.min(state.contact_angles[loaded]), rel=1e-8)
    assert last["contact_angle_max"] == pytest.approx(np.max(state.contact_angles[loaded]), rel=1e-8)


def test_axial_natural_frequency_is_the_linearisations():
    """At rest (omega 0, the cage still) and undamped, a small axial push about the preloaded equilibrium
    rings at the eigenfrequencies of K/m, K the calculator's stiffness (x, y, z block) plus the wave
    spring's: the measured axial frequency to 1e-4. A spring in series instead of parallel, or K off by
    1 %, fails it."""
    spring = 5e5
    p = rb.RotorBearingParameters(**{**PRELOADED, "damping": 0.0}, preload_spring_stiffness=spring, omega=0.0,
                                  solver_step=2e-6)
    g = qs.BearingGeometry.of(p)

    def held(axial):
        return qs.equilibrium(g, (p.radial_load, 0.0, axial, 0.0, 0.0), 0.0, free=(True, True, True, False, False))

    # the equilibrium with the spring: the balls carry preload - spring*z
    axial = brentq(lambda f: f - (p.axial_preload - spring * held(f).displacement[2]), 1e-3, p.axial_preload,
                   xtol=1e-13, rtol=1e-15)
    state = held(axial)
    k = state.stiffness[:3, :3] + np.diag([0.0, 0.0, spring])
    values, vectors = np.linalg.eigh(k / p.rotor_mass)
    axial = int(np.argmax(np.abs(vectors[2])))
    expected = math.sqrt(values[axial]) / (2 * math.pi)
    model = RotorBearingModel(p)
    push = 1e-9 * vectors[:, axial]
    model.state[:] = [state.displacement[0] + push[0], state.displacement[1] + push[1], 0, 0, 0, 0,
                      state.displacement[2] + push[2], 0]
    h, n = 2e-6, 50000
    zs = np.empty(n)
    for i in range(n):
        model.advance(h, RotorBearingInputs(omega=0.0))
        zs[i] = model.state[6] - state.displacement[2]
    up = np.nonzero((zs[:-1] < 0) & (zs[1:] >= 0))[0]
    crossings = up + zs[up] / (zs[up] - zs[up + 1])         # linear interpolation between samples
    measured = (len(crossings) - 1) / ((crossings[-1] - crossings[0]) * h)
    assert len(crossings) > 20
    print(f"axial frequency {measured:.6f} Hz, linearisation {expected:.6f} Hz")
    assert measured == pytest.approx(expected, rel=1e-4)
    assert measured / (math.sqrt((values[axial] - spring / p.rotor_mass)) / (2 * math.pi)) > 1.01   # the spring acts


def test_three_dimensional_contact_without_axial_load_is_the_papers():
    """With no axial force the rotor stays at z = 0, where each ball's deflection is the paper's
    x cos + y sin - gamma to rounding: the settled radial response of the paper's case is the radial
    kernel's to 1e-9 of its peak-to-peak."""
    radial = simulate(rb.RotorBearingParameters(), stop_time=0.1, output_interval=1e-4)
    three = simulate(rb.RotorBearingParameters(contact_model=1), stop_time=0.1, output_interval=1e-4)
    settled = radial["time"] > 0.05
    for name in ("x", "y"):
        p2p = np.ptp(radial[name][settled])
        assert np.max(np.abs(three[name][settled] - radial[name][settled])) < 1e-9 * p2p
    assert np.all(three["z"] == 0.0) and np.all(three["bearing_force_z"] == 0.0)


@pytest.mark.parametrize("changes, names", [
    (dict(axial_preload=50.0), "axial_preload = 50.0 is not allowed with contact_model = 0"),
    (dict(axial_load=-1.0), "axial_load = -1.0 is not allowed with contact_model = 0"),
    (dict(z_start=1e-6), "z_start = 1e-06 is not allowed with contact_model = 0"),
    (dict(contact_model=1, defect_location=1, defect_width=1e-3, defect_depth=1e-6),
     "defect_location = 1 is not allowed with contact_model = 1"),
    (dict(contact_model=1, radial_clearance=2e-4), "radial_clearance = 0.0002 is not allowed with contact_model = 1"),
    (dict(contact_model=2), "contact_model = 2 is not allowed: must be an integer in [0, 1]"),
    (dict(contact_model=1, preload_spring_stiffness=-1.0), "preload_spring_stiffness = -1.0 is not allowed"),
])
def test_bad_axial_parameters_are_refused_by_name(changes, names):
    with pytest.raises(ParameterError, match=names.replace("(", r"\(").replace("[", r"\[")):
        rb.RotorBearingParameters(**changes)
