"""The co-simulation master: FMUs coupled at a fixed communication step.

Algorithms:
- ``jacobi``: every FMU steps from t_n on its inputs of t_n; then the
  values are propagated through the components in dependency order (so an
  output with direct feedthrough, like the Unbalance force, is current at
  t_n+1 when it is recorded and passed on);
- ``gauss-seidel``: the FMUs step one after another in dependency order,
  each on its upstream components' outputs at the *end* of the step.

The built-in system defaults to ``jacobi``: the RotorBearing FMU extends the
speed it receives at t_n with the motor's acceleration over the step, which
is exact for a ramp when the speed is the one at t_n; Gauss-Seidel hands it
the speed at t_n+1 and so shifts the rotor angle by alpha*H per step (the
docs/coupling-accuracy.md gives the figures).

Time is t_n = t0 + n*H (an integer count of steps, never a running sum); a
stop time that is not a whole number of steps ends with one shorter step.
"""
from __future__ import annotations

import math
import os
import time
from contextlib import ExitStack
from dataclasses import dataclass

import numpy as np

from harness.errors import UserError
from harness.engine.fmu_instance import FMUInstance
from harness.progress import Progress
from harness.engine.ssp import System

ALGORITHMS = ("jacobi", "gauss-seidel")
#: how the step loop runs: compiled by numba (where it pays, see compiled_loop.worth) or in Python
LOOPS = ("compiled", "python")


class DeferredInterrupt:
    """Ctrl-C during a run is taken between FMU calls, not inside one: Python
    would raise it in the FMU's own Python code, and pythonfmu would turn it
    into an FMU failure.  The master checks ``pending`` after each
    instantiation and each step."""

    def __enter__(self):
        import signal
        import threading
        self.pending = False
        self._previous = None
        if threading.current_thread() is threading.main_thread():
            self._previous = signal.signal(signal.SIGINT, self._note)
        return self

    def _note(self, signum, frame):
        self.pending = True

    def __exit__(self, *exc):
        import signal
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)


def dependency_order(system: System) -> list[str]:
    """Components sorted so that every connection runs from earlier to later
    (Kahn's algorithm).  A cycle (the bearing's friction fed back to the drive)
    is broken at the component with the fewest inputs still unknown: the one
    that lags the least data by a step; declaration order breaks ties."""
    names = system.names
    incoming = {n: [c.start_element for c in system.connections if c.end_element == n and c.start_element != n]
                for n in names}
    order = []
    while len(order) < len(names):
        left = [n for n in names if n not in order]
        unknown = {n: sum(1 for source in incoming[n] if source not in order) for n in left}
        order.append(min(left, key=lambda n: unknown[n]))
    return order


@dataclass
class _Plan:
    """What the master moves for one component, resolved once."""
    instance: FMUInstance
    inputs: dict          # kind -> (Batch of input variables, signal indices feeding them)
    outputs: dict         # kind -> Batch of the component's variables that are read each step
    feedthrough: bool     # some read output depends directly on inputs

    def __post_init__(self):
        # the non-empty moves, with index arrays, for the step loop
        self.input_moves = [(b, np.asarray(i, dtype=np.intp)) for b, i in self.inputs.values() if i]
        self.output_moves = [(b, np.asarray(i, dtype=np.intp)) for b, i in self.outputs.values() if i]


def parse_assignment(text: str):
    """'Component.variable=value' -> (component, variable, float)."""
    if "=" not in text:
        raise UserError(f"--set {text!r}: expected Component.variable=VALUE")
    key, value = text.split("=", 1)
    try:
        number = float(value)
    except ValueError:
        raise UserError(f"--set {key}={value!r}: the value is not a number") from None
    return key.strip(), number


def _split_name(key: str, system: System):
    component, dot, variable = key.partition(".")
    if not dot or not variable:
        raise UserError(f"{key!r} is not of the form Component.variable")
    system.component(component)
    return component, variable


def _check_value(key, value):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise UserError(f"{key} = {value!r} is not allowed: must be a finite number")


