"""What every benchmark shares: medians of repeated timings and one way to print them.

A benchmark prints rows ``figure | measured | baseline | target | ratio | verdict``;
``benchmarks/run.py`` collects the rows of every benchmark into one table.
"""

from __future__ import annotations

import platform
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass

__all__ = ["Row", "machine_line", "median_time", "paired_medians", "print_rows",
           "vtk_startup"]


def median_time(func: Callable[[], object], *, repeat: int = 7, warmup: int = 1) -> float:
    """Median wall time of `func` in seconds over `repeat` runs after `warmup` runs."""
    for _ in range(warmup):
        func()
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def paired_medians(funcs: list[Callable[[], object]], repeat: int, *, warmup: int = 0
                   ) -> list[float]:
    """Median wall times of `funcs`, timed turn about (a, b, a, b, …) so that a busy
    moment of the machine hurts each alike; `warmup` untimed rounds first."""
    for _ in range(warmup):
        for func in funcs:
            func()
    times: list[list[float]] = [[] for _ in funcs]
    for _ in range(repeat):
        for func, into in zip(funcs, times, strict=True):
            start = time.perf_counter()
            func()
            into.append(time.perf_counter() - start)
    return [statistics.median(t) for t in times]


def vtk_startup() -> float:
    """Seconds to import VTK and PyVista's plotting and draw a first 64² window: what a
    kernel pays once, before its first scene, reported as a row of its own."""
    start = time.perf_counter()
    from labkit.render.plotter import grab, make_plotter

    plotter = make_plotter((64, 64))
    grab(plotter)
    plotter.close()
    return time.perf_counter() - start


@dataclass
class Row:
    """One figure. `target` is a bound on `value` (``at_most`` or at least)."""

    figure: str
    value: float
    unit: str = "s"
    target: float | None = None
    at_most: bool = True
    baseline: float | None = None
    baseline_name: str = ""

    @property
    def ratio(self) -> float | None:
        if self.target is None or self.value == 0:
            return None
        return self.target / self.value if self.at_most else self.value / self.target

    @property
    def met(self) -> bool | None:
        if self.target is None:
            return None
        return self.value <= self.target if self.at_most else self.value >= self.target


def _fmt(value: float | None, unit: str) -> str:
    if value is None:
        return "—"
    if unit == "s":
        return f"{value * 1000:.1f} ms" if value < 1 else f"{value:.2f} s"
    return f"{value:.3g}{unit}"


def machine_line() -> str:
    """The machine and the renderer, for the top of a table."""
    import os

    line = f"{platform.node()} · {platform.processor() or platform.machine()} · " \
           f"{os.cpu_count()} cores · Python {platform.python_version()}"
    try:
        from labkit.render._backend import choose_backend

        line += f" · GL window {choose_backend().window_class}"
    except Exception as exc:  # the table still prints on a machine that cannot render
        line += f" · no renderer ({exc})"
    return line


def print_rows(rows: list[Row], *, title: str = "") -> None:
    """Print `rows` as a table; a missed target says MISSED, never hides."""
    if title:
        print(f"\n## {title}")
    import os

    print(f"load average {os.getloadavg()[0]:.1f} (1 min) on {os.cpu_count()} cores")
    header = f"{'figure':52s} {'measured':>12s} {'baseline':>22s} {'target':>12s} " \
             f"{'ratio':>7s}  verdict"
    print(header)
    print("-" * len(header))
    for row in rows:
        baseline = (f"{_fmt(row.baseline, row.unit)} {row.baseline_name}".strip()
                    if row.baseline is not None else "—")
        target = ("≤ " if row.at_most else "≥ ") + _fmt(row.target, row.unit) \
            if row.target is not None else "—"
        ratio = f"{row.ratio:.2f}" if row.ratio is not None else "—"
        verdict = {True: "met", False: "MISSED", None: ""}[row.met]
        print(f"{row.figure:52s} {_fmt(row.value, row.unit):>12s} {baseline:>22s} "
              f"{target:>12s} {ratio:>7s}  {verdict}")
