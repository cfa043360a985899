"""The native FMUs (C, FMI 2.0 and 3.0) against the pythonfmu FMUs, whose
model is the numba kernel: every output of every case equal to 1e-12 of its
peak-to-peak over 0.2 s (bit for bit where the arithmetic allows; TwoBearingRotor
bit for bit in every case), plus their interface, capabilities and FMU states."""
import math

import fmpy
import numpy as np
import pytest
from fmpy.validation import validate_fmu

from stepping import Stepper, max_relative_difference, run

from rotorbearing.bearing import contact
from rotorbearing.bearing.contact_3d import ball_loads_3d
import rotorbearing as rb
from rotorbearing.one_bearing.model import axial_constants
from rotorbearing.two_bearing import kernel as two_bearing
from rotorbearing.two_bearing.model import TwoBearingRotorModel
from rotorbearing.two_bearing.parameters import TwoBearingRotorParameters
from conftest import MODELS

FMUS = tuple(MODELS)
TOLERANCE = 1e-12     # of each output's peak-to-peak over the run (the bound)

OUTER_DEFECT = {"defect_location": 1, "defect_width": 5e-4, "defect_depth": 2e-5, "defect_angle": 0.3}
INNER_DEFECT = {"defect_location": 2, "defect_width": 4e-4, "defect_depth": 5e-6, "defect_angle": 1.1}
BALL_DEFECT = {"defect_location": 3, "defect_width": 3e-4, "defect_depth": 2e-5, "defect_angle": 2.0}
HYBRID = {"inner_groove_conformity": 0.515, "outer_groove_conformity": 0.535, "ball_modulus": 310e9,
          "ball_poisson": 0.26, "ball_density": 3200.0, "contact_stiffness": 8.0e9}
