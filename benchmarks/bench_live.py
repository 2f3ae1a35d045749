"""Every live view against an empty frame of its size: first frame, and each control's update.

For every live view the master notebooks open, made as they make it, in one process:
the first frame (window, shaders, textures; VTK itself started before, its start-up a
row of its own) and, for every control, 8 events: a slider dragged across its range, a
play control's next frames, each option of a dropdown, a toggle flipped. The table
shows each scene's slowest control (``--every``: every control; ``--only=TEXT``: the
scenes whose label has TEXT; ``--quick``: two scenes, their first control, 6 events).
A step's time is the scene's first pass (:meth:`labkit.render.Scene.passes`) plus its
JPEG, what a student sees first; the full refinement to the exact frame and the longest
step between two passes (how long a newer event can wait) are rows too, for scenes that
draw in passes. The baseline is an empty frame of the same size (clear, read-back,
JPEG), timed turn about with the scene's own frame, so the load of the machine
weighs on both alike. Targets: update ≤ 2.5 × the empty frame, first frame ≤ 300 ms.
A row times how long 40 slider events of a drag take to be taken while every frame
costs 60 ms (≤ 0.6 s: the events do not wait for the frames), against the same drag
over frames that cost nothing. The load average is printed with the table.

A previewed scene's first pass is a frame at 1/2 or 1/3 of the resolution (see
:meth:`labkit.render.Scene.preview_factor`), encoded at that size: what a live view sends
during a drag; the exact frame follows when the controls rest. First frames are measured
as a kernel that ran before finds labkit's disk cache (``~/.cache/labkit``: dimples,
heights, the lecture's rooms, the precision zoom's float64 half); ``LABKIT_CACHE=off``
measures a first kernel.

Run ``python benchmarks/bench_live.py [--quick] [--every] [--only=TEXT]``.
"""

from __future__ import annotations

import ast
import functools
import json
import os
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from _common import Row, paired_medians, print_rows, vtk_startup

__all__ = ["rows", "scenes"]

UPDATE_RATIO = 2.5
FIRST_TARGET_S = 0.300
#: A drag of 40 events 5 ms apart is taken within this, however slow the frames.
EVENTS_TARGET_S = 0.6


NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"


def _live_calls() -> tuple[list[tuple[str, dict]], list[str]]:
    """What the master notebooks open live: (scene class name, its literal keyword
    arguments) for each ``LiveView(Scene(...))``, and the exercise id of each
    ``LiveView(labkit.shader_scene("id", ...))``."""
    views, shaders = [], []
    for path in sorted(NOTEBOOKS.glob("*.ipynb")):
        for cell in json.loads(path.read_text(encoding="utf-8"))["cells"]:
            if cell["cell_type"] != "code":
                continue
            try:
                tree = ast.parse("".join(cell["source"]))
            except SyntaxError:  # a cell magic
                continue
            for node in ast.walk(tree):
                if not (isinstance(node, ast.Call) and getattr(node.func, "id", "") == "LiveView"
                        and node.args and isinstance(node.args[0], ast.Call)):
                    continue
                inner = node.args[0]
                name = getattr(inner.func, "id", getattr(inner.func, "attr", ""))
                if name == "shader_scene":
                    shaders.append(ast.literal_eval(inner.args[0]))
                else:
                    views.append((name, {k.arg: ast.literal_eval(k.value) for k in inner.keywords
                                         if isinstance(k.value, ast.Constant)}))
    return views, shaders


