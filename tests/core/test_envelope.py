"""The bearing in its operating envelope: load ratings from the geometry, the
operating clearance and the preload, the oil's viscosity, the lubricant film,
kappa, a_ISO and the modified life, the minimum load.

Each formula is written out here again from its standard, not imported from
the model, and pinned to a published figure where one is at hand; the FMUs
(pythonfmu and native) are checked against those transcriptions."""
import math

import fmpy
import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.special import ellipe, ellipk

import rotorbearing as rb
from rotorbearing.bearing import clearance, life, lubrication, ratings
from stepping import Stepper

# the NSK 6002 of the model: ball diameter, and the pitch diameter R_in + R_out [mm]
D_MM = 4.762
DM_MM = 9.37 + 14.43
FLAVOURS = ("pythonfmu", "native fmi2", "native fmi3")


def _path(fmu_dir, flavour):
    return {"pythonfmu": fmu_dir / "RotorBearing.fmu", "native fmi2": fmu_dir / "native" / "fmi2" / "RotorBearing.fmu",
            "native fmi3": fmu_dir / "native" / "fmi3" / "RotorBearing.fmu"}[flavour]


# -- load ratings -------------------------------------------------------------------------
def _iso281_c(z, d_mm, dm_mm):
    """ISO 281:2007 6.1.1, b_m = 1.3, f_c of Table 2 between its rows 0.20 (59.9) and 0.21 (59.8)."""
    gamma = d_mm / dm_mm
    assert 0.20 <= gamma <= 0.21
    fc = 59.9 + (59.8 - 59.9) * (gamma - 0.20) / 0.01
    return 1.3 * fc * z ** (2 / 3) * d_mm ** 1.8


def _iso76_c0(z, d_mm, dm_mm):
    """ISO 76:2006 6.1.1, f_0 of Table 1 between its rows 0.20 (14.0) and 0.21 (13.7)."""
    gamma = d_mm / dm_mm
    f0 = 14.0 + (13.7 - 14.0) * (gamma - 0.20) / 0.01
    return f0 * z * d_mm ** 2


@pytest.mark.parametrize("flavour", FLAVOURS)
def test_ratings_from_the_geometry_are_iso_281_and_iso_76_and_near_the_catalogue(flavour, fmu_dir):
    path = _path(fmu_dir, flavour)
    for z in (9, 10, 11):
        s = Stepper(path, {"n_balls": z})
        c, c0, cu = (s.get(n) for n in ("dynamic_load_rating_used", "static_load_rating_used",
                                         "fatigue_load_limit_used"))
        s.fmu.terminate()
        s.fmu.freeInstance()
        assert c == pytest.approx(_iso281_c(z, D_MM, DM_MM), rel=1e-12)
        assert c0 == pytest.approx(_iso76_c0(z, D_MM, DM_MM), rel=1e-12)
        assert cu == pytest.approx(c0 / 22.0, rel=1e-12)          # ISO 281 Annex B, d_m <= 100 mm
        if z == 9:   # the NSK 6002 (9 balls): catalogue Cr = 5.60 kN, C0r = 2.83 kN
            assert c == pytest.approx(5600.0, rel=0.005) and c0 == pytest.approx(2830.0, rel=0.015)


def test_ratings_scale_with_the_ball_count_as_the_standards_say():
    # C ~ Z^(2/3), C0 ~ Z: the 11-ball life at the same load is (11/9)^2 = 1.494 times the 9-ball one
    c = {z: ratings.dynamic_load_rating(z, D_MM * 1e-3, DM_MM * 1e-3) for z in (9, 11)}
    c0 = {z: ratings.static_load_rating(z, D_MM * 1e-3, DM_MM * 1e-3) for z in (9, 11)}
    assert (c[11] / c[9]) ** 3 == pytest.approx((11 / 9) ** 2, rel=1e-12)
    assert c0[11] / c0[9] == pytest.approx(11 / 9, rel=1e-12)