#: a k5-like shaft fit and an N6-like housing fit on a hollow shaft in an aluminium housing
FITS = {"shaft_fit_interference": 3e-6, "housing_fit_interference": 4e-6, "shaft_bore_diameter": 6e-3}
ROTOR_CASES = {
    "9 balls": ({"n_balls": 9}, None, 1e-4),
    "10 balls": ({"n_balls": 10}, None, 1e-4),
    "11 balls": ({}, None, 1e-4),
    "ramp (alpha != 0)": ({"n_balls": 10}, lambda k, t: {"omega": 300.0 + 4000.0 * t, "alpha": 4000.0}, 1e-4),
    "internal unbalance": ({"unbalance": 5e-6, "n_balls": 9}, None, 1e-4),
    "F_ext and F_rot": ({}, lambda k, t: {"F_ext_x": 2.0 * math.sin(300.0 * t), "F_ext_y": 1.5, "F_rot": 3.0,
                                          "F_rot_phase": 0.4 + t}, 1e-4),
    "step not a whole number of solver steps": ({"n_balls": 9}, None, 1.23e-4),
    # the surface faults: every defect location and each race's waviness, at constant speed, in a
    # ramp with forces (the channels' accelerating path) and with a shortened last solver step
    "outer-race defect": ({"n_balls": 9, **OUTER_DEFECT}, None, 1e-4),
    "inner-race defect": ({"n_balls": 9, **INNER_DEFECT}, None, 1e-4),
    "ball defect": ({"n_balls": 9, **BALL_DEFECT}, None, 1e-4),
    "outer-race waviness": ({"n_balls": 9, "outer_waviness_order": 10, "outer_waviness_amplitude": 5e-8}, None, 1e-4),
    "inner-race waviness": ({"n_balls": 11, "inner_waviness_order": 12, "inner_waviness_amplitude": 5e-8}, None,
                            1e-4),
    "defect and both wavinesses, ramp with forces": (
        {"n_balls": 10, **INNER_DEFECT, "outer_waviness_order": 7, "outer_waviness_amplitude": 3e-8,
         "inner_waviness_order": 9, "inner_waviness_amplitude": 3e-8, "unbalance": 2e-6},
        lambda k, t: {"omega": 300.0 + 4000.0 * t, "alpha": 4000.0, "F_ext_y": 1.5, "F_rot": 2.0,
                      "F_rot_phase": 0.4 + t}, 1e-4),
    "ball defect, step not a whole number of solver steps": ({"n_balls": 9, **BALL_DEFECT}, None, 1.23e-4),
    # steps of 100 solver steps: the channels turn incrementally across kernel.CHANNEL_RESYNC steps and resync
    "ball defect, long steps": ({"n_balls": 9, **BALL_DEFECT}, None, 1e-3),
    "inner-race defect and both wavinesses, long steps": (
        {"n_balls": 10, **INNER_DEFECT, "outer_waviness_order": 7, "outer_waviness_amplitude": 3e-8,
         "inner_waviness_order": 9, "inner_waviness_amplitude": 3e-8}, None, 1.0037e-3),
    # the operating envelope: the ratings from the geometry are those of every case above (9, 10, 11
    # balls); a preload, temperatures that ramp, a viscosity curve with a dilution that changes, ratings given
    "preload (a warm inner ring)": ({"n_balls": 9, "inner_ring_temperature": 373.15,
                                     "outer_ring_temperature": 333.15}, None, 1e-4),
    "temperature ramp": ({"n_balls": 11}, lambda k, t: {"inner_ring_temperature": 293.15 + 400.0 * t,
                                                        "outer_ring_temperature": 293.15 + 250.0 * t,
                                                        "oil_temperature": 293.15 + 300.0 * t}, 1e-4),
    "viscosity curve with dilution": ({"n_balls": 10, "viscosity_40": 68e-6, "viscosity_100": 8.5e-6},
                                      lambda k, t: {"oil_temperature": 253.15 + 500.0 * t,
                                                    "viscosity_factor": 0.4 + 2.5 * t}, 1e-4),
    "ratings given, a heavy load": ({"n_balls": 11, "dynamic_load_rating": 5600.0, "static_load_rating": 2830.0,
                                     "fatigue_load_limit": 150.0, "contamination_factor": 0.3, "radial_load": 300.0,
                                     "lubricant_viscosity": 5e-6}, None, 1e-4),
    # the contact in three dimensions: a wave-spring preload, an axial force that changes with a ramp and the
    # radial forces, a negative clearance, a shortened last solver step
    "3D contact, wave-spring preload": ({"n_balls": 9, "contact_model": 1, "axial_preload": 50.0,
                                         "preload_spring_stiffness": 1e5, "unbalance": 2e-6}, None, 1e-4),
    "3D contact, ramp with F_ext_z and forces": (
        {"n_balls": 10, "contact_model": 1, "axial_load": -10.0, "unbalance": 2e-6, "z_start": -1e-5},
        lambda k, t: {"omega": 300.0 + 4000.0 * t, "alpha": 4000.0, "F_ext_z": 5.0 * math.sin(200.0 * t),
                      "F_ext_y": 1.5, "F_rot": 2.0, "F_rot_phase": 0.4 + t}, 1e-4),
    "3D contact, negative clearance": ({"n_balls": 11, "contact_model": 1, "radial_clearance": -1e-6,
                                        "axial_preload": 20.0}, None, 1e-4),
    "3D contact, step not a whole number of solver steps": ({"n_balls": 9, "contact_model": 1, "axial_preload": 30.0},
                                                            None, 1.23e-4),
    # a hybrid bearing: silicon-nitride balls, each race its own groove, in both contacts (the 3D one's A and
    # R_i, the pressure, film and capacities of each race)
    "hybrid bearing, own grooves": ({"n_balls": 9, **HYBRID}, None, 1e-4),
    # the rings' fits: a preload from both fits, the aluminium housing letting go as the outer ring warms
    "fits, the housing letting go": ({"n_balls": 9, **FITS}, lambda k, t: {"inner_ring_temperature": 293.15 + 300.0 * t,
                                                                          "outer_ring_temperature": 293.15 + 200.0 * t},
                                     1e-4),
    "3D contact, hybrid bearing, own grooves": ({"n_balls": 10, "contact_model": 1, "axial_preload": 40.0, **HYBRID},
                                                None, 1e-4),
    # the quasi-static fidelity: the equilibria at long steps, a rotating load and a ramp, the envelope changing
    "quasi-static, ramp with unbalance and F_rot, long steps": (
        {"n_balls": 9, "fidelity": 1, "unbalance": 2e-6},
        lambda k, t: {"omega": 300.0 + 400.0 * t, "alpha": 400.0, "F_rot": 2.0, "F_rot_phase": 0.4 + t,
                      "oil_temperature": 293.15 + 20.0 * t}, 1e-2),
    "quasi-static, no rotating load, a step not a whole number of solver steps": (
        {"fidelity": 1, "radial_load": 60.0}, None, 1.23e-2),
}
MOTOR_CASES = {
    "ramped profile": ({"ramp_start": 0.02, "ramp_time": 0.1, "speed_start_rpm": 1000.0, "speed_end_rpm": 6000.0},
                       None, 1e-4),
    "speed command": ({"use_speed_command": 1, "speed_command": 300.0},
                      lambda k, t: {"speed_command": 300.0 + 2000.0 * t}, 1.7e-4),
}
UNBALANCE_CASES = {
    "balance grade, accelerating": ({"balance_grade": 6.3},
                                    lambda k, t: {"omega": 200.0 + 3000.0 * t, "alpha": 3000.0,
                                                  "rotor_angle": 200.0 * t + 1500.0 * t * t}, 1e-4),
    "given unbalance": ({"unbalance": 2e-6, "phase": 0.7},
                        lambda k, t: {"omega": 576.0, "rotor_angle": 576.0 * t}, 1e-4),
    # the couple: a run-up, and a speed that reverses under an acceleration that changes sign
    # (every quadrant of the direction's atan2)
    "couple and unbalance, accelerating": ({"unbalance": 2e-6, "phase": 0.7, "couple_unbalance": 3e-7,
                                            "couple_phase": -1.1},
                                           lambda k, t: {"omega": 200.0 + 3000.0 * t, "alpha": 3000.0,
                                                         "rotor_angle": 200.0 * t + 1500.0 * t * t}, 1e-4),
    "couple, speed and acceleration changing sign": ({"balance_grade": 2.5, "couple_unbalance": 1e-6,
                                                      "couple_phase": 2.9},
                                                     lambda k, t: {"omega": 300.0 - 3000.0 * t,
                                                                   "alpha": 4e5 * math.sin(60.0 * t),
                                                                   "rotor_angle": 300.0 * t}, 1e-4),
}


