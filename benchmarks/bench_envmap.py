"""Lecture 1's figures: live-view first frames and slider updates, GPU against numpy.

For each environment-map scene: the first frame of a live view (window, shader compile,
cube-map upload; VTK's own start-up, paid once per kernel, is its own row) and the
median per-update time of a drag across its main slider,
render plus JPEG, as a student sees it (``LiveView(threaded=False)`` so every move
renders). The targets: first frame < 1 s, update ≤ 40 ms at 512². The
baseline of the lecture demos is the same frame computed on the CPU by
``labkit.envmap.software_reflection`` in the same run. Without ``--quick`` the
notebook's nbmake time closes the table (target 30 s).

Run ``python benchmarks/bench_envmap.py [--quick]``.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from _common import Row, median_time, print_rows, vtk_startup

__all__ = ["rows"]

FIRST_TARGET_S = 1.0
UPDATE_TARGET_S = 0.040
NOTEBOOK_TARGET_S = 30.0
NOTEBOOK = Path(__file__).resolve().parents[1] / "notebooks" / "01_environment_maps.ipynb"


def _drag(scene: object, name: str, values: np.ndarray) -> tuple[float, float]:
    """(first frame, median update) of a live view dragged along `name`."""
    from labkit.widgets import LiveView

    start = time.perf_counter()
    view = LiveView(scene, threaded=False)
    first_s = time.perf_counter() - start
    try:
        times = []
        for value in values:
            view.set(**{name: value})
            times.append(view.last_render_s)
    finally:
        view.close()
    return first_s, statistics.median(times)


def _notebook_seconds() -> float:
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "pytest", "--nbmake", "-q", "-p", "no:cacheprovider",
                    str(NOTEBOOK)], check=True, capture_output=True)
    return time.perf_counter() - start


def _view_matrix_row() -> Row:
    """A drag's camera move: the scenes' ``view_matrix`` against ``envmap.look_at``.

    Both give the same matrix; the scenes' skips the argument checks and numpy's general
    cross product because a live view places the camera on every frame of a drag.
    """
    from labkit import envmap
    from labkit.render.envmap.common import view_matrix

    eye, target, up = np.array([1.0, 2.0, 3.0]), np.zeros(3), np.array([0.0, 1.0, 0.0])

    def thousand(func: Callable[..., np.ndarray]) -> Callable[[], object]:
        return lambda: [func(eye, target, up) for _ in range(1000)]

    return Row("view_matrix, 1000 camera moves", median_time(thousand(view_matrix)),
               baseline=median_time(thousand(envmap.look_at)), baseline_name="envmap.look_at")


def rows(quick: bool = False) -> list[Row]:
    startup_s = vtk_startup()

    from labkit import envmap
    from labkit.render import envmap as scenes
    from labkit.render.envmap.common import environment_faces

    steps = 10 if quick else 30
    angles = [float(a) for a in np.linspace(-170, 170, steps)]
    drags = [
        ("reflectionMap (cube)", scenes.ReflectionMap, "theta_x", angles),
        ("reflectionMap2 (sphere)", scenes.ReflectionMap2, "theta_y", angles),
        ("reflectingCube (orbiting eye)", scenes.ReflectingCube, "theta", angles),
        ("reflectingSphere (Blinn–Phong × map)", scenes.ReflectingSphere, "theta", angles),
        ("mirror sphere + skybox", scenes.MirrorSphere, "azimuth", angles),
        ("refraction (η slider)", scenes.RefractionSphere, "eta",
         [float(e) for e in np.linspace(0.5, 1.0, steps)]),
        ("nearby room (parallax)", scenes.NearbyRoom, "azimuth",
         [float(a) for a in np.linspace(-40, 40, steps)]),
        ("sphere map", scenes.SphereMapScene, "azimuth", angles),
        ("dynamic cube map (6 captures a frame)", scenes.DynamicCubeMap, "orbit",
         [float(a) for a in np.linspace(0, 350, steps)]),
        ("dynamic cube map, viewer moves (no capture)", scenes.DynamicCubeMap, "azimuth",
         angles),
    ]
    out: list[Row] = [Row("VTK start-up (import, first window; once per kernel)", startup_s)]
    cpu = {
        "reflectionMap (cube)": lambda: envmap.software_reflection(
            *envmap.unit_cube(), environment_faces("six colours"),
            model=envmap.rotation_xyz([30, 20, 10])),
        "reflectionMap2 (sphere)": lambda: envmap.software_reflection(
            *envmap.tetrahedron_sphere(5), environment_faces("six colours"), eye=(0, 0, 2)),
    }
    for label, cls, name, values in drags:
        first_s, update_s = _drag(cls(), name, values)
        baseline = median_time(cpu[label], repeat=3) if label in cpu else None
        out.append(Row(f"{label}: first frame", first_s, target=FIRST_TARGET_S))
        out.append(Row(f"{label}: update at 512² incl. JPEG", update_s,
                       target=UPDATE_TARGET_S, baseline=baseline,
                       baseline_name="numpy" if baseline is not None else ""))
    out.append(_view_matrix_row())
    if not quick and NOTEBOOK.exists():
        out.append(Row("01_environment_maps under nbmake", _notebook_seconds(),
                       target=NOTEBOOK_TARGET_S))
    return out


if __name__ == "__main__":
    print_rows(rows(quick="--quick" in sys.argv), title="lecture 1: environment maps")
