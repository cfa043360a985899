"""``python -m harness bench``: speed against a baseline measured in the same
run, as medians of repeats (the machines are shared and noisy)."""
from __future__ import annotations

import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def _median_time(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def bench_kernel(quick: bool) -> dict:
    import rotorbearing as rb
    p = rb.RotorBearingParameters()           # 11 balls, 5500 rpm
    span = 0.5 if quick else 2.0
    rb.simulate(p, stop_time=0.01)             # compile or load the cache outside the timing
    t = _median_time(lambda: rb.simulate(p, stop_time=span, output_interval=1e-4), 3 if quick else 7)
    return {"kernel_steps_per_s": span / p.solver_step / t, "kernel_span_s": span}


def bench_two_bearing(quick: bool, steps_per_s: float) -> dict:
    """The rotor on two bearings (11 balls each, the default case) against RotorBearing's kernel
    (``steps_per_s``, measured in the same run): one RK4 step evaluates both bearings at every stage."""
    from rotorbearing.two_bearing import model as two_bearing_model
    p = two_bearing_model.TwoBearingRotorParameters()
    span = 0.5 if quick else 2.0
    two_bearing_model.simulate(p, stop_time=0.01)     # compile or load the cache outside the timing
    t = _median_time(lambda: two_bearing_model.simulate(p, stop_time=span, output_interval=1e-4), 3 if quick else 7)
    rate = span / p.solver_step / t
    return {"two_bearing_kernel_steps_per_s": rate, "two_bearing_kernel_ratio_to_rotorbearing": rate / steps_per_s}


def bench_interval_statistics(quick: bool) -> dict:
    """What collecting the interval statistics costs the kernel: the same
    advance with and without them, interleaved, medians."""
    import rotorbearing as rb
    from rotorbearing.bearing import contact
    p = rb.RotorBearingParameters()
    model = rb.RotorBearingModel(p)
    inputs = rb.Inputs(omega=p.omega)
    span = 0.1 if quick else 0.5
    model.advance(1e-3, inputs, collect=True)          # compile outside the timing
    model.advance(1e-3, inputs)
    with_stats, without = [], []
    for _ in range(5 if quick else 9):
        start = time.perf_counter()
        model.advance(span, inputs, collect=True)
        with_stats.append(time.perf_counter() - start)
        start = time.perf_counter()
        model.advance(span, inputs)
        without.append(time.perf_counter() - start)
    assert model.stats[contact.ST_WEIGHT] > 0
    return {"interval_statistics_cost": statistics.median(with_stats) / statistics.median(without) - 1.0}


def bench_faults(quick: bool) -> dict:
    """What the defect and waviness terms cost the kernel: the same 9-ball advance with
    no fault (the defect-free path), with a fault array that acts but whose balls never
    reach the defect (the fault path's fixed cost), with an outer-race defect, an
    inner-race defect, a ball defect, and both wavinesses with a defect; interleaved,
    medians, against the defect-free run of the same round."""
    import rotorbearing as rb
    span = 0.1 if quick else 0.4
    cases = {"off": {}, "outer": {"defect_location": 1, "defect_width": 5e-4, "defect_depth": 2e-5},
             "inner": {"defect_location": 2, "defect_width": 5e-4, "defect_depth": 2e-5},
             "ball": {"defect_location": 3, "defect_width": 5e-4, "defect_depth": 2e-5},
             "all": {"defect_location": 2, "defect_width": 5e-4, "defect_depth": 2e-5, "outer_waviness_order": 10,
                     "outer_waviness_amplitude": 2e-8, "inner_waviness_order": 10,
                     "inner_waviness_amplitude": 1e-8}}
    models = {k: rb.RotorBearingModel(rb.RotorBearingParameters(n_balls=9, **c)) for k, c in cases.items()}
    inputs = rb.Inputs()
    for m in models.values():
        m.advance(1e-3, inputs)          # compile outside the timing
    times = {k: [] for k in cases}
    for _ in range(5 if quick else 9):
        for k, m in models.items():
            start = time.perf_counter()
            m.advance(span, inputs)
            times[k].append(time.perf_counter() - start)
    base = statistics.median(times["off"])
    return {"fault_kernel_steps_per_s_off": span / 1e-5 / base,
            **{f"fault_cost_{k}": statistics.median(v) / base - 1.0 for k, v in times.items() if k != "off"}}


def bench_kernel_3d(quick: bool) -> dict:
    """The contact in three dimensions (contact_model 1) against the paper's radial contact, the same
    11-ball advance, interleaved, medians: ``kernel_3d_ratio`` in the paper's case (3 balls loaded),
    ``kernel_3d_preloaded_ratio`` under a 50 N wave-spring preload against the radial contact with every
    ball loaded too (a negative clearance)."""
    import rotorbearing as rb
    from rotorbearing.one_bearing.model import RotorBearingInputs
    span = 0.1 if quick else 0.4
    cases = {"radial": {}, "3d": {"contact_model": 1}, "radial_all_loaded": {"radial_clearance": -1e-6},
             "3d_preloaded": {"contact_model": 1, "axial_preload": 50.0}}
    models = {k: rb.RotorBearingModel(rb.RotorBearingParameters(**c)) for k, c in cases.items()}
    inputs = RotorBearingInputs()
    for m in models.values():
        m.advance(1e-3, inputs)          # compile outside the timing
    times = {k: [] for k in cases}
    for _ in range(5 if quick else 9):
        for k, m in models.items():
            start = time.perf_counter()
            m.advance(span, inputs)
            times[k].append(time.perf_counter() - start)
    median = {k: statistics.median(v) for k, v in times.items()}
    return {"kernel_3d_steps_per_s": span / 1e-5 / median["3d"],
            "kernel_3d_ratio": median["radial"] / median["3d"],
            "kernel_3d_preloaded_ratio": median["radial_all_loaded"] / median["3d_preloaded"]}


def bench_fault_off_against_main(quick: bool) -> dict:
    """The defect-free path against its own arithmetic without the fault branch: the
    same advance, no fault, with an empty fault array, against the median of a second
    model's (the noise of the measurement itself: what 'nothing measurable' is held to)."""
    import rotorbearing as rb
    span = 0.1 if quick else 0.4
    a, b = rb.RotorBearingModel(rb.RotorBearingParameters()), rb.RotorBearingModel(rb.RotorBearingParameters())
    inputs = rb.Inputs()
    a.advance(1e-3, inputs)
    b.advance(1e-3, inputs)
    ta, tb = [], []
    for _ in range(5 if quick else 9):
        for m, t in ((a, ta), (b, tb)):
            start = time.perf_counter()
            m.advance(span, inputs)
            t.append(time.perf_counter() - start)
    return {"timing_noise_same_run": abs(statistics.median(ta) / statistics.median(tb) - 1.0)}


def _throughput(evaluate, todo, label: str, **kwargs) -> dict:
    """Tasks per second of ``evaluate`` over ``todo`` on 1 and 2 local Dask workers, each
    cluster warmed with a task per worker first; a failed task is an error.  ``results`` holds
    what the tasks returned on 1 worker."""
    from dask.distributed import wait

    from harness.methods.cluster import Cluster
    rates = {}
    for workers in (1, 2):
        with Cluster(workers, None) as client:
            wait(client.map(evaluate, todo[:workers], pure=False, **kwargs))      # warm the workers
            start = time.perf_counter()
            results = client.gather(client.map(evaluate, todo, pure=False, **kwargs))
            rates[workers] = len(todo) / (time.perf_counter() - start)
            failed = [r for r in results if r[2] is not None]     # (point, result, error)
            if failed:
                raise ArithmeticError(f"{label} failed: {failed[:2]}")
            if workers == 1:
                rates["results"] = results
    return {1: rates[1], 2: rates[2], "efficiency": rates[2] / (2 * rates[1]), "results": rates["results"]}


def timed_task(point, task=None, **kwargs):
    """``task(point, **kwargs, timing=...)``'s result, with the seconds of its parts after it (and
    its processor time, ``cpu``: what a loaded machine does not inflate as it does the wall time)."""
    timing = {}
    start = time.thread_time()
    result = task(point, timing=timing, **kwargs)
    timing["cpu"] = time.thread_time() - start
    return (*result, timing)


PARTS = ("kernel", "lyapunov", "analysis")


def shares(rates: dict, label: str) -> dict:
    """Where a point's time goes on 1 worker: each part's share of the wall time per point (the
    parts' mean inside the tasks), and the rest, Dask's (scheduling, transfers, the worker's own
    threads) as ``overhead``."""
    per_point = 1.0 / rates[1]
    spent = {part: statistics.fmean(r[-1].get(part, 0.0) for r in rates["results"]) for part in PARTS}
    out = {f"{label}_share_{part}": spent[part] / per_point for part in PARTS}
    out[f"{label}_share_overhead"] = 1.0 - sum(spent.values()) / per_point
    out[f"{label}_point_s_1"] = per_point
    out[f"{label}_point_cpu_s"] = statistics.median(r[-1]["cpu"] for r in rates["results"])
    return out


def bench_dataset(quick: bool) -> dict:
    """Samples per second of the dataset generator (0.5 s of signal after 0.3 s, 100 kHz)
    on 1 and 2 workers, the cluster started and warm."""
    from harness.studies.dataset import DatasetSettings, evaluate_sample, tasks
    from harness.methods.sweep_store import parse_vary
    settings = DatasetSettings()
    todo = tasks([parse_vary(f"speed_rpm=4000:7000:{2 if quick else 4}")], {"n_balls": 9},
                 ["none", "outer", "inner", "ball"], settings)
    rates = _throughput(evaluate_sample, todo, "dataset samples",
                        names=["speed_rpm", "n_balls", "fault", "sample"], settings=settings)
    return {"dataset_samples_per_s_1": rates[1], "dataset_samples_per_s_2": rates[2],
            "dataset_scaling_efficiency": rates["efficiency"], "dataset_samples": len(todo)}


def bench_drive_cycle(quick: bool) -> dict:
    """The built-in drive cycle at its 1e-2 s step (the quick run: its first 15 s)."""
    from harness.studies.drive_cycle import DEFAULT_PROFILE, run_drive_cycle
    profile = np.array(DEFAULT_PROFILE)
    if quick:
        profile = np.array([row for row in DEFAULT_PROFILE if row[0] <= 15.0] + [(15.0, 8000.0)])
    with tempfile.TemporaryDirectory() as out:
        summary = run_drive_cycle(out, profile=profile, progress=False, figure=False)
    return {"drive_cycle_rtf": summary["real_time_factor"], "drive_cycle_s": summary["duration_s"]}


def bench_scipy(quick: bool, steps_per_s: float) -> dict:
    import rotorbearing as rb
    from rotorbearing.reference.equations import solve
    p = rb.RotorBearingParameters()
    span = 0.02 if quick else 0.05
    t_eval = np.linspace(0.0, span, int(round(span / 1e-4)) + 1)
    start = time.perf_counter()
    y = solve(p, t_eval, method="LSODA", rtol=1e-8)
    scipy_time = time.perf_counter() - start
    kernel = rb.simulate(p, stop_time=span, output_interval=1e-4)
    agreement = float(np.max(np.abs(kernel["x"] - y[0])) / np.ptp(kernel["x"]))
    if agreement > 1e-3:
        raise ArithmeticError(f"the kernel and LSODA disagree by {agreement:.3g} of the peak-to-peak")
    kernel_time = span / p.solver_step / steps_per_s
    return {"scipy_ratio": scipy_time / kernel_time, "scipy_lsoda_s": scipy_time, "scipy_span_s": span,
            "scipy_agreement_rel_p2p": agreement}


def _fmu_loop(path, step, span, starts=None):
    import fmpy
    from fmpy.fmi2 import FMU2Slave
    md = fmpy.read_model_description(path)
    unzipped = fmpy.extract(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    integers = {v.name for v in md.modelVariables if v.type == "Integer"}
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName="bench")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    for name, value in (starts or {}).items():
        (fmu.setInteger if name in integers else fmu.setReal)([vr[name]], [value])
    fmu.exitInitializationMode()
    wanted = [vr["x"], vr["y"]]
    n = int(round(span / step))
    fmu.doStep(0.0, step)
    start = time.perf_counter()
    for k in range(1, n + 1):
        fmu.doStep(k * step, step)
        fmu.getReal(wanted)
    elapsed = time.perf_counter() - start
    fmu.terminate()
    fmu.freeInstance()
    return span / elapsed


def bench_fmu(path: str, quick: bool) -> dict:
    import fmpy
    out = {}
    for step, span in ((1e-5, 0.05), (1e-4, 0.5), (1e-3, 2.0)):
        span = span / 5 if quick else span
        out[f"fmu_rtf_dostep_{step:g}"] = statistics.median(_fmu_loop(path, step, span) for _ in range(3))

        def run():
            fmpy.simulate_fmu(path, stop_time=span, step_size=step, output_interval=step,
                              output=["x", "y"])
        out[f"fmu_rtf_simulate_fmu_{step:g}"] = span / _median_time(run, 3)
    return out


def bench_coupled(quick: bool, native: bool = False, step: float = 1e-4, span: float | None = None,
                  engine: str = "harness") -> dict:
    """The built-in system through ``harness.simulate``, the median of 3 runs after a warm one (the
    compiled loop loaded, the FMUs unpacked: what a process that runs more than once pays)."""
    import harness
    from harness.engine.compiled_loop import AVAILABLE, warm_up
    span = (0.5 if quick else 2.0) if span is None else span
    if AVAILABLE:
        warm_up()
    harness.simulate(stop_time=0.01, native=native, engine=engine)
    runs = []
    for _ in range(3):
        timing = {}
        start = time.perf_counter()
        harness.simulate(stop_time=span, step=step, timing=timing, native=native, engine=engine)
        runs.append((time.perf_counter() - start, timing))
    wall, timing = sorted(runs, key=lambda r: r[0])[1]
    in_fmus = sum(v for k, v in timing.items() if k != "loop")
    return {"coupled_rtf": span / timing["loop"], "coupled_rtf_with_setup": span / wall,
            "coupled_fmu_share": in_fmus / timing["loop"],
            "coupled_master_share": 1 - in_fmus / timing["loop"],
            "coupled_per_fmu_s_per_sim_s": {k: v / span for k, v in timing.items() if k != "loop"}}


def _paper_once(cache: str, *options) -> float:
    """Wall time of ``python -m harness paper`` in a fresh process, with the result cache ``cache``."""
    from harness.methods.result_cache import CACHE_ENV
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "harness", "paper", "--out", out, "--quiet", *options], check=True,
                       capture_output=True, env={**os.environ, CACHE_ENV: cache})
        return time.perf_counter() - start