def on(bearing, changes):
    """RotorBearing's parameters or inputs ``changes`` as those of one of TwoBearingRotor's bearings."""
    return {f"{bearing}.{name}": value for name, value in changes.items()}


#: TwoBearingRotor (starts, inputs(k, t), communication step[, steps]): every output after every step bit for
#: bit, also the interval outputs; the balls, the loads' and unbalances' positions, the tilts, the inputs, a
#: fault on one bearing (the other sound), the operating envelope of each bearing on its own
TWO_BEARING_CASES = {
    "11 balls at both": ({}, None, 1e-4),
    "9 and 10 balls, the load off the centre, static and couple unbalance": (
        {"bearing_a.n_balls": 9, "bearing_b.n_balls": 10, "load_position": 0.015, "static_unbalance": 3e-6,
         "unbalance_position": 0.01, "couple_unbalance": 2e-7, "couple_unbalance_phase": 0.5}, None, 1e-4),
    "a tilted start, the bearings off the centre": (
        {"tilt_x_start": 2e-5, "tilt_y_start": -1e-5, "tilt_rate_x_start": 0.05, "bearing_a_position": -0.03,
         "bearing_b_position": 0.05, "polar_inertia": 0.0016}, None, 1e-4),
    "ramp (alpha != 0) with F_rot and M_rot": (
        {"bearing_a.n_balls": 9, "static_unbalance": 2e-6, "couple_unbalance": 1e-7},
        lambda k, t: {"omega": 300.0 + 4000.0 * t, "alpha": 4000.0, "F_rot": 1.0, "F_rot_phase": 0.4 + t,
                      "M_rot": 0.01, "M_rot_phase": 0.3 + t}, 1e-4),
    "F_ext": ({"load_position": -0.01}, lambda k, t: {"F_ext_x": 2.0 * math.sin(300.0 * t), "F_ext_y": 1.5}, 1e-4),
    "step not a whole number of solver steps": ({"bearing_b.n_balls": 9}, None, 1.23e-4),
    # 0.5 s in steps of 100 solver steps: the interval outputs of a settled run
    "settled, long steps": ({"bearing_a.n_balls": 9, "static_unbalance": 2e-6, "couple_unbalance": 1e-7}, None,
                            1e-3, 500),
    "bearing a: ball defect and outer-race waviness": (
        {"bearing_a.n_balls": 9, **on("bearing_a", BALL_DEFECT), "bearing_a.outer_waviness_order": 7,
         "bearing_a.outer_waviness_amplitude": 3e-8}, None, 1e-4),
    "bearing b: outer-race defect, ramp with forces": (
        {"bearing_b.n_balls": 9, **on("bearing_b", OUTER_DEFECT), "static_unbalance": 2e-6},
        lambda k, t: {"omega": 300.0 + 4000.0 * t, "alpha": 4000.0, "F_ext_y": 1.5, "F_rot": 2.0,
                      "F_rot_phase": 0.4 + t}, 1e-4),
    "bearing b: inner-race defect and both wavinesses, step not a whole number of solver steps": (
        {"bearing_b.n_balls": 10, **on("bearing_b", INNER_DEFECT), "bearing_b.outer_waviness_order": 7,
         "bearing_b.outer_waviness_amplitude": 3e-8, "bearing_b.inner_waviness_order": 9,
         "bearing_b.inner_waviness_amplitude": 3e-8}, None, 1.23e-4),
    "preload at bearing a (a warm inner ring)": (
        {"bearing_a.inner_ring_temperature": 373.15, "bearing_a.outer_ring_temperature": 333.15}, None, 1e-4),
    "temperature ramp at bearing b, a viscosity curve with dilution at bearing a": (
        {"bearing_a.viscosity_40": 68e-6, "bearing_a.viscosity_100": 8.5e-6},
        lambda k, t: {"bearing_b.inner_ring_temperature": 293.15 + 400.0 * t,
                      "bearing_b.outer_ring_temperature": 293.15 + 250.0 * t,
                      "bearing_a.oil_temperature": 253.15 + 500.0 * t, "bearing_a.viscosity_factor": 0.4 + 2.5 * t},
        1e-4),
    "bearing a hybrid with its own grooves": ({"bearing_b.n_balls": 9, **on("bearing_a", HYBRID)}, None, 1e-4),
    "fits at bearing b, its housing letting go": ({**on("bearing_b", FITS)},
                                                  lambda k, t: {"bearing_b.outer_ring_temperature": 293.15 + 200.0 * t},
                                                  1e-4),
    "ratings given at bearing b, a heavy load": (
        {**on("bearing_b", {"dynamic_load_rating": 5600.0, "static_load_rating": 2830.0, "fatigue_load_limit": 150.0,
                            "contamination_factor": 0.3, "lubricant_viscosity": 5e-6}), "radial_load": 300.0},
        None, 1e-4),
}
CASES = {"RotorBearing": ROTOR_CASES, "TwoBearingRotor": TWO_BEARING_CASES}


