"""What lecture 3's scenes share: polygons, and the lecture's cube, as VTK meshes.

The arrays (faces, colours, rotation) and the camera that makes VTK draw in OpenGL's clip
space (``NDC_CAMERA``) are :mod:`labkit.blending.cube`'s; see there why the scenes flip z.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from labkit.blending.cube import CUBE_COLORS, CUBE_FACES
from labkit.render.meshes import polydata

__all__ = ["cube_mesh", "quads"]


def quads(faces: ArrayLike, colors: ArrayLike) -> Any:
    """Make a ``pyvista.PolyData`` of the polygons `faces` ``(P, K, 3)``, in draw order.

    Its cell colours ``rgb`` come from the RGBA floats `colors` ``(P, 4)``.
    """
    faces = np.asarray(faces, dtype=float)
    count, k = faces.shape[:2]
    rgb = np.round(np.asarray(colors)[:, :3] * 255).astype(np.uint8)
    return polydata(faces.reshape(-1, 3), np.arange(count * k).reshape(count, k),
                    cell_rgb=rgb)


def cube_mesh() -> Any:
    """Make the lecture's cube as a mesh of six quads in draw order."""
    return quads(CUBE_FACES, CUBE_COLORS)
