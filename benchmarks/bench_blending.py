"""Lecture 3's views at 512²: first frames and the cost of one update.

Each update changes a parameter the notebook's sliders change (an angle, a method, a fog
setting) and renders with read-back, i.e. ``scene.render(...)``. Targets: a
depth-peeling frame ≤ 250 ms, every other update ≤ 40 ms median at 512².
Baselines, measured in the same run, turn about with the figure they explain:

* cubet's update against the same scene with the depth test off (a plain translucent
  draw);
* sorting back to front against the unsorted read-only-depth draw (the cost of the sort
  and of re-uploading six quads);
* depth peeling and VTK's OIT against sorting (the cheap correct method);
* fog on against fog off (same shader, f forced to 1);
* MSAA, supersampling and FXAA against no antialiasing, at 512² and at the notebook's
  160²;
* the numpy ground truth of the cube (a per-pixel sort) against the VTK render.

Run ``python benchmarks/bench_blending.py [--quick]``.
"""

from __future__ import annotations

import itertools
import sys
import time
from collections.abc import Callable
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from _common import Row, paired_medians, print_rows, vtk_startup

__all__ = ["rows"]

UPDATE_TARGET = 0.040
PEELING_TARGET = 0.250
FIRST_FRAME_TARGET = 1.0


def _first(make: Callable[[], object]) -> float:
    start = time.perf_counter()
    with make() as scene:
        scene.render()
    return time.perf_counter() - start


def rows(quick: bool = False) -> list[Row]:
    """The rows of lecture 3's benchmark (``quick``: fewer repeats)."""
    from labkit.render.blending import (
        AntialiasScene,
        CubetScene,
        FogScene,
        TranslucencyScene,
    )

    n = 8 if quick else 30
    angles = itertools.cycle(range(0, 360, 7))
    out: list[Row] = []

    out.append(Row("03: VTK start-up (import, first window; once per kernel)", vtk_startup()))
    cold = _first(CubetScene)
    warm = _first(CubetScene)
    out.append(Row("03 cubet: first frame, first scene in the kernel (512²)", cold,
                   target=FIRST_FRAME_TARGET))
    out.append(Row("03 cubet: first frame, new scene", warm, target=FIRST_FRAME_TARGET))

    with CubetScene(rotating=False) as cubet, CubetScene(rotating=False,
                                                        depth_test=False) as flat:
        cubet.render()
        flat.render()
        on, off = paired_medians([lambda: cubet.render(theta_y=next(angles)),
                                  lambda: flat.render(theta_y=next(angles))], n)
    out.append(Row("03 cubet: update, depth test on", on, target=UPDATE_TARGET, baseline=off,
                   baseline_name="depth test off"))

    with TranslucencyScene() as scene:
        def method(name: str) -> Callable[[], object]:
            return lambda: scene.render(method=name, theta_y=next(angles))

        for name in ("sorted", "depth read-only", "depth peeling", "VTK default (OIT)"):
            method(name)()   # compile each pipeline once
        sorted_, unsorted = paired_medians([method("sorted"), method("depth read-only")], n)
        peel, sorted_2 = paired_medians([method("depth peeling"), method("sorted")], n)
        oit, sorted_3 = paired_medians([method("VTK default (OIT)"), method("sorted")], n)
        start = time.perf_counter()
        truth_runs = 3 if quick else 5
        for _ in range(truth_runs):
            scene.cpu_render()
        truth = (time.perf_counter() - start) / truth_runs
    out += [
        Row("03 translucency: update, sorted back to front", sorted_, target=UPDATE_TARGET,
            baseline=unsorted, baseline_name="unsorted"),
        Row("03 translucency: depth-peeling frame", peel, target=PEELING_TARGET,
            baseline=sorted_2, baseline_name="sorted"),
        Row("03 translucency: update, VTK default OIT", oit, target=UPDATE_TARGET,
            baseline=sorted_3, baseline_name="sorted"),
        Row("03 translucency: numpy ground truth (cube + core)", truth, baseline=sorted_,
            baseline_name="VTK sorted"),
    ]

    start_values = itertools.cycle([2.0, 3.0, 4.0, 5.0, 6.0, 7.0])
    with FogScene() as fog:
        fog.render()
        fogged, plain = paired_medians(
            [lambda: fog.render(fog=True, start=next(start_values)),
             lambda: fog.render(fog=False, start=next(start_values))], n)
    out.append(Row("03 fog: update, shader fog", fogged, target=UPDATE_TARGET, baseline=plain,
                   baseline_name="fog off"))

    line_angles = itertools.cycle([10.0, 14.0, 20.0, 30.0])
    for size in (512, 160):
        note = f"{size}²" + (" (notebook)" if size == 160 else "")
        with AntialiasScene("none", size=(size, size)) as plain_aa:
            plain_aa.render()
            for name in ("MSAA", "supersampling", "FXAA"):
                with AntialiasScene(name, size=(size, size)) as scene:
                    scene.render()
                    value, base = paired_medians(
                        [lambda s=scene: s.render(angle=next(line_angles)),
                         lambda p=plain_aa: p.render(angle=next(line_angles))], n)
                out.append(Row(f"03 antialiasing: {name} update, {note}", value,
                               target=UPDATE_TARGET if size == 512 else None, baseline=base,
                               baseline_name="none"))
    return out


if __name__ == "__main__":
    print_rows(rows(quick="--quick" in sys.argv),
               title="lecture 3: compositing and blending, 512²")
