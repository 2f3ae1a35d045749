"""Meshes for VTK from the numpy arrays the lecture packages make.

The lecture packages describe geometry as arrays (points, polygons as vertex indices,
per-point normals, tangents and texture coordinates); :func:`polydata` is the one place
they become a ``pyvista.PolyData``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["polydata"]


def polydata(points: ArrayLike, polygons: ArrayLike, normals: ArrayLike | None = None, *,
             tangents: ArrayLike | None = None, tcoords: ArrayLike | None = None,
             cell_rgb: ArrayLike | None = None) -> Any:
    """Return a ``pyvista.PolyData`` of polygons, with the point and cell data given.

    Parameters
    ----------
    points : (N, 3) array_like
        Vertex positions; copied (a ``PolyData`` would otherwise share the caller's array
        and later write to it).
    polygons : (C, K) array_like of int
        Each row the vertex indices of one polygon, wound counter-clockwise as seen from
        the side its normal faces (VTK's lighting flips back-facing triangles).
    normals, tangents : (N, 3) array_like, optional
        Per-point unit vectors, made the active normals and tangents; stored as float32,
        since VTK's normal-texture path ignores float64 tangents without a word.
    tcoords : (N, 2) array_like, optional
        Texture coordinates (s, t) per point.
    cell_rgb : (C, 3) array_like of uint8, optional
        A colour per polygon, as the cell array ``"rgb"``.

    Examples
    --------
    >>> mesh = polydata([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    >>> mesh.n_points, mesh.n_cells
    (3, 1)
    """
    import pyvista as pv

    points = np.array(points, dtype=float)
    polygons = np.asarray(polygons)
    if points.ndim != 2 or points.shape[1] != 3:
        raise ValueError(f"points must be an (N, 3) array; got shape {points.shape}")
    if polygons.ndim != 2 or polygons.dtype.kind not in "iu":
        raise ValueError(f"polygons must be a (C, K) integer array; got {polygons.dtype} "
                         f"of shape {polygons.shape}")
    cells = np.hstack([np.full((len(polygons), 1), polygons.shape[1]), polygons]).ravel()
    mesh = pv.PolyData(points, cells)
    data = mesh.GetPointData()
    if normals is not None:
        mesh.point_data["Normals"] = np.asarray(normals, np.float32)
        data.SetNormals(data.GetArray("Normals"))
    if tangents is not None:
        mesh.point_data["Tangents"] = np.asarray(tangents, np.float32)
        data.SetTangents(data.GetArray("Tangents"))
    if tcoords is not None:
        mesh.active_texture_coordinates = np.asarray(tcoords, dtype=float)
    if cell_rgb is not None:
        mesh.cell_data["rgb"] = np.asarray(cell_rgb, dtype=np.uint8)
    return mesh