def test_a_given_rating_overrides_the_geometry(fmu_dir):
    for flavour in ("pythonfmu", "native fmi2"):
        s = Stepper(_path(fmu_dir, flavour), {"dynamic_load_rating": 5600.0, "static_load_rating": 2830.0,
                                              "fatigue_load_limit": 120.0})
        assert (s.get("dynamic_load_rating_used"), s.get("static_load_rating_used"),
                s.get("fatigue_load_limit_used")) == (5600.0, 2830.0, 120.0)


def test_the_rating_tables_edge_is_refused_with_the_reason():
    # a ball over 0.4 of the pitch diameter is outside ISO 281's table: the rating must then be given
    with pytest.raises(rb.ParameterError, match=r"dynamic_load_rating = 0.0 is not allowed with ball_diameter"):
        rb.RotorBearingParameters(n_balls=5, ball_diameter=10e-3)
    p = rb.RotorBearingParameters(n_balls=5, ball_diameter=10e-3, dynamic_load_rating=9e3, static_load_rating=5e3)
    assert ratings.ratings_used(p)[:2] == (9e3, 5e3)


# -- operating clearance and preload ----------------------------------------------------------
ALPHA = 11.5e-6
D_I = 2 * 9.37e-3
D_O = D_I + 2 * 4.762e-3


def _gamma(t_inner, t_outer, gamma0=2e-6, reference=293.15):
    """Half the diametral change alpha (d_o dT_o - d_i dT_i - 2 D dT_b), balls at the rings' mean."""
    dt_i, dt_o = t_inner - reference, t_outer - reference
    return gamma0 + 0.5 * ALPHA * (D_O * dt_o - D_I * dt_i - 2 * 4.762e-3 * (dt_i + dt_o) / 2)


def test_operating_clearance_follows_the_ring_temperatures():
    p = rb.RotorBearingParameters()
    for t_i, t_o in ((353.15, 343.15), (300.0, 320.0), (250.0, 250.0), (373.15, 333.15)):
        assert clearance.operating_clearance(p, t_i, t_o) == pytest.approx(_gamma(t_i, t_o), rel=1e-12)
    # a ring 10 K warmer than the other: the inner one closes the clearance by alpha (d_i + d_o) 10 K / 4
    closed = 2e-6 - clearance.operating_clearance(p, 303.15, 293.15)
    assert closed == pytest.approx(ALPHA * 10.0 * D_I / 2 + ALPHA * 10 * 4.762e-3 / 2, rel=1e-12)
    opened = clearance.operating_clearance(p, 293.15, 303.15) - 2e-6
    assert opened > 0.0
    assert clearance.operating_clearance(p, 350.0, 350.0) == pytest.approx(2e-6, rel=1e-12)   # same steel


def _preload_root(gamma, n_balls, k=7.055e9, load=6.0):
    """x at rest with the cage on ball 1 (y = 0), every ball pressed by -gamma: scipy's root."""
    theta = 2 * np.pi * np.arange(n_balls) / n_balls

    def residual(x):
        delta = np.clip(x * np.cos(theta) - gamma, 0.0, None)
        return np.sum(k * delta ** 1.5 * np.cos(theta)) - load
    return brentq(residual, 0.0, 1e-5, xtol=1e-22, rtol=1e-15)


@pytest.mark.parametrize("flavour", ("pythonfmu", "native fmi2"))
def test_a_warm_inner_ring_preloads_the_bearing_and_the_static_deflection_is_the_preloaded_root(flavour, fmu_dir):
    t_i, t_o = 373.15, 333.15                 # the inner ring 40 K above the outer
    gamma = _gamma(t_i, t_o)
    assert gamma < -3e-6                       # a preload of 3.4 µm
    s = Stepper(_path(fmu_dir, flavour), {"n_balls": 9, "omega": 0.0, "inner_ring_temperature": t_i,
                                          "outer_ring_temperature": t_o})
    for _ in range(100):                       # 1 s at rest: the transient (12 ms) has died away
        s.step(1e-2)
    assert s.get("operating_clearance") == pytest.approx(gamma, rel=1e-12)
    assert s.get("n_loaded_balls") == 9        # every ball in contact
    # an equilibrium is a fixed point of the RK4 map: only roundoff is left
    assert s.get("x") == pytest.approx(_preload_root(gamma, 9), rel=1e-9)
    # the preload makes the bearing stiffer: under the same 6 N it yields far less than with clearance
    assert s.get("x") < 0.1 * _preload_root(2e-6, 9)


