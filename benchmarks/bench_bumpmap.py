"""Lecture 2's figures: live-view first frames and slider updates, GPU against numpy.

For each bump-map scene, the first frame of a live view (window, shader compile, normal
maps) and the median per-update time of a drag across its main slider, render plus JPEG,
as a student sees it (``LiveView(threaded=False)`` so every move renders). The lecture
demo's θ drag at 512² has a target of 40 ms; its baseline is the same frame
shaded in numpy (``BumpSquareScene.cpu_render``), measured in the same run. Without
``--quick`` the notebook's nbmake time closes the table (target 30 s).

Run ``python benchmarks/bench_bumpmap.py [--quick]``.
"""

from __future__ import annotations

import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from _common import Row, median_time, print_rows

__all__ = ["rows"]

UPDATE_TARGET_S = 0.040
NOTEBOOK = Path(__file__).resolve().parents[1] / "notebooks" / "02_bump_maps.ipynb"


def _drag(scene: object, name: str, values: np.ndarray, **fixed: object
          ) -> tuple[float, float, float]:
    """(first frame, median update, slowest update) of a live view dragged along `name`."""
    from labkit.widgets import LiveView

    start = time.perf_counter()
    view = LiveView(scene, threaded=False)
    first_s = time.perf_counter() - start
    try:
        if fixed:
            view.set(**fixed)
        times = []
        for value in values:
            renders = view.renders
            view.set(**{name: float(value)})
            if view.renders > renders:  # a value equal to the current one renders nothing
                times.append(view.last_render_s)
    finally:
        view.close()
    return first_s, statistics.median(times), max(times)


def rows(quick: bool = False) -> list[Row]:
    from labkit.render import bumpmap as scenes

    steps = 15 if quick else 40
    thetas = np.linspace(0.0, 359.0, steps)
    out: list[Row] = []

    first_s, update_s, worst_s = _drag(scenes.BumpSquareScene(), "theta", thetas)
    with scenes.BumpSquareScene() as scene:
        scene.render()
        numpy_s = median_time(lambda: scene.cpu_render(theta=33.0), repeat=5)
        angles = iter(np.random.default_rng(0).uniform(0, 360, 40))
        render_s = median_time(lambda: scene.render(theta=float(next(angles))), repeat=15)
    out.append(Row("bumpMap demo: live view first frame (512²)", first_s))
    out.append(Row("bumpMap demo: θ slider update at 512² (median; render + JPEG)", update_s,
                   target=UPDATE_TARGET_S, baseline=numpy_s, baseline_name="numpy frame"))
    out.append(Row("bumpMap demo: θ slider update at 512² (slowest of the drag)", worst_s))
    out.append(Row("bumpMap demo: GPU render alone at 512² (median)", render_s,
                   baseline=numpy_s, baseline_name="numpy frame"))
    out.append(Row("GPU render speed-up over the numpy frame", numpy_s / render_s, unit="×"))

    strengths = np.linspace(0.0, 4.0, steps)
    first_s, update_s, _ = _drag(scenes.ImageBumpScene(), "strength", strengths)
    out.append(Row("photo bumps: live view first frame (512²)", first_s))
    out.append(Row("photo bumps: strength slider update at 512² (median)", update_s,
                   target=UPDATE_TARGET_S))

    first_s, update_s, _ = _drag(scenes.OrangeScene(), "theta", thetas)
    out.append(Row("orange: first frame (1024×512, dimple maps included)", first_s))
    out.append(Row("orange: θ slider update at 1024×512 (median)", update_s))

    first_s, update_s, _ = _drag(scenes.VertexFragmentScene(), "theta", thetas, cells=256)
    out.append(Row("per-vertex vs per-fragment: first frame (1024×512)", first_s))
    out.append(Row("per-vertex vs per-fragment: θ update, 256 cells (median)", update_s))

    if not quick:
        seconds, passed = _nbmake_seconds()
        out.append(Row("notebook 02 under nbmake" + ("" if passed else " (FAILED)"), seconds,
                       target=30.0))
    return out


def _nbmake_seconds() -> tuple[float, bool]:
    """The time pytest reports for ``pytest --nbmake`` on the notebook (its own start-up
    excluded), and whether it passed."""
    command = [sys.executable, "-m", "pytest", "--nbmake", "-p", "no:cacheprovider", "-q",
               str(NOTEBOOK)]
    start = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True, cwd=NOTEBOOK.parents[1])
    wall = time.perf_counter() - start
    found = re.findall(r"\bin (\d+(?:\.\d+)?)s\b", done.stdout)
    return (float(found[-1]) if found else wall), done.returncode == 0


if __name__ == "__main__":
    print_rows(rows(quick="--quick" in sys.argv), title="bump maps (lecture 2)")
