"""An accelerometer's signal of a constant-speed run, with its noise floor:
what the faults study diagnoses and the labelled dataset stores."""
from __future__ import annotations

import math

import numpy as np

from harness.errors import UserError


SAMPLE_RATE = 1e5       # Hz (the solver step 1e-5 s)
NOISE = 0.02            # m/s2 rms, the accelerometer's noise floor (the defect-free signal is 0.28 m/s2 rms)
DURATION = 1.3          # s recorded


def acceleration_signal(params, duration: float = DURATION, sample_rate: float = SAMPLE_RATE,
                        noise: float = NOISE, seed: int = 0):
    """(time, ax, ay) of a constant-speed run sampled at ``sample_rate`` (a whole fraction
    of the solver step's rate), white noise of ``noise`` rms from ``seed`` added."""
    import rotorbearing as rb
    interval = 1.0 / sample_rate
    steps = round(interval / params.solver_step)
    if steps < 1 or not math.isclose(steps * params.solver_step, interval, rel_tol=1e-9):
        raise UserError(f"sample_rate = {sample_rate!r} is not allowed: 1/sample_rate must be a whole multiple "
                        f"of solver_step = {params.solver_step!r} s")
    interval = steps * params.solver_step
    n = math.ceil(duration / interval - 1e-9)
    result = rb.simulate(params, stop_time=n * interval, output_interval=interval)
    rng = np.random.default_rng(seed)
    ax = result["ax"] + noise * rng.standard_normal(result.size)
    ay = result["ay"] + noise * rng.standard_normal(result.size)
    return result["time"], ax, ay
