"""What a system-level simulation reads from the bearing: interval statistics,
contact pressure, friction, power and energy, rating life; the friction fed
back to the drive; the drive cycle.  Each checked against an independent
computation."""
import json
import math

import fmpy
import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.special import ellipe, ellipk

import harness
import rotorbearing as rb
from rotorbearing.bearing import friction, hertz, interval_outputs as interval, life

STEP = 1e-2          # the system-level communication step


def _recorded_samples(params, stop_time):
    """Every solver step of a run of the core, recorded (the independent side)."""
    return rb.simulate(params, stop_time=stop_time, output_interval=params.solver_step)


def _palmgren_nmm(nu_cst, n_rpm, dm_mm, f0, fr, c0):
    """Palmgren's friction torque [N.mm], transcribed from Harris & Kotzalas (not the model's code)."""
    m0 = 1e-7 * f0 * (nu_cst * n_rpm) ** (2 / 3) * dm_mm ** 3 if nu_cst * n_rpm >= 2000 else 160e-7 * f0 * dm_mm ** 3
    f1 = 0.0007 * (fr / c0) ** 0.5
    return m0 + f1 * fr * dm_mm


@pytest.mark.parametrize("flavour", ["pythonfmu", "native"])
def test_interval_outputs_are_the_statistics_of_every_solver_step(flavour, fmu_dir):
    # the catalogue's ratings given (the ones from the geometry are checked in test_envelope.py)
    catalogue = {"n_balls": 9, "dynamic_load_rating": 5600.0, "static_load_rating": 2830.0}
    params = rb.RotorBearingParameters(**catalogue)
    stop = 0.3
    path = fmu_dir / "RotorBearing.fmu" if flavour == "pythonfmu" else fmu_dir / "native" / "fmi2" / "RotorBearing.fmu"
    names = list(interval.OUTPUTS)
    fmu = fmpy.simulate_fmu(str(path), stop_time=stop, output_interval=STEP, step_size=STEP,
                            start_values=catalogue, output=names)
    rec = _recorded_samples(params, stop)
    per = int(round(STEP / params.solver_step))
    # the rotor's acceleration at every recorded state, from eqs. 11a/11b (balanced, no external force)
    ax = (params.radial_load - params.damping * rec["vx"] - rec["bearing_force_x"]) / params.rotor_mass
    ay = (-params.damping * rec["vy"] - rec["bearing_force_y"]) / params.rotor_mass
    fr = np.hypot(rec["bearing_force_x"], rec["bearing_force_y"])
    dm = params.inner_race_radius + params.outer_race_radius
    n_rpm = params.speed_rpm
    energy, cube, revolutions = 0.0, 0.0, 0.0
    for i in range(1, len(fmu)):
        s = slice((i - 1) * per, i * per)          # the samples at the start of each solver step of interval i
        x, y = rec["x"][s], rec["y"][s]
        expected = {
            "x_mean": x.mean(), "y_mean": y.mean(), "x_p2p": np.ptp(x), "y_p2p": np.ptp(y),
            "displacement_rms": math.sqrt(np.mean((x - x.mean()) ** 2 + (y - y.mean()) ** 2)),
            "acceleration_rms": math.sqrt(np.mean((ax[s] - ax[s].mean()) ** 2 + (ay[s] - ay[s].mean()) ** 2)),
            "max_ball_load_peak": rec["max_ball_load"][s].max(),
        }
        # friction: Palmgren at each sample, averaged; power = torque x speed at constant speed
        torque = np.mean([_palmgren_nmm(params.lubricant_viscosity * 1e6, n_rpm, dm * 1e3, 1.0, f,
                                        params.static_load_rating) for f in fr[s]]) * 1e-3
        expected["friction_torque"] = torque
        expected["power_loss"] = torque * params.omega
        energy += torque * params.omega * STEP
        expected["energy_loss"] = energy
        cube += np.sum(fr[s] ** 3)
        revolutions += per
        p_equivalent = (cube / revolutions) ** (1 / 3)
        expected["l10_life"] = (params.dynamic_load_rating / p_equivalent) ** 3 * 1e6 / (60 * n_rpm)
        # relative to the size of what is averaged (a mean of y is near zero: its sum cancels)
        scale = {"x_mean": np.abs(x).max(), "y_mean": np.abs(y).max()}
        for name, value in expected.items():
            assert fmu[name][i] == pytest.approx(value, rel=1e-9, abs=1e-9 * scale.get(name, 0.0)), (name, i)
    assert 1e-8 < fmu["x_p2p"][-1] < 1e-6 and fmu["friction_torque"][-1] > 1e-3


