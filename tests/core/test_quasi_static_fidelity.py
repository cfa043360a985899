"""The quasi-static fidelity (fidelity 1): the radial bearing's equilibrium, checked against an independent
root finder and against the balls' dynamics where these leave the loads as they are."""
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from rotorbearing.bearing import interval_outputs as interval
from rotorbearing.bearing.contact import ball_tables, bearing_force
from rotorbearing.bearing.static_contact import FORCE_TOLERANCE, static_equilibrium
from rotorbearing.errors import ParameterError
from rotorbearing.interface import rotor_bearing as interface
from rotorbearing.one_bearing import fmu_step
from rotorbearing.one_bearing.fmu_run import OUTPUTS, RotorBearingRun
from rotorbearing.one_bearing.parameters import RotorBearingParameters

P = RotorBearingParameters()
K, CLEARANCE = P.contact_stiffness, P.radial_clearance


@pytest.mark.parametrize("n_balls", [8, 9, 11])
@pytest.mark.parametrize("load", [0.5, 6.0, 300.0, 2e4])
@pytest.mark.parametrize("clearance", [CLEARANCE, 5e-6])
def test_the_equilibrium_along_a_ball_is_the_one_dimensional_root(n_balls, load, clearance):
    """A load along ball 1, the cage there: x solves sum K (x cos t_j - c)^1.5 cos t_j = F with y = 0, found
    by bracketing (scipy's brentq on the deflection x - c, to its last bits).  The 2-D Newton stops at a residual of FORCE_TOLERANCE of the
    load; as F goes with the deflection to the power 1.5, that leaves 2/3 of it on the deflection x - c: the
    two agree to that (a 1 % error in K would be 0.7 % of it).  Where ball 1 alone is loaded (a light load
    in the clearance, a neighbour at most touching) y is free within the clearance, as the contact has no
    stiffness across ball 1's line: the balls carry the load wherever the method left it."""
    ball_cos, ball_sin = ball_tables(n_balls)

    def residual(deflection):       # of ball 1, x - c: the unknown on its own scale, bracketed to its last bits
        d = np.maximum((clearance + deflection) * ball_cos - clearance, 0.0)
        return float(np.sum(K * d ** 1.5 * ball_cos)) - load
    expected = clearance + brentq(residual, 0.0, 1e-3, xtol=1e-24, rtol=1e-15)
    x, y, converged = static_equilibrium(load, 0.0, 0.0, 0.0, 1.0, 0.0, clearance, K, ball_cos, ball_sin)
    fx, fy, _, _ = bearing_force(x, y, 1.0, 0.0, clearance, K, ball_cos, ball_sin)
    assert converged and math.hypot(fx - load, fy) <= FORCE_TOLERANCE * load
    assert abs(x - expected) <= FORCE_TOLERANCE * (expected - clearance)


@pytest.mark.parametrize("start", [(0.0, 0.0), (3e-6, -2e-6), (-5e-5, 5e-5)])
def test_the_balls_carry_the_load_in_any_direction_at_any_cage_angle_from_any_start(start):
    ball_cos, ball_sin = ball_tables(P.n_balls)
    rng = np.random.default_rng(7)
    for _ in range(200):
        magnitude = 10.0 ** rng.uniform(-1.0, 4.0)
        angle, psi = rng.uniform(0.0, 2.0 * math.pi, 2)
        lx, ly = magnitude * math.cos(angle), magnitude * math.sin(angle)
        x, y, converged = static_equilibrium(lx, ly, *start, math.cos(psi), math.sin(psi), CLEARANCE, K, ball_cos,
                                             ball_sin)
        fx, fy, loaded, _ = bearing_force(x, y, math.cos(psi), math.sin(psi), CLEARANCE, K, ball_cos, ball_sin)
        assert converged and loaded >= 1
        assert math.hypot(fx - lx, fy - ly) <= FORCE_TOLERANCE * magnitude


def test_no_load_is_the_centre():
    ball_cos, ball_sin = ball_tables(9)
    assert static_equilibrium(0.0, 0.0, 1e-6, 1e-6, 1.0, 0.0, CLEARANCE, K, ball_cos, ball_sin) == (0.0, 0.0, True)