# -- viscosity --------------------------------------------------------------------------------
def _astm_d341(t_kelvin, nu40_cst, nu100_cst):
    """ASTM D341-09 eqs. A1.1-A1.3, transcribed: nu [mm^2/s] at T [K] on the line through two points."""
    def z_of(nu):
        return math.log10(math.log10(nu + 0.7 + math.exp(-1.47 - 1.84 * nu - 0.51 * nu ** 2)))
    b = (z_of(nu40_cst) - z_of(nu100_cst)) / (math.log10(373.15) - math.log10(313.15))
    z = 10 ** (10 ** (z_of(nu40_cst) - b * (math.log10(t_kelvin) - math.log10(313.15))))
    y = z - 0.7
    return y - math.exp(-0.7487 - 3.295 * y + 0.6119 * y ** 2 - 0.3193 * y ** 3)


def test_viscosity_follows_astm_d341_and_an_oil_datasheet():
    for t in (253.15, 273.15, 313.15, 353.15, 373.15, 403.15):
        assert lubrication.walther_viscosity(t, 68e-6, 8.5e-6) * 1e6 == pytest.approx(_astm_d341(t, 68.0, 8.5),
                                                                                     rel=1e-12)
    assert lubrication.walther_viscosity(313.15, 46e-6, 6.8e-6) == pytest.approx(46e-6, rel=1e-12)
    assert lubrication.walther_viscosity(373.15, 46e-6, 6.8e-6) == pytest.approx(6.8e-6, rel=1e-12)
    # Shell Tellus S2 M 46's data sheet: 580 mm^2/s at 0 degC; the sheet's 100 degC value is 6.7 or 6.8
    # by edition, which moves the line's 0 degC value from 597 to 577: the sheet's 580 must fall in between
    cold = [lubrication.walther_viscosity(273.15, 46e-6, nu100 * 1e-6) * 1e6 for nu100 in (6.7, 6.8)]
    assert cold[1] < 580.0 < cold[0] and cold[0] / cold[1] < 1.04
    # warmer is thinner (a swapped temperature would not be)
    assert lubrication.walther_viscosity(353.15, 46e-6, 6.8e-6) < lubrication.walther_viscosity(333.15, 46e-6,
                                                                                                6.8e-6)


@pytest.mark.parametrize("flavour", ("pythonfmu", "native fmi2"))
def test_operating_viscosity_is_the_curve_at_the_oil_temperature_times_the_dilution(flavour, fmu_dir):
    s = Stepper(_path(fmu_dir, flavour), {"viscosity_40": 68e-6, "viscosity_100": 8.5e-6, "oil_temperature": 353.15,
                                          "viscosity_factor": 0.55})
    s.step(1e-3)
    assert s.get("operating_viscosity") == pytest.approx(_astm_d341(353.15, 68.0, 8.5) * 0.55e-6, rel=1e-12)
    s = Stepper(_path(fmu_dir, flavour), {"viscosity_factor": 0.7})    # no curve: lubricant_viscosity, diluted
    s.step(1e-3)
    assert s.get("operating_viscosity") == pytest.approx(2e-5 * 0.7, rel=1e-15)