def bench_paper(quick: bool) -> dict:
    """The main job as a user runs it: the first time (an empty result cache: cold), the
    second (warm), and the same work in one process without the cache (the serial
    baseline), interleaved, medians.  The FMUs are built and numba's cache is filled
    before (their first-time costs are ``fmu_start_cold_s`` and the build's)."""
    serial, cold, warm = [], [], []
    for _ in range(1 if quick else 3):
        with tempfile.TemporaryDirectory() as cache:
            serial.append(_paper_once("off", "--workers", "1"))
            cold.append(_paper_once(cache))
            warm.append(_paper_once(cache))
    median = statistics.median
    return {"paper_study_s": median(cold), "paper_study_warm_s": median(warm),
            "paper_study_serial_s": median(serial), "paper_study_speedup": median(serial) / median(cold)}


def bench_sweep(quick: bool) -> dict:
    from harness.methods.sweep_store import grid, parse_vary
    from harness.studies.sweep import SweepSettings, evaluate_point
    settings = SweepSettings(transient=0.5, window=0.5, revolutions=40, lyapunov=True, lyapunov_time=0.5)
    points = grid([parse_vary(f"speed_rpm=3000:12000:{8 if quick else 24}")], {"n_balls": 10})
    rates = _throughput(timed_task, points, "sweep points", task=evaluate_point, settings=settings)
    return {"sweep_points_per_s_1": rates[1], "sweep_points_per_s_2": rates[2],
            "sweep_scaling_efficiency": rates["efficiency"], "sweep_points": len(points), **shares(rates, "sweep")}


