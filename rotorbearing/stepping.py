"""What every steppable rotor model shares: a communication step split once into whole solver
steps and a shortened last one (checked against max_solver_steps_per_step), and the steps the
kernel took counted, a fault raised as DivergenceError with the model's own message."""
from __future__ import annotations

import math

from .kernel import OK
from .parameters import ParameterError
from .split import checked_split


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
