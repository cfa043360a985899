"""Parameter defaults (the paper's Table 1) and their validation."""
import math

import pytest

from rotorbearing import ParameterError, RotorBearingParameters
from rotorbearing.one_bearing.parameters import field_names


def test_defaults_are_the_papers_table_1():
    p = RotorBearingParameters()
    assert (p.rotor_mass, p.damping, p.radial_load, p.n_balls) == (1.2, 200.0, 6.0, 11)
    assert (p.inner_race_radius, p.outer_race_radius, p.ball_diameter) == (9.37e-3, 14.43e-3, 4.762e-3)
    assert (p.radial_clearance, p.contact_stiffness, p.solver_step) == (2e-6, 7.055e9, 1e-5)
    assert math.isclose(p.speed_rpm, 5500.0, rel_tol=1e-15)
    assert (p.x_start, p.y_start, p.vx_start, p.vy_start, p.unbalance) == (1e-6, 1e-6, 0.0, 0.0, 0.0)


# (field, bad values): NaN and infinities for every real field, plus the
# zero/negative values that the physics forbids
REAL_FIELDS = [f for f in field_names() if f != "n_balls"]
NOT_POSITIVE = ["rotor_mass", "contact_stiffness", "inner_race_radius", "outer_race_radius",
                "ball_diameter", "solver_step", "displacement_limit"]
NEGATIVE = ["damping", "unbalance"]
CASES = ([(f, v) for f in REAL_FIELDS for v in (math.nan, math.inf, -math.inf, 1e300)]
         + [(f, v) for f in NOT_POSITIVE for v in (0.0, -1e-3)]
         + [(f, -1e-9) for f in NEGATIVE]
         + [("radial_clearance", -2.1e-5)]         # a negative clearance is a radial preload, down to 20 um
         + [(f, "1.0") for f in ("rotor_mass", "damping")]
         + [("n_balls", v) for v in (0, -3, 2.5, math.nan, "11", True, 101)])


@pytest.mark.parametrize("name,value", CASES)
def test_bad_value_is_refused_with_its_name_and_value(name, value):
    with pytest.raises(ParameterError) as info:
        RotorBearingParameters(**{name: value})
    message = str(info.value)
    # the name, the value as given (a float as Python prints it) and what is allowed
    assert message.startswith(f"{name} = {value!r} is not allowed: must be "), message


def test_geometry_relations_are_checked():
    with pytest.raises(ParameterError, match="outer_race_radius = 0.009 .* greater than inner_race_radius"):
        RotorBearingParameters(outer_race_radius=9e-3)
    # 16 balls of 4.762 mm do not fit on the 6002's pitch circle (radius 11.9 mm); 15 do
    with pytest.raises(ParameterError, match=r"n_balls = 16 .* overlap \(at most 15 fit\)"):
        RotorBearingParameters(n_balls=16)
    assert RotorBearingParameters(n_balls=15).n_balls == 15
    with pytest.raises(ParameterError, match="x_start = 0.001 .* displacement_limit"):
        RotorBearingParameters(x_start=1e-3)


def test_replace_validates_and_rejects_unknown_names():
    p = RotorBearingParameters()
    assert p.replace(n_balls=9).n_balls == 9
    with pytest.raises(ParameterError, match="rotor_mass = -1"):
        p.replace(rotor_mass=-1.0)
    with pytest.raises(ParameterError, match="unknown parameter 'mass'"):
        p.replace(mass=1.0)


def test_numpy_scalars_are_accepted_as_numbers():
    import numpy as np
    p = RotorBearingParameters(rotor_mass=np.float64(1.5), n_balls=np.int64(9))
    assert p.rotor_mass == 1.5 and type(p.rotor_mass) is float
    assert p.n_balls == 9 and type(p.n_balls) is int


def test_the_rotors_bearing_fields_are_the_ball_bearings_own():
    """RotorBearingParameters holds its bearing's fields flat: each is BallBearingParameters' field (same
    default, unit and description), none is missing, and ``bearing`` gives them back as one."""
    import dataclasses

    from rotorbearing import BallBearingParameters
    from rotorbearing.bearing import parameters as bearing
    from rotorbearing.one_bearing import parameters as rotor
    own = {f.name: f for f in dataclasses.fields(BallBearingParameters)}
    flat = {f.name: f for f in dataclasses.fields(RotorBearingParameters)}
    assert set(own) <= set(flat)
    assert set(flat) - set(own) == set(rotor.ROTOR_LEVEL) == {
        "rotor_mass", "radial_load", "unbalance", "omega", "solver_step", "x_start", "y_start", "vx_start", "vy_start",
        "displacement_limit", "max_solver_steps_per_step", "contact_model", "axial_load", "axial_preload",
        "preload_spring_stiffness", "z_start", "vz_start", "fidelity"}
    for name, f in own.items():
        assert (flat[name].default, flat[name].metadata) == (f.default, f.metadata), name
    assert {**bearing.RANGES, **bearing.INTEGER_RANGES}.items() <= {**rotor.RANGES, **rotor.INTEGER_RANGES}.items()
    p = RotorBearingParameters(n_balls=9, damping=150.0, defect_location=1, defect_width=1e-3, defect_depth=1e-6)
    assert p.bearing == BallBearingParameters(n_balls=9, damping=150.0, defect_location=1, defect_width=1e-3,
                                              defect_depth=1e-6)


def test_a_bearing_refuses_what_the_rotor_on_it_refuses():
    """The bearing's relations are checked by the bearing, with the same words, in either parameter set."""
    from rotorbearing import BallBearingParameters, TwoBearingRotorParameters
    bad = {"outer_race_radius": 9e-3}
    with pytest.raises(ParameterError) as alone:
        BallBearingParameters(**bad)
    with pytest.raises(ParameterError) as on_rotor:
        RotorBearingParameters(**bad)
    with pytest.raises(ParameterError) as at_station:
        TwoBearingRotorParameters().replace(**{"bearing_b.outer_race_radius": 9e-3})
    assert str(alone.value) == str(on_rotor.value)
    assert str(at_station.value) == f"bearing_b.{alone.value}"
    assert str(alone.value).startswith("outer_race_radius = 0.009 is not allowed: must be greater than")


def test_a_station_takes_a_ball_bearing_not_a_rotor():
    from rotorbearing import TwoBearingRotorParameters
    with pytest.raises(ParameterError, match=r"bearing_a = .* must be a BallBearingParameters \(a "
                                             r"RotorBearingParameters' is its \.bearing\)"):
        TwoBearingRotorParameters(bearing_a=RotorBearingParameters())
    assert TwoBearingRotorParameters(bearing_a=RotorBearingParameters(n_balls=9).bearing).bearing_a.n_balls == 9