_START = """
import time, fmpy, sys
from fmpy.fmi2 import FMU2Slave
path = sys.argv[1]
md = fmpy.read_model_description(path); d = fmpy.extract(path)
f = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier='RotorBearing', instanceName='s')
t = time.perf_counter()
f.instantiate(); f.setupExperiment(startTime=0.0); f.enterInitializationMode(); f.exitInitializationMode()
f.doStep(0.0, 1e-4)
print(time.perf_counter() - t)
f.terminate(); f.freeInstance()
"""


def bench_start(path: str) -> dict:
    """The first start in a fresh process: on a new machine with the build's CPU (the FMU's own
    compiled kernels), again (the kernels cached beside the core), and on a CPU the FMU carries
    no kernels for (numba's cache pointed at an empty folder: it compiles them)."""
    def once(cache, numba_cache=None):
        env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
        env["ROTORBEARING_CACHE_DIR"] = cache
        if numba_cache is not None:
            env["NUMBA_CACHE_DIR"] = numba_cache
        run = subprocess.run([sys.executable, "-c", _START, path], capture_output=True, text=True, check=True, env=env)
        return float(run.stdout.strip().splitlines()[-1])
    cold, warm, compiled = [], [], []
    for _ in range(2):
        with tempfile.TemporaryDirectory() as cache, tempfile.TemporaryDirectory() as numba_cache:
            cold.append(once(cache))      # empty cache: the kernels come from the FMU
            warm.append(once(cache))      # the same cache: numba loads
            compiled.append(once(os.path.join(cache, "other"), numba_cache))
    return {"fmu_start_cold_s": statistics.median(cold), "fmu_start_warm_s": statistics.median(warm),
            "fmu_start_compile_s": statistics.median(compiled)}


