"""``harness.simulate``: one co-simulation of a system, by the harness's master or libcosim."""
from __future__ import annotations

import dataclasses
import math
import tempfile

from harness.errors import UserError
from harness.engine.master import co_simulate
from harness.engine.ssp import read_system
from harness.engine.builtin_system import DEFAULT_MODEL, FRICTION_INPUT, system_of
from harness.engine.system import DEFAULT_STEP, DEFAULT_STOP_TIME, default_ssp

#: what runs the co-simulation: the harness's own master, or libcosim (C++, through libcosimpy)
ENGINES = ("harness", "libcosim")
#: the rotors' input that gathers steps into one interval, and the friction a drive takes over each step
ACCUMULATE, STEP_FRICTION = "accumulate_interval", "friction_torque_step"


def gather_intervals(system, step: float, output_interval: float, inputs: dict | None) -> tuple[dict, int]:
    """Make ``system`` give its rotors' interval outputs over ``output_interval`` [s], as a system FMU does
    for a host that steps it at that interval: every component with an accumulate_interval input gathers
    the steps of each interval (a profile on it: 0 on an interval's first step, 1 on the others), and a
    drive that takes its friction_torque takes friction_torque_step instead (each step's own, as
    friction_torque is when each step is its interval), so the dynamics stay the step's.  Returns the
    inputs with those profiles and the steps an interval holds."""
    every = steps_per_interval(step, output_interval)
    rotors = [c.name for c in system.components if _has_input(c, ACCUMULATE)]
    if not rotors:
        raise UserError(f"output_interval needs a component with an {ACCUMULATE} input (RotorBearing, "
                        f"TwoBearingRotor); this system has none")
    t0 = system.start_time
    profiles = dict(inputs or {})
    for name in rotors:
        profiles[f"{name}.{ACCUMULATE}"] = lambda t: 0 if round((t - t0) / step) % every == 0 else 1
    system.connections = [dataclasses.replace(c, start_connector=STEP_FRICTION)
                          if c.start_element in rotors and c.start_connector == "friction_torque" else c
                          for c in system.connections]
    return profiles, every


def steps_per_interval(step: float, output_interval: float) -> int:
    """The steps in an interval of ``output_interval`` [s], or a UserError when it is no whole number of them."""
    every = output_interval / step
    if not (math.isfinite(every) and every >= 1.0 - 1e-9 and abs(every - round(every)) <= 1e-9 * every):
        raise UserError(f"output_interval = {output_interval!r} is not allowed: must be a whole number of steps "
                        f"(step = {step!r} s) [s]")
    return int(round(every))


def _has_input(component, name: str) -> bool:
    """Whether the component's FMU declares the input ``name`` (its SSD may list only its connected ones)."""
    from harness.engine import fmu_cache     # the master reads the same description, parsed once
    md = fmu_cache.model_description(component.fmu_path, fmu_cache.digest(component.fmu_path))
    return any(v.name == name and v.causality == "input" for v in md.modelVariables)


def on_intervals(result, every: int):
    """The rows of ``result`` at each interval's end (and the run's last)."""
    rows = list(range(0, len(result), every))
    if rows[-1] != len(result) - 1:
        rows.append(len(result) - 1)
    return result[rows]


def simulate(system=None, stop_time: float | None = None, step: float = DEFAULT_STEP,
             parameters: dict | None = None, outputs: list[str] | None = None, algorithm: str = "jacobi",
             out=None, progress: bool = False, timing: dict | None = None, native: bool = False,
             inputs: dict | None = None, friction_feedback: bool = True, engine: str = "harness",
             model: str | None = None, output_interval: float | None = None):
    """Co-simulate ``system`` (an .ssp or .ssd path; None = the built-in
    EV-compressor system) and return the structured result array.

    ``model`` chooses the built-in system by its rotor model (one of
    ``builtin_system.BY_MODEL``): ``"rotor-bearing"`` (the default,
    EVCompressor: RotorBearing) or ``"two-bearing"`` (EVCompressor2B:
    TwoBearingRotor, the rigid rotor on two bearings).

    ``parameters`` maps ``"Component.variable"`` to a value; ``outputs`` lists
    the ``"Component.variable"`` columns to record (default: every output).
    ``native`` runs the built-in system on the native (C) FMUs; ``inputs``
    drives unconnected inputs by functions of time (see ``co_simulate``);
    ``friction_feedback=False`` leaves out the connection of the bearings'
    friction to the drive (``RotorBearing.friction_torque -> MotorLoad.bearing_torque``,
    or TwoBearingRotor's), so the drive holds its speed as in a model without friction.
    ``engine`` is one of ENGINES: ``"libcosim"`` runs the whole run in
    libcosim, which couples a feedthrough output a step later (see
    ``harness.engine.libcosim_engine``).
    ``output_interval`` (a whole number of steps) gives one row per interval, the rotors' interval
    outputs over it, as the system FMU stepped by a host at that interval shows them
    (``gather_intervals``).
    With ``out`` the result is also written to ``out/result.csv`` and
    ``out/result.npz``.
    """
    from harness.engine.results import write_results
    if engine not in ENGINES:
        raise UserError(f"engine = {engine!r} is not allowed: must be one of {', '.join(ENGINES)}")
    if engine == "libcosim":
        from harness.engine.libcosim_engine import co_simulate as run
    else:
        run = co_simulate
    if system is not None and native:
        raise UserError("give a system or native, not both (native selects the built-in system's native FMUs)")
    if system is not None and model is not None:
        raise UserError("give a system or model, not both (model selects a built-in system)")
    if output_interval is not None:
        if engine != "harness":
            raise UserError(f"output_interval is not allowed with engine = {engine!r}: the harness's master sets "
                            f"the rotors' {ACCUMULATE} each step")
        steps_per_interval(step, output_interval)      # refused before anything is built or run
    builtin = system_of(DEFAULT_MODEL if model is None else model)     # a bad model fails before any build
    path = default_ssp(native=native, name=builtin.name) if system is None else system
    with tempfile.TemporaryDirectory(prefix="harness-") as work:
        sys_ = read_system(path, workdir=work)
        if not friction_feedback:
            sys_.connections = [c for c in sys_.connections if (c.end_element, c.end_connector) != FRICTION_INPUT]
        stop = stop_time if stop_time is not None else (sys_.stop_time or DEFAULT_STOP_TIME)
        every = 1
        if output_interval is not None:
            inputs, every = gather_intervals(sys_, step, output_interval, inputs)
        result = run(sys_, stop, step, parameters, outputs, algorithm, progress=progress, timing=timing,
                     inputs=inputs)
        if every > 1:
            result = on_intervals(result, every)
    if out is not None:
        write_results(result, out)
    return result
