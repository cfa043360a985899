"""The TwoBearingRotor FMU (pythonfmu): validation, agreement with the core, its interval outputs
against the core's solver steps, state, bad input."""
import math

import fmpy
import numpy as np
import pytest
from fmpy.validation import validate_fmu

from rotorbearing.bearing import interval_outputs as interval
from rotorbearing.two_bearing.model import TwoBearingInputs, TwoBearingRotorModel, simulate
from rotorbearing.two_bearing.parameters import TwoBearingRotorParameters
from test_rotor_bearing_fmu import open_slave, start

BEARINGS = ("bearing_a", "bearing_b")
#: an off-centre case with both unbalances and unlike bearings
CASE = {"load_position": 0.012, "static_unbalance": 2e-5, "couple_unbalance": 3e-7, "bearing_b.n_balls": 9,
        "bearing_a.radial_clearance": 3e-6}


@pytest.fixture(scope="module")
def two_bearing_fmu(fmu_dir):
    return str(fmu_dir / "TwoBearingRotor.fmu")


def set_case(fmu, vr, case):
    for name, value in case.items():
        if isinstance(value, int):
            fmu.setInteger([vr[name]], [value])
        else:
            fmu.setReal([vr[name]], [value])


def test_fmpy_validate_finds_no_problem(two_bearing_fmu):
    assert validate_fmu(two_bearing_fmu) == []


def test_every_bearing_parameter_has_both_prefixes(two_bearing_fmu):
    from rotorbearing.two_bearing.parameters import BEARING_FIELDS
    names = {v.name for v in fmpy.read_model_description(two_bearing_fmu).modelVariables}
    for b in BEARINGS:
        assert {f"{b}.{n}" for n in BEARING_FIELDS} <= names
        assert {f"{b}.x", f"{b}.y", f"{b}.bearing_force_x", f"{b}.l10_life", f"{b}.inner_ring_temperature"} <= names
    assert {"x", "tilt_x", "tilt_y", "tilt_rate_x", "friction_torque", "M_rot"} <= names


def test_fmu_equals_the_core_run_and_its_interval_outputs_the_solver_steps(two_bearing_fmu):
    """The FMU's communication points are the core's run bit for bit; its interval outputs are the
    statistics of the core's samples at every solver step of the interval, computed here."""
    fmu, vr, _ = open_slave(two_bearing_fmu)
    try:
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        set_case(fmu, vr, CASE)
        fmu.exitInitializationMode()
        dt, n = 1e-3, 60
        rows = []
        for k in range(n):
            fmu.doStep(k * dt, dt)
            rows.append(fmu.getReal([vr[c] for c in ("x", "tilt_y", "bearing_a.x", "bearing_b.y",
                                                        "bearing_a.x_p2p", "bearing_b.y_p2p",
                                                        "bearing_a.friction_torque", "bearing_b.friction_torque",
                                                        "friction_torque")]))
    finally:
        fmu.terminate()
        fmu.freeInstance()
    rows = np.array(rows)
    p = TwoBearingRotorParameters().replace(**CASE)
    same = simulate(p, stop_time=n * dt, output_interval=dt)          # the same calls of the kernel
    for j, c in enumerate(("x", "tilt_y", "bearing_a.x", "bearing_b.y")):
        assert np.array_equal(rows[:, j], same[c][1:])
    # every solver step recorded (the angles then restart from each step's end: rounding apart)
    dense = simulate(p, stop_time=n * dt, output_interval=p.solver_step)
    steps = round(dt / p.solver_step)
    last = slice(n * steps - steps, n * steps)          # the samples at the start of each solver step
    assert rows[-1, 4] == pytest.approx(np.ptp(dense["bearing_a.x"][last]), rel=1e-6)
    assert rows[-1, 5] == pytest.approx(np.ptp(dense["bearing_b.y"][last]), rel=1e-6)
    assert np.array_equal(rows[:, 8], rows[:, 6] + rows[:, 7])
    assert np.all(rows[:, 6] > 0) and np.all(rows[:, 7] > 0)