@pytest.fixture(scope="module")
def native(fmu_dir):
    return fmu_dir / "native"


def _equal_runs(python_fmu, native_fmu, starts, inputs, step, n=None):
    n = n or int(round(0.2 / step))
    a = run(python_fmu, starts, n, step, inputs, name="python")
    b = run(native_fmu, starts, n, step, inputs, name="native")
    return a, b, max_relative_difference(a, b)


@pytest.mark.parametrize("case", ROTOR_CASES)
def test_rotor_bearing_native_equals_pythonfmu(case, fmu_dir, native):
    starts, inputs, step = ROTOR_CASES[case]
    a, b, diff = _equal_runs(fmu_dir / "RotorBearing.fmu", native / "fmi2" / "RotorBearing.fmu", starts, inputs, step)
    assert a.failed_at is None and b.failed_at is None, (a.messages, b.messages)
    assert np.ptp(a.outputs["x"]) > 1e-8        # a run that moves (the comparison has something to compare)
    worst = max(diff, key=diff.get)
    assert diff[worst] <= TOLERANCE, (worst, diff)
    print(f"{case}: largest difference {diff[worst]:.3g} of the peak-to-peak ({worst})")


@pytest.mark.parametrize("case", TWO_BEARING_CASES)
def test_two_bearing_rotor_native_equals_pythonfmu_bit_for_bit(case, fmu_dir, native):
    starts, inputs, step, *n = TWO_BEARING_CASES[case]
    a, b, diff = _equal_runs(fmu_dir / "TwoBearingRotor.fmu", native / "fmi2" / "TwoBearingRotor.fmu", starts, inputs,
                             step, *n)
    assert a.failed_at is None and b.failed_at is None, (a.messages, b.messages)
    assert np.ptp(a.outputs["bearing_a.x"]) > 1e-8 and np.ptp(a.outputs["bearing_b.x"]) > 1e-8
    unequal = {name: diff[name] for name in a.outputs if not np.array_equal(a.outputs[name], b.outputs[name])}
    assert unequal == {}, unequal
    assert b.messages == a.messages        # the same warnings (each bearing's minimum load), the same words


@pytest.mark.parametrize("case", MOTOR_CASES)
def test_motor_load_native_equals_pythonfmu(case, fmu_dir, native):
    starts, inputs, step = MOTOR_CASES[case]
    a, b, diff = _equal_runs(fmu_dir / "MotorLoad.fmu", native / "fmi2" / "MotorLoad.fmu", starts, inputs, step)
    assert np.ptp(a.outputs["omega"]) > 10.0
    assert max(diff.values()) <= TOLERANCE, diff


@pytest.mark.parametrize("case", UNBALANCE_CASES)
def test_unbalance_native_equals_pythonfmu(case, fmu_dir, native):
    starts, inputs, step = UNBALANCE_CASES[case]
    a, b, diff = _equal_runs(fmu_dir / "Unbalance.fmu", native / "fmi2" / "Unbalance.fmu", starts, inputs, step)
    assert np.ptp(a.outputs["F_x"]) > 1e-3
    # independent of both: the couple's amplitude written out, at the inputs each row was read at (the start
    # values, then those of step k); a few ulp apart (U*omega*omega, hypot against sqrt(omega^4 + alpha^2)),
    # exactly 0 without a couple
    couple, held = starts.get("couple_unbalance", 0.0), {"omega": 5500 * rb.RPM, "alpha": 0.0}
    rows = [held]
    for k in range(len(a.outputs["M_rot"]) - 1):
        rows.append(held := {**held, **inputs(k, k * step)})
    omega, alpha = (np.array([r[name] for r in rows]) for name in ("omega", "alpha"))
    for run_ in (a, b):
        np.testing.assert_allclose(run_.outputs["M_rot"], couple * np.sqrt(omega ** 4 + alpha ** 2), rtol=4e-15,
                                   atol=0.0)
    if couple:
        assert np.ptp(a.outputs["M_rot_phase"]) > 1e-3        # the direction moves: something to compare
    assert max(diff.values()) <= TOLERANCE, diff