@dataclass(frozen=True)
class Grid:
    """The communication points t_n = t0 + n*step, n < n_rows; a stop time that is not a whole
    number of steps ends with one shorter step ``last`` (else ``last`` is 0)."""
    t0: float
    step: float
    stop_time: float
    n_full: int
    last: float
    n_rows: int

    @classmethod
    def of(cls, t0: float, stop_time: float, step: float) -> "Grid":
        for name, value in (("stop_time", stop_time), ("step", step)):
            _check_value(name, value)
        if not step > 0.0:
            raise UserError(f"step = {step!r} is not allowed: must be > 0 [s]")
        if not stop_time > t0:
            raise UserError(f"stop_time = {stop_time!r} is not allowed: must be after the start time {t0!r} [s]")
        n_full = int(math.floor((stop_time - t0) / step * (1 + 1e-12)))
        last = (stop_time - t0) - n_full * step
        last = 0.0 if last <= 1e-9 * step else last
        return cls(t0, step, stop_time, n_full, last, n_full + (1 if last else 0) + 1)

    def times(self) -> np.ndarray:
        times = self.t0 + np.arange(self.n_rows) * self.step
        if self.last:
            times[-1] = self.stop_time
        return times


@dataclass
class Run:
    """A run's request, checked against the FMUs' variables (what every engine needs)."""
    grid: Grid
    overrides: dict       # (component, variable) -> value
    recorded: list        # [(component, variable)]
    profiles: list        # [(component, variable, function of time)]

    def result(self, descriptions, table) -> np.ndarray:
        """The structured result array of the recorded ``table`` (one column per recorded variable)."""
        dtype = [("time", "f8")] + [(f"{c}.{v}", "f8" if descriptions[c].info(v).type == "Real" else "i8")
                                    for c, v in self.recorded]
        result = np.empty(self.grid.n_rows, dtype=dtype)
        result["time"] = self.grid.times()
        for j, (c, v) in enumerate(self.recorded):
            result[f"{c}.{v}"] = table[:, j]
        return result


def check_algorithm(algorithm: str) -> None:
    if algorithm not in ALGORITHMS:
        raise UserError(f"algorithm = {algorithm!r} is not allowed: must be one of {', '.join(ALGORITHMS)}")


def plan_run(system: System, descriptions: dict, grid: Grid, parameters, outputs, inputs) -> Run:
    """Check the overrides, the recorded columns and the profile inputs against the FMUs' variables."""
    overrides = {}
    for key, value in (parameters or {}).items():
        _check_value(key, value)
        overrides[_split_name(key, system)] = value
    for (comp, var) in overrides:
        info = descriptions[comp].info(var)
        if info.causality not in ("parameter", "input"):
            raise UserError(f"{comp}.{var} is an {info.causality}; only parameters and inputs can be set")
    return Run(grid, overrides, _recorded(outputs, system, descriptions),
               _profile_inputs(inputs, system, descriptions))