# -- film, kappa ------------------------------------------------------------------------------
def _hamrock_dowson_inner(q, omega, nu, rho=860.0, alpha_p=2e-8, conformity=0.52):
    """Hamrock & Dowson (1977) H_min at the inner-race contact, transcribed, with k solved by scipy."""
    d, dm = D_MM * 1e-3, DM_MM * 1e-3
    rx, ry = d * (dm - d) / (2 * dm), conformity * d / (2 * conformity - 1)
    k = brentq(lambda k: (k * k * ellipe(1 - 1 / k ** 2) - ellipk(1 - 1 / k ** 2))
               / (ellipk(1 - 1 / k ** 2) - ellipe(1 - 1 / k ** 2)) - ry / rx, 1.0001, 100.0, xtol=1e-14)
    e_prime = 208e9 / (1 - 0.3 ** 2)
    u = (dm ** 2 - d ** 2) / (4 * dm) * abs(omega)
    big_u, g, w = rho * nu * u / (e_prime * rx), alpha_p * e_prime, q / (e_prime * rx ** 2)
    return 3.63 * big_u ** 0.68 * g ** 0.49 * w ** -0.073 * (1 - math.exp(-0.68 * k)) * rx


def test_film_thickness_is_hamrock_dowson_at_the_inner_contact():
    p = rb.RotorBearingParameters()
    constants = lubrication.FilmConstants.of(p)
    for q, omega, nu in ((3.0, 576.0, 2e-5), (40.0, 838.0, 5e-6), (0.5, 100.0, 1e-4)):
        assert lubrication.film_thickness(q, omega, nu, constants) == pytest.approx(
            _hamrock_dowson_inner(q, omega, nu), rel=1e-9)
    # the formula's dependences, which a slip in an exponent would break: h ~ (nu u)^0.68, h ~ Q^-0.073
    h = lubrication.film_thickness(3.0, 576.0, 2e-5, constants)
    assert lubrication.film_thickness(3.0, 2 * 576.0, 2e-5, constants) / h == pytest.approx(2 ** 0.68, rel=1e-12)
    assert lubrication.film_thickness(6.0, 576.0, 2e-5, constants) / h == pytest.approx(2 ** -0.073, rel=1e-12)
    assert lubrication.film_thickness(3.0, 0.0, 2e-5, constants) == 0.0           # no rolling, no film


def _nu1(n_rpm, dm_mm):
    """ISO 281:2007 9.3.3.2, rated viscosity [mm^2/s]."""
    return 45000 * n_rpm ** -0.83 * dm_mm ** -0.5 if n_rpm < 1000 else 4500 * n_rpm ** -0.5 * dm_mm ** -0.5


@pytest.mark.parametrize("flavour", ("pythonfmu", "native fmi2"))
def test_the_fmu_film_lambda_and_kappa_at_constant_speed(flavour, fmu_dir):
    s = Stepper(_path(fmu_dir, flavour), {"n_balls": 9, "surface_roughness": 0.08e-6})
    for _ in range(20):
        s.step(1e-2)
    n_rpm = 5500.0
    film = _hamrock_dowson_inner(s.get("max_ball_load_peak"), n_rpm * rb.RPM, 2e-5)
    assert s.get("film_thickness") == pytest.approx(film, rel=1e-9)
    assert s.get("lambda_ratio") == pytest.approx(film / 0.08e-6, rel=1e-9)
    assert s.get("viscosity_ratio") == pytest.approx(20.0 / _nu1(n_rpm, DM_MM), rel=1e-9)
    assert 1.0 < s.get("lambda_ratio") < 10.0      # 0.2 µm of film at 20 mm^2/s: a full film


def test_rated_viscosity_both_speed_ranges():
    for n in (300.0, 999.0, 1000.0, 5500.0):
        assert lubrication.rated_viscosity(n, DM_MM * 1e-3) * 1e6 == pytest.approx(_nu1(n, DM_MM), rel=1e-12)