def machine() -> dict:
    import numba
    cpu = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "python": platform.python_version(),
            "numpy": np.__version__, "numba": numba.__version__, "platform": platform.platform()}


def _native_kernel_rate(path: str, span: float) -> float:
    """RK4 steps per second of the C kernel: one doStep of ``span`` (its
    fixed costs are those of one call, against span/1e-5 kernel steps)."""
    import fmpy
    from fmpy.fmi2 import FMU2Slave
    md = fmpy.read_model_description(path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=fmpy.extract(path), modelIdentifier="RotorBearing",
                    instanceName="bench")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    start = time.perf_counter()
    fmu.doStep(0.0, span)
    elapsed = time.perf_counter() - start
    fmu.terminate()
    fmu.freeInstance()
    return span / 1e-5 / elapsed


def bench_native(path: str, quick: bool, numba_steps_per_s: float) -> dict:
    """The native FMUs, beside the pythonfmu figures of the same run."""
    span = 0.5 if quick else 2.0
    rate = statistics.median(_native_kernel_rate(path, span) for _ in range(3 if quick else 7))
    loop = statistics.median(_fmu_loop(path, 1e-4, span / 2) for _ in range(3))
    coupled = bench_coupled(quick, native=True)
    # a 10 s run at the drive cycle's step, set-up included, in the harness and in libcosim
    at_cycle_step = {engine: bench_coupled(quick, native=True, step=1e-2, span=10.0, engine=engine)
                     for engine in _engines()}
    in_libcosim = bench_coupled(quick, native=True, engine="libcosim") if "libcosim" in at_cycle_step else None

    def once():
        run = subprocess.run([sys.executable, "-c", _START, path], capture_output=True, text=True, check=True)
        return float(run.stdout.strip().splitlines()[-1])
    return {"native_kernel_steps_per_s": rate, "native_kernel_ratio_to_numba": rate / numba_steps_per_s,
            "native_fmu_rtf_dostep_0.0001": loop, "native_coupled_rtf": coupled["coupled_rtf"],
            "native_coupled_rtf_with_setup": coupled["coupled_rtf_with_setup"],
            "native_coupled_master_share": coupled["coupled_master_share"],
            "native_coupled_rtf_0.01": at_cycle_step["harness"]["coupled_rtf_with_setup"],
            **({"native_libcosim_rtf_with_setup": in_libcosim["coupled_rtf_with_setup"],
                "native_libcosim_rtf_0.01": at_cycle_step["libcosim"]["coupled_rtf_with_setup"]}
               if in_libcosim else {}),
            "native_fmu_start_s": statistics.median(once() for _ in range(3))}