def co_simulate(system: System, stop_time: float, step: float, parameters: dict | None = None,
                outputs: list[str] | None = None, algorithm: str = "jacobi", start_time: float | None = None,
                progress: bool = False, timing: dict | None = None, inputs: dict | None = None,
                loop: str | None = None) -> np.ndarray:
    """Run ``system``; return a structured array: ``time``, then one column per
    recorded ``Component.variable``, one row per communication point.

    ``inputs`` maps unconnected ``"Component.variable"`` inputs to functions
    of time, evaluated at the start of each communication step (a profile).

    With a ``timing`` dict, the seconds of the step loop spent inside each
    FMU's calls are put there (``{component: s, "loop": s}``).

    ``loop`` is one of LOOPS (None: the faster for this run, see
    ``compiled_loop.worth``): both make the same FMI calls on the same
    values, and so the same results."""
    check_algorithm(algorithm)
    # imported here: it starts numba (0.3-1 s), which ``import harness`` and a run's refusals need not pay
    from harness.engine import compiled_loop
    grid = Grid.of(system.start_time if start_time is None else float(start_time), stop_time, step)
    if loop is None:
        loop = "compiled" if compiled_loop.worth(grid.n_rows - 1) else "python"
    if loop not in LOOPS:
        raise UserError(f"loop = {loop!r} is not allowed: must be one of {', '.join(LOOPS)}")
    if loop == "compiled" and not compiled_loop.AVAILABLE:
        raise UserError("loop = 'compiled' is not available: numba is off (ROTORBEARING_DISABLE_JIT) "
                        "or the platform is not 64-bit")
    for key, value in (parameters or {}).items():      # before the FMUs load; plan_run checks the rest
        _check_value(key, value)
        _split_name(key, system)

    order = dependency_order(system)
    quiet_before = os.environ.get("ROTORBEARING_FMU_QUIET")
    os.environ["ROTORBEARING_FMU_QUIET"] = "1"   # messages reach the user through the master
    try:
        with DeferredInterrupt() as interrupt, ExitStack() as stack:
            instances = {}
            for comp in system.components:
                instances[comp.name] = stack.enter_context(FMUInstance(comp.fmu_path, comp.name))
                if interrupt.pending:
                    raise KeyboardInterrupt
            run = plan_run(system, instances, grid, parameters, outputs, inputs)
            plans, signals = _plan(system, instances, run.recorded, order)
            # an Integer input's profile value is truncated to an integer
            external = [(instances[comp].batch([var], instances[comp].info(var).type), function)
                        for comp, var, function in run.profiles]
            for inst in instances.values():
                inst.timed = timing is not None
            return _run(system, instances, plans, signals, run, order, algorithm, progress, timing, interrupt,
                        external, loop)
    finally:
        if quiet_before is None:
            os.environ.pop("ROTORBEARING_FMU_QUIET", None)
        else:
            os.environ["ROTORBEARING_FMU_QUIET"] = quiet_before


def _profile_inputs(inputs, system, descriptions):
    """[(component, variable, function of time)] for the inputs given as profiles."""
    connected = {(c.end_element, c.end_connector) for c in system.connections}
    profiles = []
    for key, function in (inputs or {}).items():
        comp, var = _split_name(key, system)
        info = descriptions[comp].info(var)
        if info.causality != "input" or info.type not in ("Real", "Integer"):
            raise UserError(f"{key} is not a Real or Integer input: only inputs can follow a profile")
        if (comp, var) in connected:
            raise UserError(f"{key} is connected in the system: it cannot also follow a profile")
        profiles.append((comp, var, function))
    return profiles


def _apply_inputs(external, t):
    for batch, function in external:
        batch.values[0] = function(t)
        batch.write_buffer()


def _recorded(outputs, system, descriptions):
    if outputs is None:
        return [(c.name, v.name) for c in system.components
                for v in descriptions[c.name].variables.values()
                if v.causality == "output" and v.type in ("Real", "Integer")]
    recorded = []
    for key in outputs:
        comp, var = _split_name(key, system)
        info = descriptions[comp].info(var)
        if info.type not in ("Real", "Integer"):
            raise UserError(f"{key} is of type {info.type}; only Real and Integer can be recorded")
        recorded.append((comp, var))
    return recorded


def _plan(system, instances, recorded, order):
    """Resolve every connection and recorded column to batches and indices."""
    sources = []                       # (component, variable): the signal vector's layout
    for con in system.connections:
        start = instances[con.start_element].info(con.start_connector)
        end = instances[con.end_element].info(con.end_connector)
        if start.causality != "output":
            raise UserError(f"connection {con}: {con.start_element}.{con.start_connector} is not an output")
        if end.causality != "input":
            raise UserError(f"connection {con}: {con.end_element}.{con.end_connector} is not an input")
        if start.type != end.type:
            raise UserError(f"connection {con}: {start.type} -> {end.type}")
        if (con.start_element, con.start_connector) not in sources:
            sources.append((con.start_element, con.start_connector))
    wanted = list(dict.fromkeys(sources + recorded))
    signals = {key: i for i, key in enumerate(wanted)}
    plans = {}
    for name in order:
        inst = instances[name]
        outputs, inputs = {}, {}
        for kind in ("Real", "Integer"):
            mine = [var for (comp, var) in wanted if comp == name and inst.info(var).type == kind]
            outputs[kind] = (inst.batch(mine, kind), [signals[(name, v)] for v in mine])
            cons = [c for c in system.connections if c.end_element == name
                    and inst.info(c.end_connector).type == kind]
            inputs[kind] = (inst.batch([c.end_connector for c in cons], kind),
                            [signals[(c.start_element, c.start_connector)] for c in cons])
        feedthrough = any(inst.info(v).feedthrough for (comp, v) in wanted if comp == name)
        plans[name] = _Plan(inst, inputs, outputs, feedthrough)
    return plans, len(wanted)


