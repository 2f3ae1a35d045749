"""The bump-map lecture's meshes as arrays: the unit square and a latitude–longitude sphere.

Each function returns a dict of arrays ready for :func:`labkit.render.meshes.polydata`:
``points`` (N, 3), ``polygons`` (C, 4) quads wound counter-clockwise seen from outside,
and per point ``normals``, ``tangents`` (T along +s) and ``tcoords`` (s, t). VTK's own
normal-texture path needs all three.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import as_finite_array, check_int, check_positive
from labkit.bumpmap.square import SQUARE_CORNERS

__all__ = ["sphere_arrays", "square_arrays"]


def _quads(rows: int, columns: int, *, flip: bool) -> NDArray[np.int64]:
    """Return the quads of a (rows + 1) × (columns + 1) grid of points, row-major."""
    index = np.arange((rows + 1) * (columns + 1)).reshape(rows + 1, columns + 1)
    a, b = index[:-1, :-1].ravel(), index[:-1, 1:].ravel()
    c, d = index[1:, 1:].ravel(), index[1:, :-1].ravel()
    return np.c_[a, d, c, b] if flip else np.c_[a, b, c, d]


def square_arrays(cells: int = 1, offset: ArrayLike = (0.0, 0.0, 0.0)
                  ) -> dict[str, NDArray]:
    """Return the lecture's unit square in y = 0, as ``cells × cells`` quads, moved by `offset`.

    The quads wind counter-clockwise seen from +y, so they face up, as their normal
    says (``bumpMap.js`` winds them the other way; its shader never asks). Texture
    coordinates (s, t) = (x, 1 − z) of the unmoved square, normal +y, tangent +x.

    Examples
    --------
    >>> square = square_arrays()
    >>> square["polygons"].tolist(), square["tcoords"][2].tolist()
    ([[0, 3, 2, 1]], [1.0, 0.0])
    """
    cells = check_int("cells", cells, minimum=1, maximum=1024)
    offset = as_finite_array("offset", offset, ndim=1)
    if offset.shape != (3,):
        raise ValueError(f"offset must be a 3-vector; got shape {offset.shape}")
    if cells == 1:
        square = np.array(SQUARE_CORNERS, float)
        polygons = np.array([[0, 3, 2, 1]])  # counter-clockwise seen from +y
    else:
        grid = np.linspace(0.0, 1.0, cells + 1)
        x, z = np.meshgrid(grid, grid)
        square = np.c_[x.ravel(), np.zeros(x.size), z.ravel()]
        polygons = _quads(cells, cells, flip=True)
    count = len(square)
    return {"points": square + offset, "polygons": polygons,
            "normals": np.tile([0.0, 1.0, 0.0], (count, 1)),
            "tangents": np.tile([1.0, 0.0, 0.0], (count, 1)),
            "tcoords": np.c_[square[:, 0], 1.0 - square[:, 2]]}


def sphere_arrays(radius: float = 1.0, longitudes: int = 96, latitudes: int = 48
                  ) -> dict[str, NDArray]:
    """Return a latitude–longitude sphere p = r (cos v cos u, cos v sin u, sin v), z up.

    Texture coordinates s = u / 2π, t = v / π + ½ (a seam column is duplicated so s
    runs 0 → 1), normals outward, tangents along +s (east).

    Examples
    --------
    >>> sphere = sphere_arrays(2.0, 4, 2)
    >>> sphere["points"].shape, sphere["polygons"].shape
    ((15, 3), (8, 4))
    """
    radius = check_positive("radius", radius)
    longitudes = check_int("longitudes", longitudes, minimum=3)
    latitudes = check_int("latitudes", latitudes, minimum=2)
    ss, tt = np.meshgrid(np.linspace(0.0, 1.0, longitudes + 1),
                         np.linspace(0.0, 1.0, latitudes + 1))
    u, v = 2 * np.pi * ss.ravel(), np.pi * (tt.ravel() - 0.5)
    normals = np.c_[np.cos(v) * np.cos(u), np.cos(v) * np.sin(u), np.sin(v)]
    return {"points": radius * normals, "polygons": _quads(latitudes, longitudes, flip=False),
            "normals": normals,
            "tangents": np.c_[-np.sin(u), np.cos(u), np.zeros_like(u)],
            "tcoords": np.c_[ss.ravel(), tt.ravel()]}
