"""A one-line progress bar on stderr (no dependency), for long runs."""
import sys
import time


class Progress:
    def __init__(self, total: int, enabled: bool = True, label: str = "simulating", stream=None):
        self.total, self.label = max(total, 1), label
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self._start = time.perf_counter()
        self._last = 0.0
        self._shown = False

    def update(self, done: int, t: float | None = None):
        if not self.enabled:
            return
        now = time.perf_counter()
        if now - self._last < 0.25 and done < self.total:
            return
        self._last = now
        fraction = done / self.total
        bar = "#" * int(30 * fraction)
        elapsed = now - self._start
        eta = elapsed / fraction - elapsed if fraction > 0 else 0.0
        where = f" t = {t:.4g} s" if t is not None else ""
        self.stream.write(f"\r{self.label} [{bar:<30}] {100 * fraction:5.1f}%{where}  {elapsed:5.1f} s, "
                          f"{eta:5.1f} s left ")
        self.stream.flush()
        self._shown = True

    def close(self):
        if self.enabled and self._shown:
            self.stream.write("\n")
            self.stream.flush()