def _set_inputs(plan, values):
    for batch, index in plan.input_moves:
        if batch.kind == "Real":
            np.take(values, index, out=batch.values, mode="clip")   # no temporaries on the per-step path
        else:
            batch.values[:] = values[index]
        batch.write_buffer()


def _read_outputs(plan, values):
    for batch, index in plan.output_moves:
        values.put(index, batch.read())


def _run(system, instances, plans, n_signals, run, order, algorithm, progress, timing, interrupt, external, loop):
    grid, recorded = run.grid, run.recorded
    signal_of = {}
    for plan in plans.values():
        for batch, index in plan.outputs.values():
            for info, i in zip(batch.infos, index):
                signal_of[(plan.instance.name, info.name)] = i
    columns = np.asarray([signal_of[key] for key in recorded], dtype=np.intp)
    values = np.zeros(n_signals)
    table = np.empty((grid.n_rows, len(columns)))

    # initialization: parameters (the SSD's, then the overrides), then each
    # component leaves initialization mode in dependency order on its inputs
    for comp in system.components:
        instances[comp.name].setup(grid.t0, grid.stop_time)
        for var, value in comp.parameters.items():
            instances[comp.name].set_value(var, value)
    for (comp, var), value in run.overrides.items():
        instances[comp].set_value(var, value)
    _apply_inputs(external, grid.t0)
    for name in order:
        _set_inputs(plans[name], values)
        plans[name].instance.exit_initialization()
        _read_outputs(plans[name], values)
    table[0] = values[columns]

    bar = Progress(grid.n_rows - 1, enabled=progress)
    for inst in instances.values():
        inst.call_time = 0.0
    loop_start = time.perf_counter()
    stateful = [plans[name] for name in order if not plans[name].feedthrough]
    steps = (grid.t0, grid.step, grid.n_full, grid.last, grid.n_rows)
    if loop == "compiled":
        from harness.engine import compiled_loop
        program = compiled_loop.Program(plans, order, stateful, algorithm, external)
        in_calls = compiled_loop.run(program, values, table, columns, *steps, bar, interrupt, external,
                                     timed=timing is not None)
    else:
        _loop(plans, order, stateful, values, table, columns, algorithm, *steps, bar, interrupt, external)
        in_calls = {inst.name: inst.call_time for inst in instances.values()}
    bar.close()
    if timing is not None:
        timing["loop"] = time.perf_counter() - loop_start
        timing.update({name: in_calls.get(inst.name, 0.0) for name, inst in instances.items()})
    return run.result(instances, table)


def _loop(plans, order, stateful, values, table, columns, algorithm, t0, step, n_full, last, n_rows, bar, interrupt,
          external=()):
    for n in range(n_rows - 1):
        if interrupt.pending:
            raise KeyboardInterrupt
        t = t0 + n * step
        h = step if n < n_full else last
        if external:
            _apply_inputs(external, t)
        if algorithm == "gauss-seidel":
            for name in order:
                plan = plans[name]
                _set_inputs(plan, values)
                plan.instance.do_step(t, h)
                _read_outputs(plan, values)
        else:
            for name in order:
                plans[name].instance.do_step(t, h)
            for plan in stateful:
                _read_outputs(plan, values)
            # propagate at t_n+1 in dependency order: the inputs of the next step, and
            # feedthrough outputs that are current when recorded
            for name in order:
                plan = plans[name]
                _set_inputs(plan, values)
                if plan.feedthrough:
                    _read_outputs(plan, values)
        np.take(values, columns, out=table[n + 1])
        bar.update(n + 1, t + h)