def _run(fidelity, load, unbalance=2e-6, omega=800.0, settle=0.3, step=0.1, n=3):
    """The run's outputs after ``n`` steps of ``step`` at constant speed, and its totals' increments over them
    (the start transient, ``settle`` s of the dynamics' fall onto the balls, left out)."""
    values = {v.name: v.start for v in interface.VARIABLES}
    values.update(radial_load=load, unbalance=unbalance, omega=omega, fidelity=fidelity)
    run = RotorBearingRun.from_values(values)
    run.start_outputs()
    inputs = run.read_inputs(values)
    for _ in range(int(round(settle / 0.01))):
        run.step(0.01, inputs)
    before = fmu_step.totals_of(run.work).copy()
    for _ in range(n):
        run.step(step, inputs)
    return dict(zip(OUTPUTS, run.outputs.tolist())), fmu_step.totals_of(run.work) - before


def test_at_a_load_the_dynamics_leave_alone_it_is_the_dynamic_run():
    """At 300 N (50 times the paper's load) the balls' dynamics barely move the loads: over 0.3 s at
    7640 rpm with an unbalance the quasi-static run's friction energy and its life consumed (the cube
    mean load per revolution, both races' damage) are the RK4 run's to 1e-3."""
    dynamic, d_totals = _run(0, 300.0)
    static, s_totals = _run(1, 300.0)
    for total in (interval.T_ENERGY, interval.T_CUBE_LOAD_REVOLUTIONS, interval.T_MODIFIED_DAMAGE,
                  interval.T_INNER_DAMAGE, interval.T_OUTER_DAMAGE):
        assert s_totals[total] == pytest.approx(d_totals[total], rel=1e-3), total
    for name in ("x_mean", "friction_torque", "power_loss", "minimum_load_ratio", "viscosity_ratio"):
        assert static[name] == pytest.approx(dynamic[name], rel=1e-3), name
    assert static["acceleration_rms"] == 0.0 < dynamic["acceleration_rms"]
    assert static["vx"] == static["vy"] == 0.0


def test_at_the_papers_light_load_the_dynamics_add_load_the_quasi_static_run_does_not_see():
    """At the paper's 6 N the rotor rings on its balls (the varying compliance): the dynamic run's balls
    carry more than the static load's share, its cube mean per revolution is higher, and the quasi-static
    life is the longer; the friction (a mean of Fr^1.5 and the speed's term) is the same to 1e-4."""
    dynamic, d_totals = _run(0, 6.0)
    static, s_totals = _run(1, 6.0)
    assert s_totals[interval.T_ENERGY] == pytest.approx(d_totals[interval.T_ENERGY], rel=1e-4)
    assert s_totals[interval.T_CUBE_LOAD_REVOLUTIONS] < 0.97 * d_totals[interval.T_CUBE_LOAD_REVOLUTIONS]
    assert static["max_ball_load_peak"] < dynamic["max_ball_load_peak"]


def test_a_rotating_load_spreads_the_equilibrium_and_a_fixed_one_only_by_the_ball_passage():
    turning, _ = _run(1, 6.0, unbalance=2e-6)
    fixed, _ = _run(1, 6.0, unbalance=0.0)
    assert turning["x_p2p"] > 5.0 * fixed["x_p2p"] > 0.0
    assert fixed["displacement_rms"] > 0.0 and fixed["acceleration_rms"] == 0.0


@pytest.mark.parametrize("bad, said", [
    ({"contact_model": 1}, "contact_model = 1 is not allowed with fidelity = 1: must be 0"),
    ({"defect_location": 1, "defect_width": 1e-3, "defect_depth": 1e-6},
     "defect_location = 1 is not allowed with fidelity = 1: must be 0"),
    ({"outer_waviness_amplitude": 1e-7}, "outer_waviness_amplitude = 1e-07 is not allowed with fidelity = 1"),
])
def test_what_it_does_not_solve_is_refused_by_name(bad, said):
    with pytest.raises(ParameterError, match=said.replace("(", r"\(")):
        RotorBearingParameters(fidelity=1, **bad)
    RotorBearingParameters(fidelity=0, **bad)      # the dynamics take them
