"""The progress bar (with ETA) shown while grading, and the summary table printed after."""

from __future__ import annotations

import sys
import time
from collections import Counter, defaultdict
from collections.abc import Iterable
from typing import Any, TextIO

__all__ = ["Progress", "summary_table"]


class Progress:
    """``[#####-----] 50/100  12.3/s  ETA 4s`` on a terminal, a line per tenth elsewhere.

    Examples
    --------
    >>> import io
    >>> stream = io.StringIO()
    >>> bar = Progress(2, stream=stream)
    >>> bar.advance(); bar.advance(); bar.finish()
    >>> stream.getvalue().splitlines()[-1].startswith("[##############################] 2/2")
    True
    """

    def __init__(self, total: int, *, stream: TextIO | None = None, done: int = 0,
                 enabled: bool = True, width: int = 30) -> None:
        self.total, self.done, self.width = total, done, width
        self.stream = sys.stderr if stream is None else stream
        self.enabled = enabled and total > 0
        self._start = time.monotonic()
        self._first = done
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._last_step = -1
        self._last_draw = 0.0

    def line(self) -> str:
        """Return the bar as one line: count, rate and time left."""
        elapsed = max(time.monotonic() - self._start, 1e-9)
        rate = (self.done - self._first) / elapsed
        left = self.total - self.done
        eta = f"ETA {left / rate:.0f}s" if rate > 0 and left else (
            "done" if not left else "ETA ?")
        filled = int(self.width * self.done / self.total) if self.total else self.width
        bar = "#" * filled + "-" * (self.width - filled)
        return f"[{bar}] {self.done}/{self.total}  {rate:.1f}/s  {eta}"

    def advance(self, count: int = 1) -> None:
        """Count `count` more done and redraw (a terminal at most 10 times a second)."""
        self.done += count
        if not self.enabled:
            return
        if self._tty:
            now = time.monotonic()
            if now - self._last_draw > 0.1 or self.done == self.total:
                self._last_draw = now
                self.stream.write("\r" + self.line())
                self.stream.flush()
            return
        step = 10 * self.done // self.total
        if step != self._last_step:
            self._last_step = step
            self.stream.write(self.line() + "\n")
            self.stream.flush()

    def finish(self) -> None:
        """End the bar's line on a terminal."""
        if self.enabled and self._tty:
            self.stream.write("\r" + self.line() + "\n")
            self.stream.flush()


def summary_table(records: Iterable[dict[str, Any]]) -> str:
    """Per exercise: full marks, mean score and how many rows had each status."""
    from labkit.grading.autograde.grader import STATUSES

    counts: dict[str, Counter[str]] = defaultdict(Counter)
    points: dict[str, list[float]] = defaultdict(list)
    maxima: dict[str, float] = {}
    for record in records:
        for row in record["rows"]:
            exercise = row["exercise"] or "(invalid file)"
            counts[exercise][row["status"]] += 1
            points[exercise].append(float(row["points"]))
            maxima[exercise] = float(row["max_points"])
    shown = [s for s in STATUSES if any(c[s] for c in counts.values())]
    header = f"{'exercise':28s} {'max':>5s} {'mean':>6s} " + " ".join(f"{s:>8s}" for s in shown)
    lines = [header, "-" * len(header)]
    for exercise in sorted(counts, key=lambda e: (e == "(invalid file)", e)):
        mean = sum(points[exercise]) / len(points[exercise])
        lines.append(f"{exercise[:28]:28s} {maxima[exercise]:5.3g} {mean:6.3g} "
                     + " ".join(f"{counts[exercise][s]:8d}" for s in shown))
    return "\n".join(lines)
