"""The rotor on two bearings (TwoBearingRotor) against independent results: the paper's one-bearing
model it reduces to, the lever rule, the linearised 4x4 system's natural frequencies, the gyroscopic
split of the conical whirl, and the forced response to a couple unbalance.

Every reference is computed here from its own formula; only ``contact.bearing_force`` (the paper's
eqs. 8-9, tested in test_kernel.py) is shared with the model.
"""
import math

import numpy as np
import pytest

from rotorbearing import Inputs, RotorBearingModel, RotorBearingParameters, simulate as one_bearing_run
from rotorbearing.stepping import DivergenceError
from rotorbearing.errors import ParameterError
from rotorbearing.two_bearing.model import TwoBearingInputs, TwoBearingRotorModel, simulate
from rotorbearing.two_bearing.parameters import TwoBearingRotorParameters

K = RotorBearingParameters().contact_stiffness
N_BALLS = RotorBearingParameters().n_balls
SETTLED = 0.1      # s: the start transient is gone by then (damped at 100 N.s/m per bearing)


def symmetric(**changes):
    return TwoBearingRotorParameters().replace(**changes)


def half_model(**changes):
    """The paper's model carrying half the rotor: half the mass, the load and the unbalance."""
    return RotorBearingParameters(rotor_mass=0.6, radial_load=3.0, damping=100.0, **changes)


def settled(values, time):
    return values[time >= SETTLED]


# -- reduction to the paper's model ------------------------------------------------------------------------
@pytest.mark.parametrize("case", ["plain", "unbalance", "outer defect", "waviness"])
def test_symmetric_rotor_moves_as_the_paper_model_with_half_the_rotor(case):
    """Identical bearings at +-z, load and unbalance at the centre: each station moves as the paper's
    one-bearing model with half the mass, load and unbalance, and the tilts stay exactly zero."""
    bearing, rotor, half = {}, {}, {}
    if case == "unbalance":
        rotor, half = {"static_unbalance": 2e-5}, {"unbalance": 1e-5}
    elif case == "outer defect":
        bearing = {"defect_location": 1, "defect_width": 1e-3, "defect_depth": 5e-6, "defect_angle": 0.3}
    elif case == "waviness":
        bearing = {"outer_waviness_order": 12, "outer_waviness_amplitude": 2e-7, "inner_waviness_order": 9,
                   "inner_waviness_amplitude": 1e-7}
    p = symmetric(**rotor, **{f"{b}.{n}": v for b in ("bearing_a", "bearing_b") for n, v in bearing.items()})
    two = simulate(p, stop_time=0.3, output_interval=1e-4)
    one = one_bearing_run(half_model(**half, **bearing), stop_time=0.3, output_interval=1e-4)
    # the two kernels sum the forces and (with waviness) turn the fault phases in different, equally
    # exact orders; the start transient amplifies those rounding differences for a while (to 1e-8 of
    # the response with waviness, at 0.1 s), the settled response (from 0.2 s) does not
    keep = one["time"] >= 0.2
    for b in ("bearing_a", "bearing_b"):
        for c in ("x", "y", "bearing_force_x", "bearing_force_y"):
            scale = np.ptp(one[c][keep])
            assert scale > 1e-9
            assert np.max(np.abs(two[f"{b}.{c}"][keep] - one[c][keep])) <= 1e-9 * scale
    assert np.all(two["tilt_x"] == 0.0) and np.all(two["tilt_y"] == 0.0)


def test_symmetric_rotor_on_a_speed_ramp_moves_as_the_paper_model():
    """The same through the steppable model, accelerating (the unbalance's tangential term too)."""
    p = symmetric(static_unbalance=2e-5)
    two = TwoBearingRotorModel(p)
    one = RotorBearingModel(half_model(unbalance=1e-5))
    omega, alpha, dt = 100.0, 2000.0, 1e-3
    worst = 0.0
    for k in range(200):
        speed = omega + alpha * k * dt
        two.advance(dt, TwoBearingInputs(omega=speed, alpha=alpha))
        one.advance(dt, Inputs(omega=speed, alpha=alpha))
        worst = max(worst, abs(two.state[0] - one.state[0]), abs(two.state[1] - one.state[1]))
        assert two.state[4] == 0.0 and two.state[5] == 0.0
    assert worst <= 1e-9 * 1e-7 * 10     # 1e-9 of a response of some 1e-6 m
    assert two.state[8] == pytest.approx(one.state[4], rel=1e-14)
    assert two.state[9] == pytest.approx(one.state[5], rel=1e-14)