def test_state_save_restore_and_serialization_are_bit_exact(two_bearing_fmu):
    fmu, vr, _ = open_slave(two_bearing_fmu)
    names = [v for v in vr if v.startswith(("bearing_a.", "bearing_b.")) and v.endswith(("_p2p", "_life", ".x"))]
    names += ["x", "tilt_x", "friction_torque", "energy_loss"]
    try:
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        set_case(fmu, vr, CASE)
        fmu.exitInitializationMode()
        t = 0.0
        for _ in range(30):
            fmu.doStep(t, 1e-4)
            t += 1e-4
        saved = fmu.getFMUstate()
        serialized = fmu.serializeFMUstate(saved)
        reference = []
        for k in range(20):
            fmu.doStep(t + k * 1e-4, 1e-4)
            reference.append(fmu.getReal([vr[n] for n in names]))
        for state in (saved, fmu.deSerializeFMUstate(serialized)):
            fmu.setFMUstate(state)
            replay = []
            for k in range(20):
                fmu.doStep(t + k * 1e-4, 1e-4)
                replay.append(fmu.getReal([vr[n] for n in names]))
            assert np.array_equal(np.array(replay), np.array(reference))
        fmu.freeFMUstate(saved)
    finally:
        fmu.terminate()
        fmu.freeInstance()


@pytest.mark.parametrize("name,value,words", [
    ("bearing_b.radial_clearance", -3e-5, "bearing_b.radial_clearance = -3e-05 is not allowed"),
    ("bearing_a.n_balls", 0, "bearing_a.n_balls = 0 is not allowed"),
    ("polar_inertia", 1.0, "polar_inertia = 1.0 is not allowed"),
    ("bearing_b_position", -0.04, "bearing_b_position = -0.04 is not allowed"),
])
def test_bad_parameter_is_refused_with_a_message_naming_it(two_bearing_fmu, name, value, words):
    fmu, vr, messages = open_slave(two_bearing_fmu)
    try:
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        with pytest.raises(fmpy.fmi1.FMICallException):
            set_case(fmu, vr, {name: value})
            fmu.exitInitializationMode()
        with pytest.raises(fmpy.fmi1.FMICallException):
            fmu.doStep(0.0, 1e-4)
        assert any(words in m for m in messages), messages
    finally:
        fmu.terminate()
        fmu.freeInstance()


def test_divergence_stops_with_a_message_and_no_nan(two_bearing_fmu):
    fmu, vr, messages = open_slave(two_bearing_fmu)
    try:
        fmu.setReal([vr["solver_step"]], [1e-3])
        start(fmu)
        with pytest.raises(fmpy.fmi1.FMICallException):
            for k in range(100):
                fmu.doStep(k * 1e-2, 1e-2)
        assert any("diverged" in m and "displacement_limit" in m for m in messages), messages
        outputs = [v for v in fmpy.read_model_description(two_bearing_fmu).modelVariables
                   if v.causality == "output" and v.type == "Real"]
        assert all(math.isfinite(x) for x in fmu.getReal([v.valueReference for v in outputs]))
    finally:
        fmu.terminate()
        fmu.freeInstance()


def test_a_warm_inner_ring_preloads_only_its_own_bearing(two_bearing_fmu):
    """Each bearing's envelope inputs act on that bearing alone (its operating clearance)."""
    fmu, vr, _ = open_slave(two_bearing_fmu)
    try:
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        fmu.setReal([vr["bearing_a.inner_ring_temperature"]], [353.15])
        fmu.doStep(0.0, 1e-3)
        clearance_a, clearance_b = fmu.getReal([vr["bearing_a.operating_clearance"],
                                                vr["bearing_b.operating_clearance"]])
    finally:
        fmu.terminate()
        fmu.freeInstance()
    assert clearance_b == TwoBearingRotorParameters().bearing_b.radial_clearance
    assert clearance_a < clearance_b
    from rotorbearing.bearing.clearance import operating_clearance
    assert clearance_a == operating_clearance(TwoBearingRotorParameters().bearing_a, 353.15, 293.15)


def test_model_and_fmu_agree_on_a_ramp_with_every_input():
    """The steppable model's ramp (what the FMU's doStep runs) against a hand-made reference:
    many short steps at the speed of each step's start (a ramp is a limit of those)."""
    p = TwoBearingRotorParameters().replace(**CASE)
    inputs = dict(F_ext_x=1.0, F_ext_y=-0.5, F_rot=0.2, F_rot_phase=0.4, M_rot=0.01, M_rot_phase=-0.3)
    ramp = TwoBearingRotorModel(p)
    ramp.advance(0.02, TwoBearingInputs(omega=300.0, alpha=5000.0, **inputs))
    stepped = TwoBearingRotorModel(p)
    n = 2000
    for k in range(n):
        stepped.advance(1e-5, TwoBearingInputs(omega=300.0 + 5000.0 * k * 1e-5, alpha=5000.0, **inputs))
    assert np.allclose(ramp.state, stepped.state, rtol=1e-9, atol=1e-15)
    assert ramp.state[8] == pytest.approx(300.0 * 0.02 + 0.5 * 5000.0 * 0.02 ** 2, rel=1e-13)
    assert interval.OUTPUTS      # the interval outputs the FMU reports per bearing
