"""A duration as whole fixed steps plus a last shortened one."""
import math


def split_duration(duration: float, solver_step: float) -> tuple[int, float]:
    """(full RK4 steps, length of a last shortened step) covering ``duration``.

    A duration within 1e-9 of a whole number of steps counts as whole, so a
    communication step of 1e-4 s with solver steps of 1e-5 s makes exactly 10.
    """
    n = round(duration / solver_step)
    if n >= 1 and math.isclose(n * solver_step, duration, rel_tol=1e-9, abs_tol=0.0):
        return n, 0.0
    n = int(math.floor(duration / solver_step))
    rest = duration - n * solver_step
    if rest <= 1e-9 * solver_step:
        return n, 0.0
    return n, rest