def test_an_off_centre_load_tilts_the_rotor():
    """The reduction is a property of the symmetric case only: a load off the centre tilts the rotor and
    the stations move apart (what a model without the tilt coupling would miss)."""
    r = simulate(symmetric(load_position=0.02), stop_time=0.2, output_interval=1e-4)
    assert abs(np.mean(settled(r["tilt_y"], r["time"]))) > 1e-6
    assert np.mean(settled(r["bearing_b.x"], r["time"])) > np.mean(settled(r["bearing_a.x"], r["time"]))


# -- statics --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("z_load", [-0.03, 0.015, 0.06])
def test_mean_bearing_forces_follow_the_lever_rule(z_load):
    """A rigid rotor on two supports is statically determinate: F_a = W (z_b - z_L)/(z_b - z_a),
    F_b = W (z_L - z_a)/(z_b - z_a), whatever the stiffness; the run's mean forces over whole
    periods of the varying compliance must be those, within 1e-3 of the load."""
    load, za, zb = 20.0, -0.035, 0.045
    p = symmetric(radial_load=load, load_position=z_load, bearing_a_position=za, bearing_b_position=zb,
                  **{"bearing_b.n_balls": 9})
    r = simulate(p, stop_time=0.4, output_interval=1e-5)
    keep = r["time"] >= 0.2
    expected = {"bearing_a": load * (zb - z_load) / (zb - za), "bearing_b": load * (z_load - za) / (zb - za)}
    for b, force in expected.items():
        assert abs(np.mean(r[f"{b}.bearing_force_x"][keep]) - force) <= 1e-3 * load
        assert abs(np.mean(r[f"{b}.bearing_force_y"][keep])) <= 1e-3 * load


# -- linear dynamics about a preloaded equilibrium --------------------------------------------------------
PRELOAD = 5e-6     # m: negative clearance, every ball in contact


def preloaded_model(p):
    model = TwoBearingRotorModel(p)
    for i in range(2):
        model.set_clearance(i, -PRELOAD)
    return model


def ball_stiffness():
    """dQ/d(delta) of a ball at the preload: Q = K delta^1.5."""
    return 1.5 * K * math.sqrt(PRELOAD)


def bearing_stiffness():
    """Radial stiffness of a bearing whose balls all sit at the preload: (N/2) k_ball for N >= 3
    (sum of cos^2 over equally spaced balls)."""
    return 0.5 * N_BALLS * ball_stiffness()


def stiffness_4x4(za, zb):
    """In (x, y, tilt_x, tilt_y), with x_s = x + z tilt_y and y_s = y - z tilt_x."""
    k = bearing_stiffness()
    s0, s1, s2 = 2 * k, k * (za + zb), k * (za * za + zb * zb)
    return np.array([[s0, 0, 0, s1], [0, s0, -s1, 0], [0, -s1, s2, 0], [s1, 0, 0, s2]])


def record(model, inputs, dt, n):
    out = np.empty((n + 1, 11))
    out[0] = model.state
    for k in range(n):
        model.advance(dt, inputs)
        out[k + 1] = model.state
    return out


def crossing_frequency(signal, dt):
    """Frequency [Hz] from the upward zero crossings (linearly interpolated), first to last."""
    s = signal - np.mean(signal)
    up = np.nonzero((s[:-1] < 0) & (s[1:] >= 0))[0]
    times = (up - s[up] / (s[up + 1] - s[up])) * dt
    return (len(times) - 1) / (times[-1] - times[0])