@pytest.mark.parametrize("name, case", [
    *(("RotorBearing", case) for case in ("9 balls", "ramp (alpha != 0)", "F_ext and F_rot",
                                          "step not a whole number of solver steps", "ball defect",
                                          "defect and both wavinesses, ramp with forces",
                                          "preload (a warm inner ring)", "viscosity curve with dilution",
                                          "3D contact, ramp with F_ext_z and forces",
                                          "3D contact, step not a whole number of solver steps",
                                          "quasi-static, ramp with unbalance and F_rot, long steps")),
    *(("TwoBearingRotor", case) for case in ("9 and 10 balls, the load off the centre, static and couple unbalance",
                                             "ramp (alpha != 0) with F_rot and M_rot",
                                             "bearing a: ball defect and outer-race waviness",
                                             "temperature ramp at bearing b, a viscosity curve with dilution at "
                                             "bearing a"))])
def test_fmi3_equals_fmi2(name, case, native):
    starts, inputs, step, *_ = CASES[name][case]
    a, b, diff = _equal_runs(native / "fmi2" / f"{name}.fmu", native / "fmi3" / f"{name}.fmu", starts, inputs, step,
                             n=500)
    assert max(diff.values()) == 0.0, diff


@pytest.mark.parametrize("name, case", [("MotorLoad", "ramped profile"), ("Unbalance", "balance grade, accelerating"),
                                        ("Unbalance", "couple, speed and acceleration changing sign")])
def test_fmi3_motor_and_unbalance_equal_fmi2(name, case, native):
    starts, inputs, step = (MOTOR_CASES if name == "MotorLoad" else UNBALANCE_CASES)[case]
    a, b, diff = _equal_runs(native / "fmi2" / f"{name}.fmu", native / "fmi3" / f"{name}.fmu", starts, inputs, step,
                             n=500)
    assert max(diff.values()) == 0.0, diff


#: a displacement limit the first swing crosses: RotorBearing settles at 2.78 µm, TwoBearingRotor's stations at 2.3 µm
DIVERGING = {"RotorBearing": {"displacement_limit": 2.5e-6}, "TwoBearingRotor": {"displacement_limit": 2e-6}}


@pytest.mark.parametrize("name", DIVERGING)
def test_divergence_at_displacement_limit_is_the_same_error(name, fmu_dir, native):
    starts = DIVERGING[name]
    a = run(fmu_dir / f"{name}.fmu", starts, 2000, 1e-4)
    b = run(native / "fmi2" / f"{name}.fmu", starts, 2000, 1e-4)
    assert a.failed_at is not None and a.failed_at == b.failed_at
    said_a = [m for m in a.messages if "diverged" in m]
    said_b = [m for m in b.messages if "diverged" in m]
    assert said_b and said_a[0] == said_b[0], (said_a, said_b)        # same time, same last good state
    for output in a.outputs:
        assert np.all(np.isfinite(b.outputs[output])), output
        assert a.outputs[output][-1] == b.outputs[output][-1], output
    # the fault sticks: the next step is refused with the reason, the outputs stay finite
    s = Stepper(native / "fmi2" / f"{name}.fmu", starts)
    try:
        with pytest.raises(Exception):
            for k in range(2000):
                s.step(1e-4)
        with pytest.raises(Exception):
            s.step(1e-4)
        assert any("refused: doStep from t" in m for m in s.messages), s.messages[-3:]
        assert all(math.isfinite(v) for v in s.read().values())
    finally:
        s.close()


#: a run with an unbalance, for the FMU states
UNBALANCED = {"RotorBearing": {"n_balls": 9, "unbalance": 2e-6},
              "RotorBearing, 3D contact": {"n_balls": 9, "unbalance": 2e-6, "contact_model": 1, "axial_preload": 30.0,
                                           "preload_spring_stiffness": 1e5},
              "TwoBearingRotor": {"bearing_a.n_balls": 9, "static_unbalance": 2e-6, "couple_unbalance": 1e-7,
                                  "couple_unbalance_phase": 0.4}}


@pytest.mark.parametrize("version", ["fmi2", "fmi3"])
@pytest.mark.parametrize("name", UNBALANCED)
def test_state_get_set_and_serialize_in_the_middle_of_a_run(name, version, fmu_dir, native):
    """Save at 0.1 s, go on, restore (through bytes), go on: equal to the straight run,
    and to the pythonfmu FMU doing the same."""
    starts, name = UNBALANCED[name], name.split(",")[0]

    def replay(path):
        s = Stepper(path, starts)
        try:
            for _ in range(1000):
                s.step(1e-4)
            state = s.fmu.getFMUState() if s.fmi3 else s.fmu.getFMUstate()
            data = (s.fmu.serializeFMUState if s.fmi3 else s.fmu.serializeFMUstate)(state)
            saved = s.read()
            for _ in range(500):
                s.step(1e-4)
            restored = (s.fmu.deserializeFMUState if s.fmi3 else s.fmu.deSerializeFMUstate)(data)
            (s.fmu.setFMUState if s.fmi3 else s.fmu.setFMUstate)(restored)
            s.time = 0.1
            assert s.read() == saved
            for _ in range(1000):
                s.step(1e-4)
            return s.read()
        finally:
            s.close()

    straight = run(native / version / f"{name}.fmu", starts, 2000, 1e-4)
    replayed = replay(native / version / f"{name}.fmu")
    assert replayed == {k: v[-1] for k, v in straight.outputs.items()}
    if version == "fmi2":
        assert replay(fmu_dir / f"{name}.fmu") == replayed


