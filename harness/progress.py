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
        tty = getattr(self.stream, "isatty", lambda: False)()
        # a terminal gets a redrawn line; a log file a line per quarter
        if tty and now - self._last < 0.25 and done < self.total:
            return
        if not tty:
            quarter = int(4 * done / self.total)
            if quarter == getattr(self, "_quarter", 0):
                return
            self._quarter = quarter
        self._last = now
        fraction = done / self.total
        bar = "#" * int(30 * fraction)
        elapsed = now - self._start
        eta = elapsed / fraction - elapsed if fraction > 0 else 0.0
        where = f" t = {t:.4g} s" if t is not None else ""
        line = f"{self.label} [{bar:<30}] {100 * fraction:5.1f}%{where}  {elapsed:5.1f} s, {eta:5.1f} s left "
        self.stream.write(f"\r{line}" if tty else f"{line}\n")
        self.stream.flush()
        self._shown = True

    def close(self):
        if self.enabled and self._shown and getattr(self.stream, "isatty", lambda: False)():
            self.stream.write("\n")
            self.stream.flush()