def scenes() -> list[tuple[str, Callable[[], object]]]:
    """(label, factory) of every live view the master notebooks open, each made as the
    notebook makes it (literal arguments kept; a shader exercise's view runs labkit's
    reference shader, as a student's passing one would), the getting-started scene first."""
    from labkit.grading.registry import get_exercise
    from labkit.render.catalog import scene_classes

    classes = {cls.__name__: cls for cls in scene_classes()}
    views, shaders = _live_calls()
    found = [(f"{classes[name].__module__.split('.')[2]}.{name}",
              functools.partial(classes[name], **kwargs)) for name, kwargs in views]
    for exercise_id in shaders:
        glsl = get_exercise(exercise_id).glsl
        found.append((f"{exercise_id} (live)", functools.partial(glsl.scene, glsl.solution)))
    found.sort(key=lambda item: (not item[0].startswith("basics"), item[0]))
    return found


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
    """The values a student would go through: a slider's range (`steps` of it), a play
    control's next frames, every option of a dropdown and both sides of a toggle, each
    list long enough for `steps` timed events."""
    from labkit.render.controls import Dropdown, Play, Slider, Toggle

    if isinstance(control, Slider):
        spread = np.geomspace if control.log else np.linspace
        values = spread(control.min, control.max, steps).tolist()
        return [round(v) for v in values] if control.is_int else values
    if isinstance(control, Play):
        return list(range(control.value + 1, control.value + 1 + steps))
    if isinstance(control, Dropdown):
        options = [o[1] if isinstance(o, tuple) else o for o in control.options]
        return (options * steps)[:max(steps, len(options))]
    if isinstance(control, Toggle):
        return [not control.value, control.value] * (steps // 2)
    return []


def _scene_rows(label: str, make: Callable[[], object], steps: int, quick: bool,
                every: bool) -> list[Row]:
    """One scene's rows: its first frame, and its slowest control's update (every
    control's with `every`), with the refinement where the scene draws in passes."""
    start = time.perf_counter()
    scene = make()
    scene.render()  # a live view's first frame: the exact one, also its output's still
    out = [Row(f"{label}: first frame (exact)", time.perf_counter() - start,
               target=FIRST_TARGET_S)]
    empty, empty_frame = _empty(scene.size)
    size = f"{scene.size[0]}×{scene.size[1]}"
    measured = []
    try:
        controls = [c for c in scene.controls() if _values(c, 2)]
        for control in controls[:1] if quick else controls:
            drag = _Drag(scene, control.name, _values(control, steps))
            base, _ = paired_medians([empty_frame, drag], len(drag.values), warmup=1)
            scene.set(**{control.name: control.value})
            measured.append((statistics.median(drag.first) / base, control.name, drag, base))
    finally:
        empty.close()
        scene.close()
    for _, name, drag, base in sorted(measured, reverse=True)[:None if every else 1]:
        update = statistics.median(drag.first)
        out.append(Row(f"{label} '{name}'{'' if every else ' (slowest)'}: update {size} "
                       f"incl. JPEG", update, target=UPDATE_RATIO * base, baseline=base,
                       baseline_name="empty frame"))
        full = statistics.median(drag.full)
        if full > 1.2 * update:  # drawn in passes: the refinement and its steps
            out.append(Row(f"{label} '{name}': refined to the exact frame", full,
                           baseline=base, baseline_name="empty frame"))
            out.append(Row(f"{label} '{name}': longest step (event wait)", drag.longest,
                           baseline=base, baseline_name="empty frame"))
    return out


def _drag_while_drawing(frame_s: float, events: int = 40, pause_s: float = 0.005) -> float:
    """Seconds a threaded live view takes to be handed `events` slider moves, one every
    `pause_s`, while its scene spends `frame_s` on each frame: the events must not wait
    for the frames (each records the newest value; the worker draws them merged)."""
    from labkit.render.controls import Slider
    from labkit.render.scene import Scene
    from labkit.widgets import LiveView

    class Grey(Scene):
        size = (64, 64)
        lighting = None

        def controls(self):
            return [Slider("level", 0, 255, 0, step=1)]

        def build(self, plotter):
            import pyvista as pv

            self.actor = plotter.add_mesh(pv.Plane(i_size=4, j_size=4), color="white",
                                          lighting=False)

        def update(self, *, level, **_):
            time.sleep(frame_s)
            self.actor.prop.color = (level / 255,) * 3

    view = LiveView(Grey(), threaded=True)
    try:
        start = time.perf_counter()
        for level in range(1, events + 1):
            view.set(level=level)
            time.sleep(pause_s)
        taken = time.perf_counter() - start
        view.frame()
    finally:
        view.close()
    return taken


def event_rows() -> list[Row]:
    """A 200 ms drag (40 events) over 60 ms frames against the same drag over free ones."""
    free = statistics.median(_drag_while_drawing(0.0) for _ in range(3))
    slow = statistics.median(_drag_while_drawing(0.060) for _ in range(3))
    return [Row("40 slider events during 60 ms frames: taken in", slow,
                target=EVENTS_TARGET_S, baseline=free, baseline_name="free frames")]


def rows(quick: bool = False, every: bool = False, only: str = "") -> list[Row]:
    """Every scene's rows (``only``: the scenes whose label contains it)."""
    out = [Row("VTK start-up (import, first window; once per kernel)", vtk_startup())]
    out += event_rows()
    chosen = [(label, make) for label, make in scenes() if only in label]
    for label, make in chosen[:2] if quick else chosen:
        out += _scene_rows(label, make, 6 if quick else 8, quick, every)
    updates = [r for r in out if ": update" in r.figure]
    out.append(Row("scenes' updates within 2.5 × an empty frame", sum(bool(r.met)
                   for r in updates), unit="", target=len(updates), at_most=False))
    out.append(Row("load average (1 min) at the end", os.getloadavg()[0], unit=""))
    return out


if __name__ == "__main__":
    only = next((a.split("=", 1)[1] for a in sys.argv if a.startswith("--only=")), "")
    print_rows(rows(quick="--quick" in sys.argv, every="--every" in sys.argv, only=only),
               title="live views against an empty frame")