def bench_container(path: Path, quick: bool, native_coupled_rtf: float) -> dict:
    """EVCompressor.fmu (the native system as one FMU, coupling step 1e-4 s) in fmpy's doStep loop,
    by communication step; at 1e-4 s against the harness on the same FMUs (measured in the same
    run), and at 1e-2 s against the native RotorBearing alone (its floor: the bearing's kernel),
    interleaved.  Skipped when the build made no system FMU (no C compiler)."""
    if not path.is_file():
        print(f"bench: {path} does not exist: evcompressor_fmu_rtf skipped", file=sys.stderr)
        return {}
    span = 0.5 if quick else 2.0
    rtf = {f"{step:g}": statistics.median(_fmu_loop(str(path), step, span) for _ in range(3))
           for step in (1e-4, 1e-3, 1e-2)}
    bearing = str(path.parent / "fmi2" / "RotorBearing.fmu")
    alone = statistics.median(_fmu_loop(str(path), 1e-2, span) / _fmu_loop(bearing, 1e-2, span) for _ in range(3))
    return {"evcompressor_fmu_rtf": rtf,
            "evcompressor_fmu_ratio_to_native_coupled": rtf["0.0001"] / native_coupled_rtf,
            "evcompressor_fmu_ratio_to_rotor_bearing_0.01": alone}