def test_a_state_of_another_fmu_or_altered_bytes_is_refused_and_loses_nothing(native):
    s = Stepper(native / "fmi2" / "RotorBearing.fmu")
    m = Stepper(native / "fmi2" / "MotorLoad.fmu")
    try:
        s.step(1e-4)
        before = s.read()
        data = bytearray(s.fmu.serializeFMUstate(s.fmu.getFMUstate()))
        data[200] ^= 0xFF
        with pytest.raises(Exception):
            s.fmu.deSerializeFMUstate(bytes(data))
        motor_bytes = m.fmu.serializeFMUstate(m.fmu.getFMUstate())
        with pytest.raises(Exception):
            s.fmu.deSerializeFMUstate(motor_bytes)
        said = s.messages + m.messages      # fmpy's printf proxy hands every message to the latest logger
        assert any("checksum does not match" in msg for msg in said), said
        assert sum("deserializing the FMU state refused" in msg for msg in said) == 2, said
        assert s.read() == before
        s.step(1e-4)                        # still usable
    finally:
        s.close()
        m.close()


def test_fmi3_ball_loads_are_the_kernels_and_sum_to_the_bearing_force(native):
    s = Stepper(native / "fmi3" / "RotorBearing.fmu", {"n_balls": 9})
    try:
        for _ in range(777):
            s.step(1e-4)
        loads = s.get("ball_loads")
        out = s.read()
        x, y, cage = out["x"], out["y"], out["cage_angle"]
    finally:
        s.close()
    assert loads.shape == (9,)
    p = rb.RotorBearingParameters(n_balls=9)
    ball_cos, ball_sin = contact.ball_tables(9)
    expected = np.empty(9)
    contact.ball_loads(x, y, math.cos(cage), math.sin(cage), p.radial_clearance, p.contact_stiffness, ball_cos,
                      ball_sin, expected)
    assert np.array_equal(loads, expected)
    theta = 2 * np.pi * np.arange(9) / 9 + cage
    assert np.isclose((loads * np.cos(theta)).sum(), out["bearing_force_x"], rtol=1e-12)
    assert np.isclose((loads * np.sin(theta)).sum(), out["bearing_force_y"], rtol=1e-12, atol=1e-12)
    assert (loads > 0).sum() == out["n_loaded_balls"] and loads.max() == out["max_ball_load"]


def test_fmi3_contact_angles_and_ball_loads_of_the_3d_contact_are_the_kernels(native):
    """contact_model 1: FMI 3.0's ball_loads and contact_angles are contact_3d.ball_loads_3d's at the
    state, and the balls' loads at their angles sum to the bearing's radial and axial force."""
    starts = {"n_balls": 9, "contact_model": 1, "axial_preload": 40.0, "unbalance": 2e-6}
    s = Stepper(native / "fmi3" / "RotorBearing.fmu", starts)
    try:
        for _ in range(777):
            s.step(1e-4)
        loads, angles = s.get("ball_loads"), s.get("contact_angles")
        out = s.read()
    finally:
        s.close()
    p = rb.RotorBearingParameters(**starts)
    groove_distance, _, _ = axial_constants(p)
    ball_cos, ball_sin = contact.ball_tables(9)
    expected, expected_angles = np.empty(9), np.empty(9)
    cage = out["cage_angle"]
    ball_loads_3d(out["x"], out["y"], out["z"], math.cos(cage), math.sin(cage), p.radial_clearance,
                  p.contact_stiffness, groove_distance, ball_cos, ball_sin, expected, expected_angles)
    assert np.array_equal(loads, expected) and np.array_equal(angles, expected_angles)
    theta = 2 * np.pi * np.arange(9) / 9 + cage
    assert np.isclose((loads * np.cos(angles) * np.cos(theta)).sum(), out["bearing_force_x"], rtol=1e-12)
    assert np.isclose((loads * np.sin(angles)).sum(), out["bearing_force_z"], rtol=1e-12)
    assert np.isclose((loads * np.sin(angles)).sum(), 40.0, rtol=1e-2)       # the preload, carried
    loaded = loads > 0
    assert out["contact_angle_min"] == angles[loaded].min() and out["contact_angle_max"] == angles[loaded].max()