def test_friction_torque_at_two_operating_points_and_both_of_palmgrens_regimes():
    dm, c0 = 23.8e-3, 2830.0
    for omega, fr, nu in ((5500 * rb.RPM, 6.0, 2e-5), (8000 * rb.RPM, 40.0, 5e-5), (10 * rb.RPM, 6.0, 2e-5)):
        expected = _palmgren_nmm(nu * 1e6, omega / rb.RPM, dm * 1e3, 1.5, fr, c0) * 1e-3
        assert friction.friction_torque(omega, fr, nu, dm, 1.5, c0) == pytest.approx(expected, rel=1e-12)
    # the slow point is below nu*n = 2000: the viscous term is the constant one there
    assert friction.viscous_torque(10 * rb.RPM, 2e-5, dm, 1.5) == pytest.approx(160e-7 * 1.5 * 23.8 ** 3 * 1e-3)


#: nu*n [cSt rpm] either side of Palmgren's switch at 2000 and the viscous term there [N.mm] for
#: f0 = 1 and dm = 23.8 mm (dm^3 = 13481.272 mm^3), written out: below, the constant 160e-7 dm^3;
#: above, 1e-7 (nu n)^(2/3) dm^3.  A switch moved by 10 % (to 2200) changes the 2050 and 2150
#: points by 0.8 % and 4 %.
PALMGREN_SWITCH = {1950.0: 160e-7 * 13481.272,
                   2050.0: 1e-7 * 161.374871 * 13481.272,     # 2050^(2/3) = 161.374871
                   2150.0: 1e-7 * 166.581067 * 13481.272}     # 2150^(2/3) = 166.581067


def test_viscous_torque_either_side_of_palmgrens_switch():
    speed = 5500.0 * rb.RPM
    for nu_n, m0_nmm in PALMGREN_SWITCH.items():
        nu = nu_n / 5500.0 * 1e-6                  # m^2/s for this nu*n at 5500 rpm
        assert friction.viscous_torque(speed, nu, 23.8e-3, 1.0) == pytest.approx(m0_nmm * 1e-3, rel=1e-6), nu_n


@pytest.mark.parametrize("flavour", ["pythonfmu", "native"])
def test_friction_torque_output_either_side_of_palmgrens_switch(flavour, fmu_dir):
    path = fmu_dir / "RotorBearing.fmu" if flavour == "pythonfmu" else fmu_dir / "native" / "fmi2" / "RotorBearing.fmu"
    for nu_n, m0_nmm in PALMGREN_SWITCH.items():
        # C0 = 1e9 N makes the load term 0.0007 (Fr/C0)^0.5 Fr dm = 7.7e-6 N.mm at Fr = W = 6 N, 3.6e-5
        # of the viscous term; the settled rotor's Fr stays within a few % of W, so the load term is
        # known to 1e-6 of the total, far inside the 0.8 % that a moved switch makes
        starts = {"n_balls": 9, "lubricant_viscosity": nu_n / 5500.0 * 1e-6, "static_load_rating": 1e9}
        fmu = fmpy.simulate_fmu(str(path), stop_time=0.2, output_interval=STEP, step_size=STEP,
                                start_values=starts, output=["friction_torque"])
        m1_nmm = 0.0007 * (6.0 / 1e9) ** 0.5 * 6.0 * 23.8
        assert fmu["friction_torque"][-1] == pytest.approx((m0_nmm + m1_nmm) * 1e-3, rel=1e-5), (flavour, nu_n)


