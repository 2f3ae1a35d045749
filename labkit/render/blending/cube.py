"""The lecture's cube for VTK, and the camera that makes VTK draw in OpenGL's clip space.

The arrays (faces, colours, rotation) are :mod:`labkit.blending.cube`'s; see there why
the scenes flip z and view the result with :func:`ndc_camera`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from labkit.blending.cube import CUBE_COLORS, CUBE_FACES
from labkit.render.meshes import polydata
from labkit.render.plotter import place_camera

__all__ = ["cube_mesh", "ndc_camera", "quads"]


def quads(faces: ArrayLike, colors: ArrayLike) -> Any:
    """A ``pyvista.PolyData`` of the polygons `faces` ``(P, K, 3)`` (in draw order) with
    cell colours ``rgb`` from the RGBA floats `colors` ``(P, 4)``."""
    faces = np.asarray(faces, dtype=float)
    count, k = faces.shape[:2]
    rgb = np.round(np.asarray(colors)[:, :3] * 255).astype(np.uint8)
    return polydata(faces.reshape(-1, 3), np.arange(count * k).reshape(count, k),
                    cell_rgb=rgb)


def cube_mesh() -> Any:
    """The lecture's cube as a mesh of six quads in draw order."""
    return quads(CUBE_FACES, CUBE_COLORS)


def ndc_camera(plotter: Any) -> None:
    """A parallel camera looking down −z whose window is exactly [−1, 1]²."""
    place_camera(plotter, (0.0, 0.0, 5.0), ortho=1.0, clipping=(2.0, 8.0))
