"""A study's independent pieces of work, run on the machine's cores.

A ``StudyGraph`` holds named calls; an argument may be ``graph.result_of(name)``,
the result of an earlier call.  ``run`` computes them all on a pool of
worker processes, each call as soon as the results it takes are there, in
the order added; or in this process when one process is all there is to use.
Results are returned by name; a call that raises stops the study with its
error (what has not started is cancelled).

A plain process pool, not the sweeps' Dask cluster: for a dozen calls of a
few seconds the cluster's scheduler, nannies and workers' event loops cost
more than they give (the paper study took 36 and 47 s of CPU on it against 29 s on
the pool, two runs each on this machine).
"""
from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass


@dataclass(frozen=True)
class _Result:
    name: object


class StudyGraph:
    def __init__(self, progress: bool = True):
        self.calls = {}            # name -> (label, function, args), in the order added
        self.progress = progress

    def result_of(self, name) -> _Result:
        if name not in self.calls:
            raise KeyError(f"no call named {name!r} was added before")
        return _Result(name)

    def add(self, name, label: str, function, *args) -> None:
        """Call ``function(*args)`` (``label`` says what it does, on the progress display)."""
        if name in self.calls:
            raise KeyError(f"a call named {name!r} was already added")
        self.calls[name] = (label, function, args)

    def _say(self, text: str) -> None:
        if self.progress:
            print(text, file=sys.stderr, flush=True)

    def run(self, workers: int | None = None) -> dict:
        """{name: result}, on ``workers`` processes (default: one per core; 1: in this process)."""
        n = min(workers or os.cpu_count() or 1, len(self.calls))
        started = time.perf_counter()
        if n <= 1:
            return self._run_here(started)
        return self._run_on_pool(n, started)

    def _run_here(self, started: float) -> dict:
        done = {}
        for name, (label, function, args) in self.calls.items():
            self._say(f"{label} ...")
            done[name] = function(*(done[a.name] if isinstance(a, _Result) else a for a in args))
        self._say(f"done in {time.perf_counter() - started:.1f} s")
        return done

    def _run_on_pool(self, n: int, started: float) -> dict:
        import multiprocessing
        from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
        self._say(f"{len(self.calls)} pieces of work on {n} processes ...")
        done, running, waiting = {}, {}, dict(self.calls)

        def start_ready():      # in the order added, each once the results it takes are there
            for name, (label, function, args) in list(waiting.items()):
                if all(a.name in done for a in args if isinstance(a, _Result)):
                    del waiting[name]
                    resolved = [done[a.name] if isinstance(a, _Result) else a for a in args]
                    running[pool.submit(function, *resolved)] = name
        pool = ProcessPoolExecutor(n, mp_context=multiprocessing.get_context("spawn"))
        try:
            start_ready()
            while running:
                finished, _ = wait(running, return_when=FIRST_COMPLETED)
                for future in finished:
                    name = running.pop(future)
                    done[name] = future.result()          # a call's error is raised here
                    self._say(f"{self.calls[name][0]}: done ({time.perf_counter() - started:.1f} s)")
                start_ready()
        finally:
            pool.shutdown(wait=True, cancel_futures=True)
        return done