def test_fmi3_ball_loads_of_each_bearing_are_the_kernels_and_sum_to_its_force(native):
    starts = {"bearing_a.n_balls": 9, "bearing_b.n_balls": 10, "load_position": 0.02, "couple_unbalance": 1e-7,
              **on("bearing_b", BALL_DEFECT)}
    s = Stepper(native / "fmi3" / "TwoBearingRotor.fmu", starts)
    try:
        for _ in range(777):
            s.step(1e-4)
        loads = [s.get(f"{b}.ball_loads") for b in two_bearing.BEARINGS]
        out = s.read()
    finally:
        s.close()
    model = TwoBearingRotorModel(TwoBearingRotorParameters.from_flat(starts))
    state = np.array([out[n] for n in two_bearing.STATE_NAMES])
    for i, (b, n) in enumerate(zip(two_bearing.BEARINGS, (9, 10))):
        assert loads[i].shape == (n,)
        expected = np.empty(n)
        two_bearing.station_ball_loads(state, state[9 + i], model.bearings[i], model.faults[i], expected)
        assert np.array_equal(loads[i], expected), b
        theta = 2 * np.pi * np.arange(n) / n + out[f"{b}.cage_angle"]
        assert np.isclose((loads[i] * np.cos(theta)).sum(), out[f"{b}.bearing_force_x"], rtol=1e-12), b
        assert np.isclose((loads[i] * np.sin(theta)).sum(), out[f"{b}.bearing_force_y"], rtol=1e-12, atol=1e-12), b
        assert (loads[i] > 0).sum() == out[f"{b}.n_loaded_balls"] and loads[i].max() == out[f"{b}.max_ball_load"]


# -- the interface ---------------------------------------------------------------------------
def raw_attributes(fmu, variable):
    import zipfile
    from xml.etree import ElementTree as ET
    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    return next(e.attrib for e in root.find("ModelVariables") if e.get("name") == variable)


@pytest.mark.parametrize("version", ["fmi2", "fmi3"])
@pytest.mark.parametrize("name", FMUS)
def test_fmpy_validate_finds_no_problem(name, version, native):
    assert validate_fmu(str(native / version / f"{name}.fmu")) == []


@pytest.mark.parametrize("name", FMUS)
def test_the_native_interface_is_the_pythonfmu_interface(name, fmu_dir, native):
    python = fmpy.read_model_description(str(fmu_dir / f"{name}.fmu"))
    for version in ("fmi2", "fmi3"):
        md = fmpy.read_model_description(str(native / version / f"{name}.fmu"))
        assert md.coSimulation.needsExecutionTool is False or md.coSimulation.needsExecutionTool == "false"
        assert md.coSimulation.canHandleVariableCommunicationStepSize
        assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
        theirs = {v.name: v for v in md.modelVariables}
        for v in python.modelVariables:
            w = theirs[v.name]
            structural = version == "fmi3" and v.name.rpartition(".")[2] == "n_balls"     # the arrays' sizes
            causality = "structuralParameter" if structural else v.causality
            assert (w.causality, w.variability, w.unit, w.description) == \
                   (causality, v.variability, v.unit, v.description), v.name
            declared = (w.start, w.min, w.max)
            if w.type == "UInt64":      # fmpy reads no min/max of a UInt64: take them from the XML
                declared = tuple(raw_attributes(native / version / f"{name}.fmu", v.name).get(k)
                                 for k in ("start", "min", "max"))
            numbers = [[float(x) if x is not None else None for x in t] for t in (declared, (v.start, v.min, v.max))]
            assert numbers[0] == numbers[1], v.name
            if version == "fmi2":
                assert w.valueReference == v.valueReference and w.type == v.type
        assert [u.variable.name for u in md.outputs][:len(python.outputs)] == [u.variable.name for u in python.outputs]
    md3 = fmpy.read_model_description(str(native / "fmi3" / f"{name}.fmu"))
    prefixes = {"RotorBearing": [""], "TwoBearingRotor": [f"{b}." for b in two_bearing.BEARINGS]}.get(name, [])
    arrays = {v.name: v for v in md3.modelVariables if v.dimensions}
    angles = ["contact_angles"] if name == "RotorBearing" else []    # the three-dimensional contact's
    assert sorted(arrays) == sorted([f"{p}ball_loads" for p in prefixes] + angles)
    for prefix in prefixes:
        loads = arrays[f"{prefix}ball_loads"]
        assert loads.dimensions[0].variable.name == f"{prefix}n_balls" and loads.unit == "N"


def test_the_harness_runs_the_native_system_equal_to_the_pythonfmu_system(fmu_dir, monkeypatch):
    """The built-in system on either set of FMUs: a run-up with an unbalance, every column."""
    import harness
    monkeypatch.setenv("ROTORBEARING_DIST", str(fmu_dir))
    parameters = {"MotorLoad.ramp_time": 0.2, "MotorLoad.speed_start_rpm": 3000.0, "MotorLoad.speed_end_rpm": 6000.0,
                  "Unbalance.unbalance": 2e-6}
    python = harness.simulate(stop_time=0.2, parameters=parameters)
    native = harness.simulate(stop_time=0.2, parameters=parameters, native=True)
    assert python.dtype.names == native.dtype.names
    for name in python.dtype.names:
        scale = np.ptp(python[name]) or max(abs(python[name]).max(), 1.0)
        assert np.max(np.abs(python[name] - native[name])) <= TOLERANCE * scale, name
    assert np.ptp(python["MotorLoad.omega"]) > 100.0 and np.ptp(python["RotorBearing.x"]) > 1e-7