#: the quasi-static fidelity's run: a drive cycle's 0.1 s step, an unbalance turning with the rotor (every
#: step solves ROTOR_SAMPLES x CAGE_SAMPLES equilibria)
QUASI_STATIC = {"step": 0.1, "starts": {"fidelity": 1, "unbalance": 2e-6}}


def bench_quasi_static(path: Path, quick: bool) -> dict:
    """The native RotorBearing with fidelity 1 in fmpy's doStep loop at 0.1 s (simulated s per wall s), and
    against the same FMU's ball dynamics at the same step (measured in the same run, interleaved)."""
    if not path.is_file():
        print(f"bench: {path} does not exist: quasi_static_rtf skipped", file=sys.stderr)
        return {}
    step, starts = QUASI_STATIC["step"], QUASI_STATIC["starts"]
    span = 50.0 if quick else 200.0
    fast, ratios = [], []
    for _ in range(3 if quick else 5):
        rtf = _fmu_loop(str(path), step, span, starts)
        dynamic = _fmu_loop(str(path), step, 0.5 if quick else 2.0, {"unbalance": starts["unbalance"]})
        fast.append(rtf)
        ratios.append(rtf / dynamic)
    return {"quasi_static_rtf": statistics.median(fast), "quasi_static_speedup_0.1": statistics.median(ratios)}


def _engines() -> list[str]:
    """The engines that can run here (libcosim needs libcosimpy)."""
    import importlib.util
    return ["harness"] + (["libcosim"] if importlib.util.find_spec("libcosimpy") else [])


#: the plain C timing host (tests/c_host/dostep_host.c) and what it runs: 10 s simulated a step size, 5 repeats
DOSTEP_HOST = Path(__file__).resolve().parent.parent / "tests" / "c_host" / "dostep_host.c"
DOSTEP_SPAN, DOSTEP_REPEATS, DOSTEP_STEPS = 10.0, 5, (1e-4, 1e-2)


