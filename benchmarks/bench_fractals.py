"""Lecture 5's performance argument, measured: the per-pixel loop, numpy and the shader.

Every figure from one run: at 1000² × 100 iterations around (−0.5, 0) with
size 1 (a view mostly inside the set, so nearly every pixel runs all 100 iterations),
the GLSL shader against numpy (target ≥ 10×) and numpy against the lecture's per-pixel
Python loop (target ≥ 20×). The loop is timed on a smaller grid of the same view and
scaled by the number of iterations each grid needs (not merely its pixel count), which
the table shows. Then the live view's first frame and its per-update time at 512².

Run ``python benchmarks/bench_fractals.py`` (``--quick`` for a smaller, faster run).
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from _common import Row, median_time, print_rows

from labkit import fractals

VIEW = dict(center=(-0.5, 0.0), size=1.0, max_iter=100)


def _iterations(counts: np.ndarray, max_iter: int) -> int:
    """Iterations the loop performs: count + 1 for escaping points, max_iter otherwise."""
    return int(np.minimum(counts + 1, max_iter).sum())


def rows(quick: bool = False) -> list[Row]:
    n = 400 if quick else 1000
    n_loop = 60 if quick else 100
    repeat = 3 if quick else 5
    out: list[Row] = []

    fractals.mandelbrot(n, n, method="glsl", **VIEW)  # make the window, compile once
    numpy_s = median_time(lambda: fractals.mandelbrot(n, n, method="numpy", **VIEW),
                          repeat=repeat)
    glsl_s = median_time(lambda: fractals.mandelbrot(n, n, method="glsl", **VIEW),
                         repeat=2 * repeat)
    loop_small_s = median_time(
        lambda: fractals.mandelbrot(n_loop, n_loop, method="python", **VIEW), repeat=3,
        warmup=0)
    big = fractals.mandelbrot(n, n, **VIEW)
    small = fractals.mandelbrot(n_loop, n_loop, **VIEW)
    scale = _iterations(big, 100) / _iterations(small, 100)
    loop_s = loop_small_s * scale
    gpu = fractals.mandelbrot(n, n, method="glsl", **VIEW)

    label = f"{n}²×100 at (-0.5, 0), size 1"
    out.append(Row(f"numpy (float64), {label}", numpy_s))
    out.append(Row(f"GLSL shader (float32), {label}", glsl_s, baseline=numpy_s,
                   baseline_name="numpy"))
    out.append(Row("GLSL speed-up over numpy", numpy_s / glsl_s, unit="×", target=10.0,
                   at_most=False))
    out.append(Row(f"per-pixel loop, {n_loop}² scaled ×{scale:.1f} by iterations",
                   loop_s, baseline=loop_small_s, baseline_name=f"at {n_loop}²"))
    out.append(Row("numpy speed-up over the per-pixel loop", loop_s / numpy_s, unit="×",
                   target=20.0, at_most=False))
    out.append(Row("GLSL counts within ±1 of numpy", 100 * float((np.abs(gpu - big) <= 1).mean()),
                   unit="%", target=99.0, at_most=False))
    out.extend(_live_rows(quick))
    return out


def _live_rows(quick: bool) -> list[Row]:
    from labkit.render.fractals import MandelbrotScene
    from labkit.widgets import LiveView

    start = time.perf_counter()
    view = LiveView(MandelbrotScene(), threaded=False)
    first_s = time.perf_counter() - start
    try:
        # Two drags of the Size slider at 512²: from the lecture's defaults (size 8 around
        # (-2, -1): mostly escaping pixels), and a zoom at (-0.5, 0) from 3 to 0.05 that
        # ends with every pixel inside the set, i.e. 100 iterations each.
        steps = 12 if quick else 30
        lecture = _drag(view, np.geomspace(8.0, 0.5, steps))
        view.set(cx=-0.5, cy=0.0, size=3.0)
        zoom = _drag(view, np.geomspace(3.0, 0.05, steps))
        view.set(method="numpy")
        cpu = _drag(view, np.geomspace(3.0, 0.05, 6))
    finally:
        view.close()
    return [
        Row("live view first frame (window, shader compile, 512²)", first_s),
        Row("slider update 512², glsl, Size drag from the lecture view", statistics.median(lecture),
            target=0.060),
        Row("slider update 512², glsl, zoom into the set (median)", statistics.median(zoom),
            target=0.060),
        Row("slider update 512², glsl, zoom into the set (slowest)", max(zoom)),
        Row("slider update 512², numpy method, same zoom (median)", statistics.median(cpu)),
    ]


def _drag(view: object, sizes: np.ndarray) -> list[float]:
    """Move Size through `sizes`; each step's render + JPEG time (the view is unthreaded)."""
    times = []
    for size in sizes:
        view.set(size=float(size))
        times.append(view.last_render_s)
    return times


if __name__ == "__main__":
    print_rows(rows(quick="--quick" in sys.argv), title="fractals (lecture 5)")
