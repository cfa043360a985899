"""What every command's parser shares: argparse types that refuse a bad value in words, the
one-line error of a sub-command, and the help of the options several commands have."""
from __future__ import annotations

import argparse
import math
import sys

NATIVE_HELP = "run the built-in system on the native (C) FMUs, dist/native/EVCompressor.ssp"
ENGINE_HELP = ("what runs the co-simulation: the harness's master, or libcosim (C++, through libcosimpy; "
               "it passes a feedthrough output on a step later) (default: harness)")


def integer(text: str) -> int:
    """An argparse type: a whole number (argparse puts the option's name before the message)."""
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: must be a whole number") from None


def number(text: str) -> float:
    """An argparse type: a finite number."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: must be a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: must be a finite number")
    return value


def one_line_error(command: str):
    """A sub-command parser's error: one line and exit status 2, no usage text."""
    def error(message):
        print(f"harness {command}: error: {message.removeprefix('argument ').replace(': ', ' ', 1)}",
              file=sys.stderr)
        raise SystemExit(2)
    return error