def bench_native_dostep(path: str) -> dict:
    """The native FMI 2.0 RotorBearing in a plain C host, doStep alone (no reads, no Python):
    simulated s per wall s at 1e-4 s and at 1e-2 s, where the 1000 kernel steps a call take
    nearly all the time.  Their ratio is how near a short step comes to the kernel's limit;
    best of 5 interleaved runs (and medians).  The host is compiled here with gcc: without
    gcc there is no figure."""
    import fmpy
    gcc = shutil.which("gcc")
    if gcc is None:
        print("bench: no gcc, native_dostep_ratio_1e-4_to_1e-2 skipped", file=sys.stderr)
        return {}
    md = fmpy.read_model_description(path)
    with tempfile.TemporaryDirectory() as folder:
        exe = Path(folder) / "dostep_host"
        headers = Path(fmpy.__file__).parent / "c-code"
        subprocess.run([gcc, "-std=c99", "-O2", f"-I{headers}", "-o", str(exe), str(DOSTEP_HOST), "-ldl"],
                       check=True, capture_output=True, text=True)
        unzipped = fmpy.extract(path, unzipdir=str(Path(folder) / "fmu"))
        run = subprocess.run([str(exe), unzipped, md.coSimulation.modelIdentifier, md.guid, repr(DOSTEP_SPAN),
                              str(DOSTEP_REPEATS), *map(repr, DOSTEP_STEPS)], check=True, capture_output=True,
                             text=True)
    rtf = {}
    for line in run.stdout.split("\n"):
        if line.strip():
            step, best, median = (float(v) for v in line.split())
            rtf[step] = (best, median)
    short, long = (rtf[step] for step in DOSTEP_STEPS)
    return {"native_dostep_ratio_1e-4_to_1e-2": short[0] / long[0],
            "native_dostep_ratio_median_1e-4_to_1e-2": short[1] / long[1],
            "native_dostep_rtf_1e-4": short[0], "native_dostep_rtf_1e-2": long[0]}


def run_bench(json_path=None, quick: bool = False, progress: bool = True) -> dict:
    from harness.engine.system import default_ssp, dist_dir
    default_ssp()                     # the FMUs must exist
    default_ssp(native=True)
    fmu = str(dist_dir() / "RotorBearing.fmu")
    native_fmu = str(dist_dir() / "native" / "fmi2" / "RotorBearing.fmu")
    figures = {"quick": quick, "machine": machine()}
    steps = [("kernel", lambda: bench_kernel(quick)),
             ("two-bearing kernel", lambda: bench_two_bearing(quick, figures["kernel_steps_per_s"])),
             ("interval statistics", lambda: bench_interval_statistics(quick)),
             ("scipy", lambda: bench_scipy(quick, figures["kernel_steps_per_s"])),
             ("fmu", lambda: bench_fmu(fmu, quick)), ("coupled", lambda: bench_coupled(quick)),
             ("paper", lambda: bench_paper(quick)), ("sweep", lambda: bench_sweep(quick)),
             ("start", lambda: bench_start(fmu)),
             ("native", lambda: bench_native(native_fmu, quick, figures["kernel_steps_per_s"])),
             ("container", lambda: bench_container(dist_dir() / "native" / "EVCompressor.fmu", quick,
                                                   figures["native_coupled_rtf"])),
             ("native doStep in a C host", lambda: bench_native_dostep(native_fmu)),
             ("quasi-static fidelity", lambda: bench_quasi_static(Path(native_fmu), quick)),
             ("drive cycle", lambda: bench_drive_cycle(quick)),
             ("faults", lambda: bench_faults(quick)), ("3D contact", lambda: bench_kernel_3d(quick)),
             ("timing noise", lambda: bench_fault_off_against_main(quick)),
             ("dataset", lambda: bench_dataset(quick))]
    steps.append(("robustness", lambda: bench_robustness(quick)))
    for name, step in steps:
        if progress:
            print(f"bench: {name} ...", file=sys.stderr, flush=True)
        figures.update(step())
    if json_path is not None:
        from harness.files import atomic_write
        atomic_write(Path(json_path), lambda f: f.write(json.dumps(figures, indent=2).encode()))
    return figures


# -- the robustness study's throughput ------------------------------------------------------
def bench_robustness(quick: bool) -> dict:
    """Runs per second of the robustness study (one case at one input set: the paper's 3 s run,
    its analysis and Lyapunov exponent) on 1 and 2 workers, the points of its default design."""
    from harness.studies.robustness import CASES, DEFAULT_SEED, RobustnessSettings, default_inputs, design, design_point, evaluate_case
    inputs = default_inputs()
    rows = design(inputs, 2 if quick else 8, DEFAULT_SEED)
    points = [design_point(k, n, inputs, row) for k, row in enumerate(rows) for n in CASES]
    rates = _throughput(timed_task, points, "robustness points", task=evaluate_case,
                        settings=RobustnessSettings())
    return {"robustness_points_per_s_1": rates[1], "robustness_points_per_s_2": rates[2],
            "robustness_scaling_efficiency": rates["efficiency"], "robustness_points": len(points),
            **shares(rates, "robustness")}
