"""accumulate_interval: a rotor FMU's interval outputs gathered over many communication steps, as a
container that steps it at an inner step asks for them (the system FMUs: tests/native/test_system_fmus.py).

The check is independent of the merge: at constant speed, 100 steps of 1e-4 s gathered give the
interval outputs of one step of 1e-2 s, which sums the same solver steps in one go (to rounding: the
sums are added in another order).  Both flavours agree bit for bit, and an FMU state taken inside an
interval continues it."""
import fmpy
import pytest
from fmpy.fmi2 import FMU2Slave


def flavour_path(fmu_dir, model, flavour):
    return fmu_dir / f"{model}.fmu" if flavour == "pythonfmu" else fmu_dir / "native" / flavour / f"{model}.fmu"

SETTLE, INNER, N = 0.02, 1e-4, 100     # s, s, inner steps gathered
STARTS = {"RotorBearing": {"radial_load": 8.0, "unbalance": 2e-6, "omega": 600.0, "solver_step": 1e-5},
          "TwoBearingRotor": {"static_unbalance": 2e-6, "omega": 600.0, "solver_step": 1e-5}}
#: the interval outputs of one bearing and where each model has them
INTERVAL = ("x_mean", "y_mean", "x_p2p", "y_p2p", "displacement_rms", "acceleration_rms", "max_ball_load_peak",
            "max_contact_pressure", "friction_torque", "power_loss", "film_thickness", "viscosity_ratio",
            "life_modification_factor", "minimum_load_ratio")
PREFIXES = {"RotorBearing": ("",), "TwoBearingRotor": ("bearing_a.", "bearing_b.")}
TOTALS = ("energy_loss", "l10_life", "l10m_life", "l10r_life")


class Run:
    """One FMU instance, stepped by hand."""

    def __init__(self, path, model):
        md = fmpy.read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=fmpy.extract(str(path)),
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=model)
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        for name, value in STARTS[model].items():
            self.fmu.setReal([self.vr[name]], [value])
        self.fmu.exitInitializationMode()
        self.t = 0.0
        self.names = [f"{p}{n}" for p in PREFIXES[model] for n in INTERVAL + TOTALS] + ["x", "friction_torque_step"]

    def step(self, h, accumulate=0):
        self.fmu.setInteger([self.vr["accumulate_interval"]], [accumulate])
        self.fmu.doStep(self.t, h)
        self.t += h

    def gathered(self, n=N):
        for k in range(n):
            self.step(INNER, 0 if k == 0 else 1)

    def values(self):
        return dict(zip(self.names, self.fmu.getReal([self.vr[n] for n in self.names])))

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def settled(path, model):
    run = Run(path, model)
    for _ in range(int(round(SETTLE / 1e-3))):
        run.step(1e-3)
    return run


@pytest.mark.parametrize("model", list(STARTS))
@pytest.mark.parametrize("flavour", ["pythonfmu", "fmi2"])
def test_gathered_steps_are_one_long_step(model, flavour, fmu_dir):
    path = flavour_path(fmu_dir, model, flavour)
    gathered, long = settled(path, model), settled(path, model)
    gathered.gathered()
    long.step(N * INNER)
    a, b = gathered.values(), long.values()
    for prefix in PREFIXES[model]:
        # the spreads' own scale: the peak-to-peak for the means, the value for the rest
        scale = {f"{prefix}x_mean": b[f"{prefix}x_p2p"], f"{prefix}y_mean": b[f"{prefix}y_p2p"]}
        for name in (f"{prefix}{n}" for n in INTERVAL + TOTALS):
            assert abs(a[name] - b[name]) <= 1e-12 * abs(scale.get(name, b[name])), (name, a[name], b[name])
    # and it is the interval's, not the last step's: the peak-to-peak over 1e-2 s is the larger
    last = settled(path, model)
    last.step(N * INNER - INNER)
    last.step(INNER)
    p2p = f"{PREFIXES[model][-1]}x_p2p"
    assert a[p2p] > 3.0 * last.values()[p2p]
    assert a["friction_torque_step"] == pytest.approx(last.values()["friction_torque_step"], rel=1e-12)
    for run in (gathered, long, last):
        run.close()


@pytest.mark.parametrize("model", list(STARTS))
def test_both_flavours_gather_bit_for_bit(model, fmu_dir):
    values = []
    for flavour in ("pythonfmu", "fmi2"):
        run = settled(flavour_path(fmu_dir, model, flavour), model)
        run.gathered(37)
        run.step(INNER, 0)
        run.gathered(63)
        values.append(run.values())
        run.close()
    assert values[0] == values[1]


@pytest.mark.parametrize("flavour", ["pythonfmu", "fmi2"])
def test_a_state_taken_inside_an_interval_continues_it(flavour, fmu_dir):
    run = settled(flavour_path(fmu_dir, "RotorBearing", flavour), "RotorBearing")
    run.gathered(50)
    state = run.fmu.getFMUstate()
    for _ in range(50):
        run.step(INNER, 1)
    straight = run.values()
    run.fmu.setFMUstate(state)
    run.t -= 50 * INNER
    for _ in range(50):
        run.step(INNER, 1)
    assert run.values() == straight
    run.fmu.freeFMUstate(state)
    run.close()
