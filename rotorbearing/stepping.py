"""What every steppable rotor model shares: a duration as whole fixed steps plus a last shortened
one (checked against max_solver_steps_per_step), the kernels' status codes, and the steps a kernel
took counted, a fault raised as DivergenceError with the model's own message."""
from __future__ import annotations

import math
import numbers

import numpy as np

from .errors import INT32_MAX, ParameterError

#: a kernel's ``advance`` status codes
OK = 0
NOT_FINITE = 1
BEYOND_LIMIT = 2
NO_EQUILIBRIUM = 3     # the quasi-static fidelity's Newton did not reach the bearing's equilibrium

#: Default of max_solver_steps_per_step: about 10 s of the native kernel's work (it does about
#: 9.5 million RK4 steps a second), so that a host's mistake (a communication step of 1e10 s, or
#: a solver_step far too small for it) is refused at once instead of hanging the host
MAX_SOLVER_STEPS_PER_STEP = 100_000_000
#: the values max_solver_steps_per_step may take (an FMI 2.0 Integer is 32 bits)
STEP_LIMIT_RANGE = (1, INT32_MAX)
#: the largest step count a restored state may hold: counts stay exact as doubles
MAX_STEP_COUNT = 2**53


def split_duration(duration: float, solver_step: float) -> tuple[int, float]:
    """(full RK4 steps, length of a last shortened step) covering ``duration``.

    A duration within 1e-9 of a whole number of steps counts as whole, so a
    communication step of 1e-4 s with solver steps of 1e-5 s makes exactly 10.
    A duration shorter than 1e-9 of a step makes none: (0, 0.0).
    """
    n = round(duration / solver_step)
    if n >= 1 and math.isclose(n * solver_step, duration, rel_tol=1e-9, abs_tol=0.0):
        return n, 0.0
    n = int(math.floor(duration / solver_step))
    rest = duration - n * solver_step
    if rest <= 1e-9 * solver_step:
        return n, 0.0
    return n, rest


def step_count_problem(duration: float, solver_step: float, max_steps: int, name: str = "duration") -> str | None:
    """Why ``duration`` [s] is too long to split into steps of ``solver_step``, or None.

    More than ``max_steps`` solver steps is refused: the limit keeps a step's
    work bounded and its step count a small integer (the native kernel's
    rb_split_duration casts it).  The native FMUs say the same words.
    """
    if duration / solver_step <= max_steps:
        return None
    return (f"{name} = {duration!r} s would take more than max_solver_steps_per_step = {max_steps} solver steps of "
            f"solver_step = {solver_step!r} s (take shorter steps, or raise max_solver_steps_per_step)")


def checked_split(duration: float, solver_step: float, max_steps: int) -> tuple[int, float]:
    """``split_duration``, after refusing (ParameterError) a duration of more than ``max_steps`` steps."""
    problem = step_count_problem(duration, solver_step, max_steps)
    if problem is not None:
        raise ParameterError(problem)
    return split_duration(duration, solver_step)


class DivergenceError(ArithmeticError):
    """The state left the physical range (or became non-finite) during a step.
    An ArithmeticError, so the FMU records it as a fault that sticks until reset."""


class SteppedModel:
    """A model with ``params`` (solver_step, max_solver_steps_per_step) and a kernel that reports
    (status, steps done); subclasses say why a run diverged (``divergence_message``)."""

    def __init__(self):
        self._splits = {}           # communication step -> (steps, last step), usually one entry
        self.solver_steps = 0       # whole RK4 steps done
        self.extra_time = 0.0       # s, sum of shortened last steps (usually 0)

    @property
    def time_since_start(self) -> float:
        return self.solver_steps * self.params.solver_step + self.extra_time

    def split(self, duration: float) -> tuple[int, float]:
        """(whole solver steps, a last shortened one) of ``duration``, checked."""
        split = self._splits.get(duration)
        if split is None:
            if not (duration > 0.0 and math.isfinite(duration)):
                raise ParameterError(f"duration = {duration!r} is not allowed: must be a finite number > 0 [s]")
            p = self.params
            split = self._splits[duration] = checked_split(duration, p.solver_step, p.max_solver_steps_per_step)
        return split

    def count(self, status: int, done: int, n_steps: int, h_last: float) -> None:
        """Count the steps the kernel took; DivergenceError if it stopped at a fault."""
        if status != OK:
            t_fail = self.time_since_start + min(done, n_steps) * self.params.solver_step
            self.solver_steps += min(done, n_steps)
            raise DivergenceError(self.divergence_message(status, t_fail))
        self.solver_steps += n_steps
        self.extra_time += h_last

    def divergence_message(self, status: int, t_fail: float) -> str:
        raise NotImplementedError

    def start_from(self, state0) -> None:
        """Continue from ``state0`` (as many finite numbers as the state has) instead of the start values."""
        state0 = np.asarray(state0, dtype=float)
        if state0.shape != self.state.shape or not np.all(np.isfinite(state0)):
            raise ParameterError(f"state0 must be {self.state.size} finite numbers, got {state0!r}")
        self.state[:] = state0


def record_counts(stop_time: float, output_interval: float, solver_step: float) -> tuple[int, int]:
    """(solver steps per record, records) of a recorded run, checked: whole multiples all the way."""
    steps_per_record, rest = split_duration(output_interval, solver_step)
    if rest != 0.0 or steps_per_record < 1:
        raise ParameterError(
            f"output_interval = {output_interval!r} is not allowed: must be a whole multiple of "
            f"solver_step = {solver_step!r} [s]")
    n_records = int(round(stop_time / output_interval))
    if n_records < 1 or not math.isclose(n_records * output_interval, stop_time, rel_tol=1e-9):
        raise ParameterError(
            f"stop_time = {stop_time!r} is not allowed: must be a positive whole multiple of "
            f"output_interval = {output_interval!r} [s]")
    return steps_per_record, n_records


# -- a saved run restored: its parts checked (ValueError names what is not valid) ---------------
def restored_step_count(value) -> int:
    """A restored state's count of solver steps, or ValueError."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or not 0 <= value <= MAX_STEP_COUNT:
        raise ValueError("the state's step count is not valid")
    return value


def restored_floats(data, n: int, message: str) -> list[float]:
    """``data`` if it is a list of ``n`` finite floats (as a saved run writes them), else
    ValueError(message)."""
    if not (isinstance(data, list) and len(data) == n and all(isinstance(v, float) and math.isfinite(v) for v in data)):
        raise ValueError(message)
    return data