# -- a_ISO and the modified life ---------------------------------------------------------------
def _a_iso(kappa, ec_cu_p):
    """ISO 281:2007 9.3.3.2, radial ball bearings, transcribed."""
    kappa = min(max(kappa, 0.1), 4.0)
    if kappa < 0.4:
        film = 2.5671 - 2.2649 / kappa ** 0.054381
    elif kappa < 1:
        film = 2.5671 - 1.9987 / kappa ** 0.19087
    else:
        film = 2.5671 - 1.9987 / kappa ** 0.071739
    base = 1 - film ** 0.83 * ec_cu_p ** (1 / 3)
    return 50.0 if base <= 0 else min(0.1 * base ** -9.3, 50.0)


def test_a_iso_is_iso_281_and_reproduces_a_published_example():
    for kappa in (0.15, 0.3, 0.45, 0.5, 0.8, 0.95, 1.0, 1.05, 2.0, 4.0, 6.0):   # inside each band, near its edges
        for ratio in (0.01, 0.1, 0.4):
            assert life.life_modification_factor(kappa, ratio, 1.0, 1.0) == pytest.approx(_a_iso(kappa, ratio),
                                                                                          rel=1e-12)
    # a 6206 (MTM 2020, "Evolution of rolling bearing life rating through the standardization", Table 3):
    # kappa 0.8, e_C 0.2078, C_u = C0/22 = 509 N, P = 9.7 kN: a_ISO = 0.331
    assert life.life_modification_factor(0.8, 0.2078, 11200.0 / 22, 9700.0) == pytest.approx(0.331, abs=5e-4)
    # the bands meet (a slip in an exponent, as 0.019087 for 0.19087, opens a step of 17 % at kappa = 0.4);
    # the standard's rounded coefficients leave 0.1 % there and none at kappa = 1
    for edge, step in ((0.4, 2e-3), (1.0, 1e-8)):
        below, above = (life.life_modification_factor(edge * f, 0.5, 130.0, 60.0) for f in (1 - 1e-12, 1 + 1e-12))
        assert above == pytest.approx(below, rel=step)
    assert life.life_modification_factor(2.0, 0.5, 130.0, 6.0) == 50.0    # capped at 50


@pytest.mark.parametrize("flavour", ("pythonfmu", "native fmi2"))
def test_l10m_at_constant_conditions_is_a_iso_times_l10(flavour, fmu_dir):
    # a load that keeps a_ISO below its cap: 400 N on 9 balls at 3000 rpm with a thin oil
    starts = {"n_balls": 9, "radial_load": 400.0, "lubricant_viscosity": 4e-6, "omega": 3000 * rb.RPM}
    s = Stepper(_path(fmu_dir, flavour), starts)
    damage = []                 # the run's damage so far, t / L10m (t in h)
    for k in range(1, 31):
        s.step(1e-2)
        damage.append(k * 1e-2 / 3600.0 / s.get("l10m_life"))
    a_iso = s.get("life_modification_factor")
    assert 0.1 < a_iso < 50.0
    kappa = 4.0 / _nu1(3000.0, DM_MM)
    assert s.get("viscosity_ratio") == pytest.approx(kappa, rel=1e-9)
    # the load after the start transient is the 400 N itself (a_ISO at the interval's equivalent load)
    expected = _a_iso(kappa, 0.5 * s.get("fatigue_load_limit_used") / 400.0)
    assert a_iso == pytest.approx(expected, rel=1e-3)
    # once settled, damage accrues at 1 / (a_ISO L10) per hour, L10 = (C/P)^3 1e6 / (60 n) at P = 400 N
    l10 = (s.get("dynamic_load_rating_used") / 400.0) ** 3 * 1e6 / (60 * 3000.0)
    rate = (damage[-1] - damage[9]) / (20 * 1e-2 / 3600.0)
    assert rate == pytest.approx(1.0 / (expected * l10), rel=1e-3)


