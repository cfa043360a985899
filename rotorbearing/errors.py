"""ParameterError, and the range checks every parameter set of the core uses: a refusal names the
parameter, its value and what is allowed."""
from __future__ import annotations

import math
import numbers

#: Largest value of an Integer parameter: an FMI 2.0 Integer is 32 bits
INT32_MAX = 2**31 - 1


class ParameterError(ValueError):
    """A parameter value outside its allowed range (the message names both)."""


def _describe_range(lo, lo_inc, hi, hi_inc) -> str:
    return f"a finite number in {'[' if lo_inc else '('}{lo:g}, {hi:g}{']' if hi_inc else ')'}"


def check_real(name: str, value, lo, lo_inc, hi, hi_inc, unit: str) -> float:
    """Return ``value`` as float, or raise ParameterError naming it."""
    if type(value) is not float and (isinstance(value, bool) or not isinstance(value, numbers.Real)):
        raise ParameterError(f"{name} = {value!r} is not allowed: must be "
                             f"{_describe_range(lo, lo_inc, hi, hi_inc)} [{unit}]")
    value = float(value)
    ok = math.isfinite(value) and (value > lo or (lo_inc and value == lo)) \
        and (value < hi or (hi_inc and value == hi))
    if not ok:
        raise ParameterError(f"{name} = {value!r} is not allowed: must be "
                             f"{_describe_range(lo, lo_inc, hi, hi_inc)} [{unit}]")
    return value


def check_int(name: str, value, lo: int, hi: int) -> int:
    """Return ``value`` as int (an integral float is accepted), or raise ParameterError."""
    integral = isinstance(value, numbers.Integral) or (
        isinstance(value, numbers.Real) and math.isfinite(value) and float(value).is_integer())
    if isinstance(value, bool) or not integral or not lo <= value <= hi:
        raise ParameterError(f"{name} = {value!r} is not allowed: must be an integer in [{lo}, {hi}]")
    return int(value)


def check_fields(p, ranges: dict, integer_ranges: dict, unit_of) -> None:
    """Check each field of the frozen dataclass ``p`` named in ``ranges`` (real: (lower, inclusive,
    upper, inclusive)) and in ``integer_ranges`` ((lowest, highest)), in that order, storing it as a
    float or an int; ParameterError on the first fault."""
    for name, (lo, lo_inc, hi, hi_inc) in ranges.items():
        object.__setattr__(p, name, check_real(name, getattr(p, name), lo, lo_inc, hi, hi_inc, unit_of(name)))
    for name, (lo, hi) in integer_ranges.items():
        object.__setattr__(p, name, check_int(name, getattr(p, name), lo, hi))
