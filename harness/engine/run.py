"""``harness.simulate``: one co-simulation of a system, by the harness's master or libcosim."""
from __future__ import annotations

import tempfile

from harness.errors import UserError
from harness.engine.master import co_simulate
from harness.engine.ssp import read_system
from harness.engine.builtin_system import DEFAULT_MODEL, FRICTION_INPUT, system_of
from harness.engine.system import DEFAULT_STEP, DEFAULT_STOP_TIME, default_ssp

#: what runs the co-simulation: the harness's own master, or libcosim (C++, through libcosimpy)
ENGINES = ("harness", "libcosim")


def simulate(system=None, stop_time: float | None = None, step: float = DEFAULT_STEP,
             parameters: dict | None = None, outputs: list[str] | None = None, algorithm: str = "jacobi",
             out=None, progress: bool = False, timing: dict | None = None, native: bool = False,
             inputs: dict | None = None, friction_feedback: bool = True, engine: str = "harness",
             model: str | None = None):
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
    builtin = system_of(DEFAULT_MODEL if model is None else model)     # a bad model fails before any build
    path = default_ssp(native=native, name=builtin.name) if system is None else system
    with tempfile.TemporaryDirectory(prefix="harness-") as work:
        sys_ = read_system(path, workdir=work)
        if not friction_feedback:
            sys_.connections = [c for c in sys_.connections if (c.end_element, c.end_connector) != FRICTION_INPUT]
        stop = stop_time if stop_time is not None else (sys_.stop_time or DEFAULT_STOP_TIME)
        result = run(sys_, stop, step, parameters, outputs, algorithm, progress=progress, timing=timing,
                     inputs=inputs)
    if out is not None:
        write_results(result, out)
    return result
