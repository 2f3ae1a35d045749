"""The 00 view at 512²: its first frame and the cost of one slider update.

First frame: a new ``LitScene`` (plotter, actors, lights) rendered once; the very first
in the process also pays for loading the GL library, so it is reported on its own.
Baseline: a bare plotter with one cube, made and rendered the same way.
Per update: ``LiveView.set(rotation=...)`` with rendering in the caller's thread, which
is render + read-back + JPEG + handing the bytes to the widget, i.e. what a slider move
costs in the kernel. Baseline: ``scene.render`` alone (no encoding, no widget).
Targets as the lecture views': first frame < 1 s, update ≤ 40 ms median.
Encoding: a live view's 512² frame as JPEG (quality 85, the default) against PNG (the
other format of ``labkit.widgets._encode``); JPEG is the default while it is the faster.

Run ``python benchmarks/bench_foundation.py [--quick]``.
"""

from __future__ import annotations

import itertools
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from _common import Row, paired_medians, print_rows

__all__ = ["rows"]

FIRST_FRAME_TARGET = 1.0
UPDATE_TARGET = 0.040


def _first_frame() -> None:
    from labkit.render.basics import LitScene

    with LitScene() as scene:
        scene.render()


def _bare_cube_frame() -> None:
    import pyvista as pv

    from labkit.render import grab, make_plotter

    plotter = make_plotter((512, 512))
    try:
        plotter.add_mesh(pv.Cube())
        grab(plotter)
    finally:
        plotter.close()


def rows(quick: bool = False) -> list[Row]:
    """First-frame and per-update rows of the 00 view (``quick``: fewer repeats)."""
    import warnings

    start = time.perf_counter()
    import pyvista.plotting  # noqa: F401  (what a notebook's setup cell pays, timed apart)

    from labkit.render import make_plotter  # noqa: F401
    from labkit.render.basics import LitScene
    from labkit.widgets import LiveView
    from labkit.widgets._encode import encode

    imports = time.perf_counter() - start
    repeat = 3 if quick else 7
    start = time.perf_counter()
    _first_frame()
    cold = time.perf_counter() - start
    first, bare = paired_medians([_first_frame, _bare_cube_frame], repeat)

    angles = itertools.cycle(range(0, 360, 7))
    updates = 10 if quick else 40
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # ipywidgets without a kernel may warn about comms
        view = LiveView(LitScene(), threaded=False)
    try:
        with LitScene() as scene:
            scene.render()
            for _ in range(2):  # warm both
                view.set(rotation=next(angles))
                scene.render(rotation=next(angles))
            update, render_only = paired_medians(
                [lambda: view.set(rotation=next(angles)),
                 lambda: scene.render(rotation=next(angles))], updates)
        assert view.renders >= updates, "LiveView.set did not render each update"
        frame = view.frame()
        jpeg, png = paired_medians([lambda: encode(frame), lambda: encode(frame, format="png")],
                                   repeat * 3)
    finally:
        view.close()
    return [
        Row("00 view: import pyvista's plotting + labkit.render + widgets", imports),
        Row("00 view: first frame, first in process (512²)", cold, target=FIRST_FRAME_TARGET,
            baseline=bare, baseline_name="bare cube"),
        Row(f"00 view: first frame, new scene (median of {repeat})", first,
            target=FIRST_FRAME_TARGET, baseline=bare, baseline_name="bare cube"),
        Row(f"00 view: slider update incl. JPEG (median of {updates})", update,
            target=UPDATE_TARGET, baseline=render_only, baseline_name="render only"),
        Row("00 view: encode a 512² frame as JPEG (q 85)", jpeg, target=png, baseline=png,
            baseline_name="PNG"),
    ]


if __name__ == "__main__":
    print_rows(rows(quick="--quick" in sys.argv), title="foundation: the 00 view at 512²")