def test_l10m_sums_the_damage_of_each_interval_by_palmgren_miner(fmu_dir):
    # two phases at the same load and speed, the oil thinned in the second: each accrues damage at
    # 1 / (a_ISO,i L10) per hour, with its own a_ISO, and the run's L10m is T over the sum
    starts = {"n_balls": 9, "radial_load": 400.0, "omega": 3000 * rb.RPM, "viscosity_40": 46e-6,
              "viscosity_100": 6.8e-6, "oil_temperature": 323.15}
    s = Stepper(_path(fmu_dir, "pythonfmu"), starts)
    hour = 1e-2 / 3600.0
    damage, a, k = [], [], 0
    for factor in (1.0, 0.3):
        s.set("viscosity_factor", factor)
        for _ in range(20):
            s.step(1e-2)
            k += 1
            damage.append(k * hour / s.get("l10m_life"))
        a.append(s.get("life_modification_factor"))
    nu1 = _nu1(3000.0, DM_MM) * 1e-6
    nu = lubrication.walther_viscosity(323.15, 46e-6, 6.8e-6)
    cu_p = 0.5 * s.get("fatigue_load_limit_used") / 400.0
    assert a == pytest.approx([_a_iso(nu / nu1, cu_p), _a_iso(0.3 * nu / nu1, cu_p)], rel=1e-3)
    assert a[1] < 0.6 * a[0]                       # the dilution cost life
    l10 = (s.get("dynamic_load_rating_used") / 400.0) ** 3 * 1e6 / (60 * 3000.0)
    for i, window in enumerate((slice(9, 20), slice(29, 40))):     # settled parts of each phase
        d = damage[window]
        assert (d[-1] - d[0]) / ((len(d) - 1) * hour) == pytest.approx(1.0 / (a[i] * l10), rel=1e-3)


# -- minimum load ---------------------------------------------------------------------------------
@pytest.mark.parametrize("flavour", ("pythonfmu", "native fmi2", "native fmi3"))
def test_minimum_load_ratio_and_one_warning(flavour, fmu_dir):
    s = Stepper(_path(fmu_dir, flavour), {"n_balls": 9})
    for _ in range(30):
        s.step(1e-2)
    f_rm = 1e3 * 0.025 * (20.0 * 5500.0 / 1000) ** (2 / 3) * (DM_MM / 100) ** 2     # SKF, 60 series [N]
    assert f_rm == pytest.approx(32.5, abs=0.05)
    mean_load = 6.0                                 # the settled bearing carries the radial load
    assert s.get("minimum_load_ratio") == pytest.approx(mean_load / f_rm, rel=2e-3)
    warnings = [m for m in s.messages if "minimum_load_ratio" in m]
    assert len(warnings) == 1 and "skidding" in warnings[0]
    # it judges the settled load, not the rotor's fall onto the balls (the first interval's ratio is 0)
    assert float(warnings[0].split("minimum_load_ratio = ")[1].split(":")[0]) == pytest.approx(mean_load / f_rm,
                                                                                              rel=0.02)
    s = Stepper(_path(fmu_dir, flavour), {"n_balls": 9, "radial_load": 60.0})
    for _ in range(30):
        s.step(1e-2)
    assert s.get("minimum_load_ratio") > 1.0 and not [m for m in s.messages if "minimum_load_ratio" in m]