def test_natural_frequencies_match_the_linearised_4x4_system():
    """At standstill (no gyroscopic term, no cage motion), bearings at unequal distances so that the
    cylindrical and conical motions couple: started along each eigenvector of M^-1 K, the rotor
    oscillates at that eigenvalue's frequency.  With isotropic bearings the 4x4 system falls into
    the planes (x, tilt_y) and (y, tilt_x), each eigenvalue twice: each plane's modes are run."""
    za, zb = -0.03, 0.05
    p = symmetric(radial_load=0.0, bearing_a_position=za, bearing_b_position=zb, x_start=0.0, y_start=0.0,
                  transverse_inertia=8e-4, polar_inertia=3.6e-4, solver_step=1e-6,
                  **{f"{b}.damping": 0.0 for b in ("bearing_a", "bearing_b")})
    mass = np.diag([p.rotor_mass, p.rotor_mass, p.transverse_inertia, p.transverse_inertia])
    stiffness = stiffness_4x4(za, zb)
    all_values = np.sort(np.linalg.eigvals(np.linalg.solve(mass, stiffness)).real)
    dt = 1e-5
    measured_all = []
    for plane in ((0, 3), (1, 2)):      # (x, tilt_y) and (y, tilt_x): the coupling's sign differs
        idx = np.ix_(plane, plane)
        values, vectors = np.linalg.eig(np.linalg.solve(mass[idx], stiffness[idx]))
        assert values.real.min() < 0.5 * values.real.max()           # two distinct modes in the plane
        for j in range(2):
            expected = math.sqrt(values[j].real) / (2 * math.pi)
            shape = vectors[:, j].real
            shape = shape / max(abs(shape[0]), abs(shape[1] * 0.05)) * 1e-8   # about 10 nm at a station
            start = {("x_start", "y_start")[plane[0]]: shape[0],
                     ("tilt_y_start" if plane[1] == 3 else "tilt_x_start"): shape[1]}
            model = preloaded_model(p.replace(**start))
            states = record(model, TwoBearingInputs(omega=0.0), dt, 20000)
            translation, tilt = states[:, plane[0]], states[:, 4 + (plane[1] == 3)]
            measured = crossing_frequency(translation, dt)
            assert measured == pytest.approx(expected, rel=2e-5)
            measured_all.append(measured)
            # the mode keeps its shape: the ratio of tilt to translation stays the eigenvector's
            ratio = np.dot(tilt, translation) / np.dot(translation, translation)
            assert ratio == pytest.approx(shape[1] / shape[0], rel=1e-3)
    # the four measured frequencies are the 4x4 system's (each plane's pair, twice)
    assert np.allclose(np.sort((2 * np.pi * np.array(measured_all)) ** 2), all_values, rtol=4e-5)


def whirl_rate(states, dt):
    """Mean rate [rad/s] at which r = tilt_x + i tilt_y winds round, first sample to last."""
    phase = np.unwrap(np.angle(states[:, 4] + 1j * states[:, 5]))
    return (phase[-1] - phase[0]) / (dt * (len(phase) - 1))


@pytest.mark.parametrize("speed", [2000.0, 4000.0])
def test_conical_whirl_splits_by_the_gyroscopic_moment(speed):
    """Symmetric, preloaded, unloaded: the conical mode solves I_t nu^2 -+ I_p Omega nu - k_theta = 0,
    k_theta = 2 k z^2; forward whirl (with the spin) stiffens, backward softens, and
    nu_f - nu_b = I_p Omega / I_t."""
    z, it, ip = 0.04, 1e-3, 1.8e-3
    p = symmetric(radial_load=0.0, x_start=0.0, y_start=0.0, transverse_inertia=it, polar_inertia=ip,
                  solver_step=1e-6, **{f"{b}.damping": 0.0 for b in ("bearing_a", "bearing_b")})
    k_theta = 2 * bearing_stiffness() * z * z
    gyro = ip * speed
    forward = (gyro + math.sqrt(gyro ** 2 + 4 * it * k_theta)) / (2 * it)
    backward = (-gyro + math.sqrt(gyro ** 2 + 4 * it * k_theta)) / (2 * it)
    assert forward - backward == pytest.approx(gyro / it, rel=1e-12)
    dt = 1e-5
    for nu in (forward, -backward):     # r = A e^{i nu t}: tilt_x = A, tilt_rate_y = nu A
        amplitude = 1e-8 / z
        model = preloaded_model(p.replace(tilt_x_start=amplitude, tilt_rate_y_start=nu * amplitude))
        states = record(model, TwoBearingInputs(omega=speed), dt, 20000)
        assert whirl_rate(states, dt) == pytest.approx(nu, rel=1e-5)
        assert np.max(np.abs(states[:, 0])) < 1e-3 * 1e-8      # the conical mode alone: the centre stays


