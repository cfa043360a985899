"""A study's independent pieces of work, run on the machine's cores.

A ``StudyGraph`` holds named calls; an argument may be ``graph.result_of(name)``,
the result of an earlier call.  ``run`` computes them all on a local Dask
cluster (the sweep's), the calls in the order they were added as the
cluster allows, or in this process when one process is all there is to use
(a cluster's start costs about a second).  Results are returned by name; a
call that raises stops the study with its error.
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
        return self._run_on_cluster(n, started)

    def _run_here(self, started: float) -> dict:
        done = {}
        for name, (label, function, args) in self.calls.items():
            self._say(f"{label} ...")
            done[name] = function(*(done[a.name] if isinstance(a, _Result) else a for a in args))
        self._say(f"done in {time.perf_counter() - started:.1f} s")
        return done

    def _run_on_cluster(self, n: int, started: float) -> dict:
        from dask.distributed import as_completed

        from .sweep import _Cluster
        self._say(f"{len(self.calls)} pieces of work on {n} processes ...")
        with _Cluster(n, None) as client:
            futures, names = {}, {}
            for index, (name, (label, function, args)) in enumerate(self.calls.items()):
                resolved = [futures[a.name] if isinstance(a, _Result) else a for a in args]
                futures[name] = client.submit(function, *resolved, pure=False, key=f"{function.__name__}-{index}")
                names[futures[name].key] = name
            done = {}
            for future in as_completed(list(futures.values())):
                name = names[future.key]
                done[name] = future.result()          # a call's error is raised here
                self._say(f"{self.calls[name][0]}: done ({time.perf_counter() - started:.1f} s)")
        return done