@pytest.mark.parametrize("flavour", ("pythonfmu", "native fmi2", "native fmi3"))
def test_the_minimum_load_warning_waits_for_the_start_transient(flavour, fmu_dir):
    """At the paper's 1e-4 s step the first intervals carry no load (the rotor falls through its clearance):
    the warning waits five time constants 2m/c (60 ms here) and then gives the running load's ratio (the
    paper's study printed 0 before, for every case)."""
    s = Stepper(_path(fmu_dir, flavour), {"n_balls": 9})
    ratios, given_at = [], None
    for k in range(800):
        s.step(1e-4)
        ratios.append(s.get("minimum_load_ratio"))
        if given_at is None and [m for m in s.messages if "minimum_load_ratio" in m]:
            given_at = k
    assert ratios[0] == 0.0                                  # what the warning judged before
    settling = 5 * 2 * 1.2 / 200.0
    # the first interval that began after it (the run's time a sum of steps: 0.06 to rounding either way)
    assert settling - 1e-9 <= given_at * 1e-4 <= settling + 1e-4 + 1e-9
    warning = [m for m in s.messages if "minimum_load_ratio" in m][0]
    assert warning.split("minimum_load_ratio = ")[1].split(":")[0] == f"{ratios[given_at]:.3g}"
    # a 0.1 ms interval's load: the radial load, give or take the varying compliance's swing (2.5 ms a period)
    f_rm = 1e3 * 0.025 * (20.0 * 5500.0 / 1000) ** (2 / 3) * (DM_MM / 100) ** 2
    settled = ratios[given_at:]
    assert 0.8 * 6.0 / f_rm < min(settled) <= ratios[given_at] <= max(settled) < 1.2 * 6.0 / f_rm


# -- bad input -------------------------------------------------------------------------------------
BAD = [
    ({"viscosity_40": 46e-6}, "viscosity_40 = 4.6e-05 is not allowed with viscosity_100 = 0.0"),
    ({"viscosity_100": 6e-6}, "viscosity_100 = 6e-06 is not allowed with viscosity_40 = 0.0"),
    ({"viscosity_40": 6e-6, "viscosity_100": 8e-6}, "viscosity_100 = 8e-06 is not allowed: must be smaller"),
    ({"viscosity_40": 46e-6, "viscosity_100": 1e-6}, "viscosity_100 = 1e-06 is not allowed: a viscosity curve"),
    ({"surface_roughness": -1e-7}, "surface_roughness = -1e-07 is not allowed"),
    ({"surface_roughness": 0.0}, "surface_roughness = 0.0 is not allowed"),
    ({"reference_temperature": 0.0}, "reference_temperature = 0.0 is not allowed"),
    ({"pressure_viscosity_coefficient": 0.0}, "pressure_viscosity_coefficient = 0.0 is not allowed"),
    ({"contamination_factor": 1.5}, "contamination_factor = 1.5 is not allowed"),
]


@pytest.mark.parametrize("flavour", ("pythonfmu", "native fmi2"))
@pytest.mark.parametrize("starts, message", BAD)
def test_bad_envelope_parameters_are_refused_by_name(flavour, starts, message, fmu_dir):
    with pytest.raises(rb.ParameterError, match=message.replace("(", r"\(").replace(".", r"\.")):
        rb.RotorBearingParameters(**starts)
    probe = _refusal(_path(fmu_dir, flavour), starts)       # the FMU names the parameter and its value
    assert message in probe, probe


def _refusal(path, starts):
    """The messages of an instance whose initialization is refused."""
    md = fmpy.read_model_description(str(path))
    from fmpy.fmi2 import FMU2Slave
    from fmi_helpers import capturing_callbacks
    messages = []
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=fmpy.extract(str(path)),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bad")
    fmu.instantiate(loggingOn=True, callbacks=capturing_callbacks(messages))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    for name, value in starts.items():
        try:
            fmu.setReal([vr[name]], [value])
        except Exception:
            pass
    try:
        fmu.exitInitializationMode()
    except Exception:
        pass
    fmu.freeInstance()
    return " | ".join(messages)


@pytest.mark.parametrize("flavour", ("pythonfmu", "native fmi2"))
@pytest.mark.parametrize("name, value", [("oil_temperature", 0.0), ("inner_ring_temperature", -5.0),
                                         ("viscosity_factor", 0.0), ("viscosity_factor", 1.2)])
def test_bad_envelope_inputs_are_refused_by_name(flavour, name, value, fmu_dir):
    probe = _refusal(_path(fmu_dir, flavour), {name: value})
    assert f"{name} = {value!r} is not allowed" in probe, probe