def test_couple_unbalance_drives_the_conical_mode_with_antiphase_bearing_forces():
    """A couple unbalance U_c at speed Omega (symmetric, preloaded, unloaded): the forced forward whirl
    tilt = U_c Omega^2 / (k_theta - (I_t - I_p) Omega^2 + i c_theta Omega), c_theta = 2 c z^2; the centre
    stays put and the two bearings' 1x forces are equal and opposite."""
    z, speed, couple, damping = 0.04, 576.0, 3e-7, 100.0
    p = symmetric(radial_load=0.0, x_start=0.0, y_start=0.0, couple_unbalance=couple, solver_step=2e-6)
    k_theta = 2 * bearing_stiffness() * z * z
    tilt = couple * speed ** 2 / (k_theta - (p.transverse_inertia - p.polar_inertia) * speed ** 2
                                  + 1j * 2 * damping * z * z * speed)
    model = preloaded_model(p)
    period = 2 * math.pi / speed
    dt = period / 200
    record(model, TwoBearingInputs(omega=speed), dt, 200 * 60)       # 60 turns: the transient is gone
    states, forces = [], []
    for _ in range(200 * 20):
        model.advance(dt, TwoBearingInputs(omega=speed))
        row = model.record(TwoBearingInputs(omega=speed))
        states.append(model.state.copy())
        forces.append([row["bearing_a.bearing_force_x"] + 1j * row["bearing_a.bearing_force_y"],
                       row["bearing_b.bearing_force_x"] + 1j * row["bearing_b.bearing_force_y"]])
    states, forces = np.array(states), np.array(forces)
    r = states[:, 4] + 1j * states[:, 5]
    turn = np.exp(-1j * states[:, 8])          # the rotor's angle: 1x components
    measured = np.mean(r * turn)
    # r = tilt_x + i tilt_y; the couple's moment My = Mc cos(phi), Mx = -Mc sin(phi) drives tilt_y ~ cos, tilt_x ~ -sin
    assert abs(measured) == pytest.approx(abs(tilt), rel=2e-3)
    one_x = np.mean(forces * turn[:, None], axis=0)
    assert abs(one_x[0] + one_x[1]) <= 1e-3 * abs(one_x[0])
    assert abs(one_x[0]) == pytest.approx(bearing_stiffness() * z * abs(tilt), rel=3e-3)
    assert np.max(np.abs(states[:, 0])) <= 1e-3 * z * abs(tilt)


def test_ball_loads_add_up_to_each_bearing_force():
    """What the FMI 3.0 ball_loads arrays hold: each ball's load along its angle sums to the force."""
    from rotorbearing.two_bearing import kernel as two_bearing
    model = TwoBearingRotorModel(symmetric(load_position=0.02, **{"bearing_b.n_balls": 9}))
    model.advance(0.0123, TwoBearingInputs())
    row = model.record(TwoBearingInputs())
    for i, b in enumerate(("bearing_a", "bearing_b")):
        n = model.bearing_params(i).n_balls
        loads = np.zeros(n)
        psi = model.state[two_bearing.S_CAGE_A + i]
        two_bearing.station_ball_loads(model.state, psi, model.bearings[i], model.faults[i], loads)
        angles = psi + 2 * np.pi * np.arange(n) / n
        assert np.count_nonzero(loads) == row[f"{b}.n_loaded_balls"] >= 1
        assert np.sum(loads * np.cos(angles)) == pytest.approx(row[f"{b}.bearing_force_x"], rel=1e-12)
        assert np.sum(loads * np.sin(angles)) == pytest.approx(row[f"{b}.bearing_force_y"], rel=1e-9, abs=1e-12)
        assert loads.max() == row[f"{b}.max_ball_load"]


# -- bad input ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("changes, words", [
    ({"bearing_b_position": -0.05}, "bearing_b_position = -0.05 is not allowed"),
    ({"polar_inertia": 1.0}, "polar_inertia = 1.0 is not allowed"),
    ({"bearing_a.n_balls": 0}, "bearing_a.n_balls = 0 is not allowed"),
    ({"bearing_b.radial_clearance": -3e-5}, "bearing_b.radial_clearance = -3e-05 is not allowed"),
    ({"bearing_c.damping": 1.0}, "unknown parameter 'bearing_c.damping'"),
    ({"unbalance": 1.0}, "unknown parameter 'unbalance'"),
    ({"tilt_x_start": 0.01}, "tilt_x_start = 0.01, tilt_y_start = 0.0 are not allowed"),
])
def test_bad_parameters_are_refused_by_name(changes, words):
    with pytest.raises(ParameterError) as error:
        TwoBearingRotorParameters().replace(**changes)
    assert words in str(error.value)


def test_divergence_is_reported_not_returned():
    p = symmetric(radial_load=5e4, **{f"{b}.damping": 0.0 for b in ("bearing_a", "bearing_b")}, solver_step=1e-4)
    with pytest.raises(DivergenceError, match="diverged"):
        simulate(p, stop_time=0.05, output_interval=1e-4)