def _independent_pressures(d, pd, conformities, e_prime, q):
    """p_max = 3Q/(2 pi a b) [Pa] of the inner and the outer contact, the ellipse from scipy's integrals."""
    pressures = []
    for rx, f in zip((d * (pd - d) / (2 * pd), d * (pd + d) / (2 * pd)), conformities):
        ry = f * d / (2 * f - 1)
        alpha = ry / rx
        kappa = brentq(lambda k: (k * k * ellipe(1 - 1 / k ** 2) - ellipk(1 - 1 / k ** 2))
                       / (ellipk(1 - 1 / k ** 2) - ellipe(1 - 1 / k ** 2)) - alpha, 1.0001, 50.0, xtol=1e-15)
        e_e = ellipe(1 - 1 / kappa ** 2)
        r = rx * ry / (rx + ry)
        a = (6 * kappa ** 2 * e_e * q * r / (math.pi * e_prime)) ** (1 / 3)
        b = (6 * e_e * q * r / (math.pi * kappa * e_prime)) ** (1 / 3)
        pressures.append(3 * q / (2 * math.pi * a * b))
    return pressures


def test_contact_pressure_is_3Q_over_2_pi_a_b_with_an_independent_hertz_solution():
    d, pd, f, e, nu = 4.762e-3, 23.8e-3, 0.52, 208e9, 0.3
    q = 3.7                                     # N, a ball load
    pressures = _independent_pressures(d, pd, (f, f), e / (1 - nu * nu), q)
    assert pressures[0] > pressures[1]          # the inner contact, the more conformal ... less so: more stressed
    coefficient = hertz.pressure_coefficient(d, pd, f, f, hertz.effective_modulus(e, nu))
    assert coefficient * q ** (1 / 3) == pytest.approx(max(pressures), rel=1e-9)
    # ISO 76's static rating corresponds to 4200 MPa at the most loaded ball: C0 = 2830 N gives about that
    q_c0 = 5 * 2830.0 / 11                      # Stribeck: the most loaded ball of 11 under C0
    assert 3900e6 < coefficient * q_c0 ** (1 / 3) < 4600e6


def test_hybrid_bearing_pressure_takes_each_race_and_both_materials():
    # silicon-nitride balls on steel rings, a tight inner and an open outer groove: the outer contact is
    # then the more stressed one, and E' combines the two materials (Hamrock & Dowson)
    d, pd, q = 4.762e-3, 23.8e-3, 3.7
    ball, ring = (310e9, 0.26), (208e9, 0.3)
    e_prime = 2.0 / ((1 - ball[1] ** 2) / ball[0] + (1 - ring[1] ** 2) / ring[0])
    assert hertz.effective_modulus(*ball, *ring) == pytest.approx(e_prime, rel=1e-15)
    pressures = _independent_pressures(d, pd, (0.505, 0.57), e_prime, q)
    assert pressures[1] > pressures[0]
    coefficient = hertz.pressure_coefficient(d, pd, 0.505, 0.57, e_prime)
    assert coefficient * q ** (1 / 3) == pytest.approx(pressures[1], rel=1e-9)
    # the model's parameters reach it: both conformities and all four material constants
    p = rb.BallBearingParameters(inner_groove_conformity=0.505, outer_groove_conformity=0.57, ball_modulus=ball[0],
                                 ball_poisson=ball[1], ring_modulus=ring[0], ring_poisson=ring[1])
    constants = interval.BearingConstants.of(p, 0.0)
    assert constants.pressure * q ** (1 / 3) == pytest.approx(pressures[1], rel=1e-9)
    assert constants.film.e_prime == pytest.approx(e_prime, rel=1e-15)


def test_rating_life_at_constant_load_is_iso_281():
    for c, p, n in ((5600.0, 6.0, 5500.0), (5600.0, 560.0, 3000.0)):
        assert life.rating_life_hours(c, p, n) == pytest.approx((c / p) ** 3 * 1e6 / (60 * n), rel=1e-12)
    # the same load over the history: the cube mean is that load
    revolutions = 2 * math.pi * 5500 / 60 * 10.0
    assert life.life_from_history(5600.0, 40.0 ** 3 * revolutions, revolutions, 10.0) == \
        pytest.approx(life.rating_life_hours(5600.0, 40.0, 5500.0), rel=1e-12)
    assert life.life_from_history(5600.0, 0.0, 0.0, 0.0) == life.UNLOADED_LIFE_H