@pytest.mark.parametrize("name", UNBALANCED)
def test_variable_communication_steps_are_the_same_in_both_flavours(name, fmu_dir, native):
    steps = [1e-4, 2.5e-4, 0.7e-4, 1e-3, 3e-5] * 60
    starts, name = UNBALANCED[name], name.split(",")[0]

    def drive(path):
        s = Stepper(path, starts)
        try:
            rows = []
            for h in steps:
                s.step(h)
                rows.append(s.read())
            return rows
        finally:
            s.close()
    python, native_rows = drive(fmu_dir / f"{name}.fmu"), drive(native / "fmi2" / f"{name}.fmu")
    assert python == native_rows
    assert native_rows[-1]["rotor_angle"] == pytest.approx(5500 * rb.RPM * sum(steps), rel=1e-12)   # the clock held


def test_null_pointers_wrong_call_order_and_unknown_references_are_errors_not_crashes(native):
    """Called through the C API directly, as a careless host would."""
    import ctypes

    from fmpy.fmi2 import fmi2Error, fmi2OK
    s = Stepper(native / "fmi2" / "RotorBearing.fmu")
    lib, c = s.fmu.dll, s.fmu.component
    try:
        lib.fmi2DoStep.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
        lib.fmi2GetReal.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p]
        lib.fmi2SetReal.argtypes = lib.fmi2GetReal.argtypes
        lib.fmi2ExitInitializationMode.argtypes = [ctypes.c_void_p]
        lib.fmi2SetFMUstate.argtypes = [ctypes.c_void_p, ctypes.c_void_p]
        lib.fmi2DeSerializeFMUstate.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p]
        buf = (ctypes.c_double * 4)()
        vr = (ctypes.c_uint * 1)(0)
        assert lib.fmi2DoStep(None, 0.0, 1e-4, 1) == fmi2Error
        assert lib.fmi2GetReal(c, None, 1, buf) == fmi2Error
        assert lib.fmi2GetReal(c, vr, 1, None) == fmi2Error
        assert lib.fmi2SetReal(c, vr, 1, None) == fmi2Error
        assert lib.fmi2SetFMUstate(c, None) == fmi2Error
        assert lib.fmi2DeSerializeFMUstate(c, None, 0, None) == fmi2Error
        assert lib.fmi2ExitInitializationMode(c) == fmi2Error           # already initialized
        unknown = (ctypes.c_uint * 1)(987654)
        assert lib.fmi2GetReal(c, unknown, 1, buf) == fmi2Error
        assert lib.fmi2DoStep(c, 5.0, 1e-4, 1) == fmi2Error             # not where the FMU is
        assert lib.fmi2DoStep(c, 0.0, 1e-4, 1) == fmi2OK                 # and still usable
    finally:
        s.close()
    said = " ".join(s.messages)
    for text in ("value references are NULL", "value buffer is NULL", "values are NULL", "state is NULL",
                 "not in initialization mode", "987654 is not a variable", "currentCommunicationPoint = 5.0 s"):
        assert text in said, text
    # before initialization: a step is refused, not run
    md = fmpy.read_model_description(str(native / "fmi2" / "RotorBearing.fmu"))
    from fmpy.fmi2 import FMU2Slave
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=fmpy.extract(str(native / "fmi2" / "RotorBearing.fmu")),
                    modelIdentifier="RotorBearing", instanceName="early")
    fmu.instantiate()
    fmu.dll.fmi2DoStep.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
    assert fmu.dll.fmi2DoStep(fmu.component, 0.0, 1e-4, 1) == fmi2Error
    fmu.freeInstance()
    # a wrong GUID: no instance
    bad = FMU2Slave(guid="{not-this-one}", unzipDirectory=fmpy.extract(str(native / "fmi2" / "RotorBearing.fmu")),
                    modelIdentifier="RotorBearing", instanceName="wrong")
    with pytest.raises(Exception):
        bad.instantiate()


@pytest.mark.parametrize("name, prefix", [("RotorBearing", ""), ("TwoBearingRotor", "bearing_a."),
                                          ("TwoBearingRotor", "bearing_b.")])
def test_fmi3_structural_parameter_is_fixed_once_initializing(name, prefix, native):
    from fmpy.fmi1 import FMICallException
    s = Stepper(native / "fmi3" / f"{name}.fmu", {f"{prefix}n_balls": 9})
    try:
        assert s.get(f"{prefix}n_balls") == 9 and s.get(f"{prefix}ball_loads").shape == (9,)
        with pytest.raises(FMICallException):
            s.set(f"{prefix}n_balls", 10)
        assert any(f"{prefix}n_balls is a fixed parameter" in m for m in s.messages)
    finally:
        s.close()
