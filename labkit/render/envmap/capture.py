"""A cube map captured from a point: six renders with 90° cameras, one a face.

:func:`capture_cube` returns the six at once; :func:`capture_faces` draws them one at a
time, for a live view that looks for newer events between them. A scene draws them in
its own window's lower-left corner (the same pixels as a window of their own, without
making one: a window costs its start-up and compiles its shaders anew).
"""

from __future__ import annotations

import functools
from collections.abc import Iterator
from typing import Any

import numpy as np

from labkit import envmap
from labkit.render.envmap.common import view_matrix
from labkit.render.plotter import place_camera

__all__ = ["capture_cube", "capture_faces", "face_cameras"]


def face_cameras() -> list[tuple[np.ndarray, np.ndarray]]:
    """For each cube face (+x … −z): the camera's forward and up vectors.

    Up is minus the face's t axis, so the picture's top row is t = 0; the stored
    faces are seen from outside the cube, so the picture is then mirrored left–right.
    """
    return [(forward.copy(), up.copy()) for forward, up in _face_cameras()]


@functools.lru_cache(maxsize=1)
def _face_cameras() -> tuple[tuple[np.ndarray, np.ndarray], ...]:
    cameras = []
    for face in range(6):
        forward = envmap.cube_face_direction(face, 0.5, 0.5)
        t_axis = envmap.cube_face_direction(face, 0.5, 1.0) - forward
        cameras.append((forward, -t_axis))
    return tuple(cameras)


def capture_cube(plotter: Any, centre: Any = (0.0, 0.0, 0.0), *,
                 shaded: tuple[Any, ...] = (), size: int | None = None) -> np.ndarray:
    """Render `plotter` six times from `centre` with 90° cameras; ``(6, n, n, 3)`` uint8.

    `shaded` are MirrorActors (e.g. a skybox) told the eye. Without `size` the window
    must be square and each face is all of it; with `size` the faces are drawn into
    the window's lower-left `size` × `size` pixels (a window at least that big: a
    scene's own, between two of its frames), its renderer's viewport then restored.
    """
    return np.stack(list(capture_faces(plotter, centre, shaded=shaded, size=size)))


def capture_faces(plotter: Any, centre: Any = (0.0, 0.0, 0.0), *,
                  shaded: tuple[Any, ...] = (), size: int | None = None
                  ) -> Iterator[np.ndarray]:
    """Yield :func:`capture_cube`'s faces one at a time (+x … −z), ``(n, n, 3)`` uint8.

    A live view looks for newer events between them. The renderer's viewport is
    restored when the last is drawn or the iterator is closed.
    """
    from labkit.render.plotter import grab

    width, height = plotter.window_size
    if size is None and width != height:
        raise ValueError(f"plotter must be square for a cube map; got {width}×{height}")
    if size is not None and not 1 <= size <= min(width, height):
        raise ValueError(f"size must be 1 to the window's least side {min(width, height)}; "
                         f"got {size!r}")
    renderer = plotter.renderer
    viewport = renderer.GetViewport()
    centre = np.asarray(centre, dtype=float)
    region = None if size is None else (size, size)
    try:
        for forward, up in _face_cameras():
            if size is not None:  # again after each yield: the caller may have drawn
                renderer.SetViewport(0.0, 0.0, size / width, size / height)
            place_camera(plotter, centre, centre + forward, up, view_angle=90.0,
                         clipping=(0.05, 200.0))
            view = view_matrix(centre, centre + forward, up)
            for actor in shaded:
                actor.set_view(centre, view)
            yield grab(plotter, region=region)[:, ::-1]
    finally:
        renderer.SetViewport(*viewport)