def test_friction_does_not_move_the_radial_motion_of_the_paper_case(fmu_dir, monkeypatch):
    """Friction acts on the rotation: with it fed back, the drive's speed loop holds 5500 rpm and
    the settled figures of x and y are those of a bearing without friction.  (The motion itself
    is shifted in time: the start's speed dip leaves the rotor a little behind in angle.)"""
    monkeypatch.setenv("ROTORBEARING_DIST", str(fmu_dir))
    common = {"RotorBearing.n_balls": 9}
    with_friction = harness.simulate(stop_time=1.0, parameters=common, outputs=["RotorBearing.x", "RotorBearing.y",
                                                                               "RotorBearing.friction_torque"])
    without = harness.simulate(stop_time=1.0, parameters={**common, "RotorBearing.viscous_friction_factor": 0.0,
                                                          "RotorBearing.static_load_rating": 1e9},
                               outputs=["RotorBearing.x", "RotorBearing.y", "RotorBearing.friction_torque"])
    settled = with_friction["time"] >= 0.5
    assert with_friction["RotorBearing.friction_torque"][-1] > 100 * without["RotorBearing.friction_torque"][-1]
    f_vc = 9 * rb.varying_compliance_frequency(5500 * rb.RPM, 1, 9.37e-3, 14.43e-3)
    t = with_friction["time"][settled]
    periods = int(np.floor((t[-1] - t[0]) * f_vc))
    window = t < t[0] + periods / f_vc                   # whole ball-passage periods
    for name in ("RotorBearing.x", "RotorBearing.y"):
        a, b = with_friction[name][settled][window], without[name][settled][window]
        amplitude = [abs(np.mean(s * np.exp(-2j * np.pi * f_vc * t[window]))) * 2 for s in (a, b)]
        assert a.mean() == pytest.approx(b.mean(), rel=1e-6), name
        assert np.ptp(a) == pytest.approx(np.ptp(b), rel=1e-4), name
        assert amplitude[0] == pytest.approx(amplitude[1], rel=1e-4), name


def test_drive_cycle_writes_its_files_and_its_summary_is_the_tables(fmu_dir, tmp_path, monkeypatch):
    from harness.studies.drive_cycle import run_drive_cycle
    monkeypatch.setenv("ROTORBEARING_DIST", str(fmu_dir))
    profile = np.array([[0.0, 0.0], [0.5, 6000.0], [1.0, 6000.0], [1.5, 4000.0]])
    summary = run_drive_cycle(tmp_path, profile=profile, progress=False)
    table = np.genfromtxt(tmp_path / "drive_cycle.csv", delimiter=",", names=True)
    assert len(table) == 151 and (tmp_path / "drive_cycle.png").stat().st_size > 10000
    assert json.loads((tmp_path / "drive_cycle.json").read_text()) == summary
    assert summary["energy_loss_j"] == pytest.approx(table["energy_loss_j"][-1])
    # the energy is the integral of the interval powers
    assert summary["energy_loss_j"] == pytest.approx(np.sum(table["power_loss_w"][1:]) * 0.01, rel=1e-9)
    assert summary["l10_life_h"] == pytest.approx(table["l10_life_h"][-1])
    # the rotor follows the profile: on the hold, settled to the command
    hold = (table["time_s"] >= 0.8) & (table["time_s"] <= 1.0)
    assert np.all(np.abs(table["speed_rpm"][hold] - 6000.0) < 2.0)
    # no condition columns: the bearing at 20 degC, undiluted, its clearance the given 2 µm
    assert np.all(table["operating_clearance_m"] == 2e-6)
    assert summary["min_operating_clearance_um"] == pytest.approx(2.0, rel=1e-12)
    assert summary["l10m_life_h"] == pytest.approx(table["l10m_life_h"][-1])
    stepping = table["time_s"] > 0
    assert summary["time_below_minimum_load_s"] == pytest.approx(
        np.count_nonzero(table["minimum_load_ratio_1"][stepping] < 1.0) * 0.01)


