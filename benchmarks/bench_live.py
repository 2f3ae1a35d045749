"""Every live view against an empty frame of its size: first frame, and each slider's update.

For each scene (the ones issue 17 found slow, and the getting-started scene), in one
process: the first frame (window, shaders, textures; VTK itself started before, its
start-up a row of its own) and, for every slider, a drag across its range in 12 steps
(``--quick``: two scenes, their first slider, 6 steps).
A step's time is the scene's first pass (:meth:`labkit.render.Scene.passes`) plus its
JPEG, what a student sees first; the full refinement to the exact frame and the longest
step between two passes (how long a newer event can wait) are rows too, for scenes that
draw in passes. The baseline is an empty frame of the same size (clear, read-back,
JPEG), timed turn about with the scene's own frame, so the load of the machine
weighs on both alike. Targets (issue 17): update ≤ 2.5 × the empty frame, first frame
≤ 300 ms. The load average is printed with the table.

Run ``python benchmarks/bench_live.py [--quick]``.
"""

from __future__ import annotations

import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from _common import Row, paired_medians, print_rows, vtk_startup

__all__ = ["rows", "scenes"]

UPDATE_RATIO = 2.5
FIRST_TARGET_S = 0.300


def scenes() -> list[tuple[str, type]]:
    """(label, class) of the scenes measured, the getting-started scene first."""
    from labkit.render import blending, envmap, fractals, imaging
    from labkit.render.basics import LitScene
    from labkit.render.bumpmap.orange import OrangeScene
    from labkit.render.bumpmap.photo import ImageBumpScene

    return [("00 LitScene", LitScene), ("05 PrecisionScene", fractals.PrecisionScene),
            ("04 PingPongScene", imaging.PingPongScene),
            ("04 AccumulationScene", imaging.AccumulationScene),
            ("02 OrangeScene", OrangeScene), ("01 DynamicCubeMap", envmap.DynamicCubeMap),
            ("01 SphereMapScene", envmap.SphereMapScene),
            ("01 RefractionSphere", envmap.RefractionSphere),
            ("01 MirrorSphere", envmap.MirrorSphere), ("05 GasketScene", fractals.GasketScene),
            ("03 FogScene", blending.FogScene), ("02 ImageBumpScene", ImageBumpScene)]


def _empty(size: tuple[int, int]):
    from labkit.render.scene import Scene
    from labkit.widgets._encode import encode

    class Empty(Scene):
        lighting = None

        def build(self, plotter):
            pass

    scene = Empty()
    scene.size = size
    return scene, lambda: encode(scene.render())


class _Drag:
    """One slider's drag: the first pass of each step, the whole refinement, the longest
    step, timed turn about with the empty frame."""

    def __init__(self, scene, name: str, values: list) -> None:
        self.scene, self.name, self.values = scene, name, values
        self.index = 0
        self.first: list[float] = []
        self.full: list[float] = []
        self.longest = 0.0

    def __call__(self) -> None:
        from labkit.widgets._encode import encode

        value = self.values[self.index % len(self.values)]
        self.index += 1
        start = last = time.perf_counter()
        first = None
        for frame in self.scene.passes(**{self.name: value}):
            if frame is not None:
                encode(frame)
                if first is None:
                    first = time.perf_counter() - start
            now = time.perf_counter()
            self.longest = max(self.longest, now - last)
            last = now
        self.first.append(first if first is not None else last - start)
        self.full.append(last - start)


def _values(control, steps: int) -> list:
    values = np.linspace(control.min, control.max, steps)
    if control.log:
        values = np.geomspace(control.min, control.max, steps)
    kind = int if control.is_int else float
    return [kind(round(v)) if kind is int else kind(v) for v in values]


def rows(quick: bool = False) -> list[Row]:
    from labkit.render.controls import Slider

    out = [Row("VTK start-up (import, first window; once per kernel)", vtk_startup())]
    chosen = scenes()[:2] if quick else scenes()
    steps = 6 if quick else 12
    for label, cls in chosen:
        start = time.perf_counter()
        scene = cls()
        for _frame in scene.passes():
            pass
        first_s = time.perf_counter() - start
        out.append(Row(f"{label}: first frame (exact)", first_s, target=FIRST_TARGET_S))
        empty, empty_frame = _empty(scene.size)
        try:
            sliders = [c for c in scene.controls() if isinstance(c, Slider)]
            for control in sliders[:1] if quick else sliders:
                drag = _Drag(scene, control.name, _values(control, steps))
                base, _ = paired_medians([empty_frame, drag], len(drag.values), warmup=1)
                scene.set(**{control.name: control.value})
                update = statistics.median(drag.first)
                size = f"{scene.size[0]}×{scene.size[1]}"
                out.append(Row(f"{label} '{control.name}': update {size} incl. JPEG",
                               update, target=UPDATE_RATIO * base, baseline=base,
                               baseline_name="empty frame"))
                full = statistics.median(drag.full)
                if full > 1.2 * update:  # drawn in passes: the refinement and its steps
                    out.append(Row(f"{label} '{control.name}': refined to the exact frame",
                                   full, baseline=base, baseline_name="empty frame"))
                    out.append(Row(f"{label} '{control.name}': longest step (event wait)",
                                   drag.longest, baseline=base, baseline_name="empty frame"))
        finally:
            empty.close()
            scene.close()
    out.append(Row("load average (1 min) at the end", os.getloadavg()[0], unit=""))
    return out


if __name__ == "__main__":
    print_rows(rows(quick="--quick" in sys.argv), title="live views against an empty frame")