def test_the_built_in_drive_cycle_quasi_static_has_the_dynamic_runs_friction_energy(fmu_dir, tmp_path, monkeypatch):
    """The built-in 60 s cycle (cold start, the paper's 6 N load, balance grade 2.5) on the native FMUs at
    1e-2 s: with fidelity 1 the friction energy is the dynamic run's to 1e-3 (measured 3.8e-5), the run
    faster; the lives longer, by the load the balls' dynamics add at the paper's light load (see
    docs/rotorbearing-fmu.md), and no vibration: no acceleration."""
    from harness.studies.drive_cycle import run_drive_cycle
    monkeypatch.setenv("ROTORBEARING_DIST", str(fmu_dir))
    runs = {f: run_drive_cycle(tmp_path / str(f), progress=False, native=True, figure=False, fidelity=f)
            for f in (0, 1)}
    dynamic, static = runs[0], runs[1]
    assert static["fidelity"] == 1 and dynamic["fidelity"] == 0
    assert static["energy_loss_j"] == pytest.approx(dynamic["energy_loss_j"], rel=1e-3)
    assert static["mean_power_loss_w"] == pytest.approx(dynamic["mean_power_loss_w"], rel=1e-3)
    assert static["l10m_life_h"] > dynamic["l10m_life_h"] and static["l10r_life_h"] > dynamic["l10r_life_h"]
    assert static["max_acceleration_rms_m_s2"] == 0.0 < dynamic["max_acceleration_rms_m_s2"]
    assert static["min_lambda"] == pytest.approx(dynamic["min_lambda"], rel=2e-2)


def test_drive_cycle_conditions_reach_the_bearing(fmu_dir, tmp_path, monkeypatch):
    from harness.studies.drive_cycle import read_profile, run_drive_cycle
    from rotorbearing.bearing import clearance, lubrication
    monkeypatch.setenv("ROTORBEARING_DIST", str(fmu_dir))
    path = tmp_path / "p.csv"     # the temperatures in degC, the dilution; linearly interpolated
    path.write_text("time_s,speed_rpm,oil_temperature_c,inner_ring_temperature_c,outer_ring_temperature_c,"
                    "viscosity_factor\n0,3000,-10,-10,-10,0.4\n1,3000,70,78,62,0.8\n")
    summary = run_drive_cycle(tmp_path, profile=read_profile(path), progress=False, figure=False)
    table = np.genfromtxt(tmp_path / "drive_cycle.csv", delimiter=",", names=True)
    t = table["time_s"]
    i = int(np.argmin(abs(t - 0.5)))   # the inputs of the step that ended at 0.5 s are those of 0.49 s
    held = t[i] - 0.01
    oil, inner, outer = -10 + 80 * held, -10 + 88 * held, -10 + 72 * held
    p = rb.RotorBearingParameters()
    assert table["operating_clearance_m"][i] == pytest.approx(
        clearance.operating_clearance(p, inner + 273.15, outer + 273.15), rel=1e-9)
    assert table["operating_viscosity_m2_s"][i] == pytest.approx(
        lubrication.walther_viscosity(oil + 273.15, 68e-6, 8.5e-6) * (0.4 + 0.4 * held), rel=1e-9)
    assert summary["min_operating_clearance_um"] == pytest.approx(table["operating_clearance_m"].min() * 1e6)
    assert summary["min_lambda"] == pytest.approx(table["lambda_ratio_1"][t > 0].min())


def test_a_bad_profile_is_refused_naming_what_is_wrong(tmp_path):
    from harness.studies.drive_cycle import read_profile
    cases = {"time_s,speed\n0,0\n1,100\n": "needs the columns time_s and speed_rpm",
             "time_s,speed_rpm\n0,0\n1,abc\n": "line 3",
             "time_s,speed_rpm\n0,0\n1,100\n1,200\n": "must increase",
             "time_s,speed_rpm\n1,0\n2,100\n": "must start at 0",
             "time_s,speed_rpm\n0,0\n1,1e9\n": "speed_rpm = 1000000000.0 is not allowed",
             "time_s,speed_rpm,oil_temperature_c\n0,0,20\n1,100,-300\n": "oil_temperature_c = -300.0 is not allowed",
             "time_s,speed_rpm,viscosity_factor\n0,0,1\n1,100,0\n": "viscosity_factor = 0.0 is not allowed"}
    for text, said in cases.items():
        path = tmp_path / "p.csv"
        path.write_text(text)
        with pytest.raises(harness.UserError, match=said):
            read_profile(path)
