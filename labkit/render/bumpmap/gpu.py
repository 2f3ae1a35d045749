"""Meshes, textures and shader plumbing for the bump-map scenes (lecture 2).

Texture convention, the same as :mod:`labkit.bumpmap`: row 0 of an array is t = 0 and
rows run along +t, columns along +s. The meshes carry texture coordinates, normals and
tangents (T along +s), which VTK's own normal-texture path needs.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from labkit._validation import as_finite_array, check_int
from labkit.bumpmap.reference import SQUARE_CORNERS

__all__ = ["attach_bump_shader", "grey_texture", "rgb_texture", "sphere_mesh", "square_mesh"]

# The fragment shaders read the fragment's model position; VTK's templates do not pass
# it, so these replacements add one varying.
_VS_DEC = "//VTK::PositionVC::Dec\nout vec3 bumpPositionMC;\n"
_VS_IMPL = "//VTK::PositionVC::Impl\n  bumpPositionMC = vertexMC.xyz;\n"
_FS_DEC = "//VTK::PositionVC::Dec\nin vec3 bumpPositionMC;\n"


def rgb_texture(rgb: ArrayLike, *, interpolate: bool = False) -> Any:
    """A ``pyvista.Texture`` of an (H, W, 3) uint8 array with row 0 at t = 0.

    Nearest-texel lookups by default (as ``bumpMap.js``: ``gl.NEAREST``), no mipmaps.
    """
    import pyvista as pv

    array = np.asarray(rgb)
    if array.dtype != np.uint8 or array.ndim != 3 or array.shape[2] != 3:
        raise ValueError(f"rgb must be an (H, W, 3) uint8 array; got {array.dtype} of shape "
                         f"{array.shape}")
    # pyvista.Texture treats an array as a picture (top row first) and flips it
    texture = pv.Texture(np.ascontiguousarray(array[::-1]))
    texture.SetInterpolate(bool(interpolate))
    texture.MipmapOff()
    texture.SetRepeat(False)
    texture.SetEdgeClamp(True)
    return texture


def grey_texture(values: ArrayLike, *, interpolate: bool = False) -> Any:
    """A texture of values in [0, 1], ``(H, W)``, stored as grey RGB8."""
    values = as_finite_array("values", values, ndim=2)
    grey = np.round(255 * np.clip(values, 0.0, 1.0)).astype(np.uint8)
    return rgb_texture(np.repeat(grey[..., None], 3, axis=-1), interpolate=interpolate)


def _with_tangents(mesh: Any, normals: np.ndarray, tangents: np.ndarray) -> Any:
    # float32: VTK's normal-texture path ignores float64 tangents (silently)
    mesh.point_data["Normals"] = np.asarray(normals, np.float32)
    mesh.point_data["Tangents"] = np.asarray(tangents, np.float32)
    data = mesh.GetPointData()
    data.SetNormals(data.GetArray("Normals"))
    data.SetTangents(data.GetArray("Tangents"))
    return mesh


def square_mesh(cells: int = 1, offset: ArrayLike = (0.0, 0.0, 0.0)) -> Any:
    """The lecture's unit square in y = 0, as ``cells × cells`` quads split in triangles.

    The triangles wind counter-clockwise seen from +y, so they face up, as their normal
    says (``bumpMap.js`` winds them the other way; its shader never asks). Texture
    coordinates (s, t) = (x, 1 − z), normal +y, tangent +x; moved by `offset`
    (the texture coordinates stay those of the unmoved square).
    """
    import pyvista as pv

    cells = check_int("cells", cells, minimum=1, maximum=1024)
    offset = as_finite_array("offset", offset, ndim=1)
    if cells == 1:
        points = np.array(SQUARE_CORNERS, float)
        faces = np.array([4, 0, 3, 2, 1])  # counter-clockwise seen from +y
    else:
        grid = np.linspace(0.0, 1.0, cells + 1)
        x, z = np.meshgrid(grid, grid)
        points = np.c_[x.ravel(), np.zeros(x.size), z.ravel()]
        index = np.arange(x.size).reshape(x.shape)
        a, b = index[:-1, :-1].ravel(), index[:-1, 1:].ravel()
        c, d = index[1:, 1:].ravel(), index[1:, :-1].ravel()
        faces = np.c_[np.full(a.size, 4), a, d, c, b].ravel()
    mesh = pv.PolyData(points + offset, faces=faces).triangulate()
    square = mesh.points - offset
    mesh.active_texture_coordinates = np.c_[square[:, 0], 1.0 - square[:, 2]]
    count = mesh.n_points
    return _with_tangents(mesh, np.tile([0.0, 1.0, 0.0], (count, 1)),
                          np.tile([1.0, 0.0, 0.0], (count, 1)))


def sphere_mesh(radius: float = 1.0, longitudes: int = 96, latitudes: int = 48) -> Any:
    """A latitude–longitude sphere p = r (cos v cos u, cos v sin u, sin v), z up.

    Texture coordinates s = u / 2π, t = v / π + ½ (a seam column is duplicated so s
    runs 0 → 1), normals outward, tangents along +s (east).
    """
    import pyvista as pv

    longitudes = check_int("longitudes", longitudes, minimum=3)
    latitudes = check_int("latitudes", latitudes, minimum=2)
    s = np.linspace(0.0, 1.0, longitudes + 1)
    t = np.linspace(0.0, 1.0, latitudes + 1)
    ss, tt = np.meshgrid(s, t)
    u, v = 2 * np.pi * ss.ravel(), np.pi * (tt.ravel() - 0.5)
    normals = np.c_[np.cos(v) * np.cos(u), np.cos(v) * np.sin(u), np.sin(v)]
    tangents = np.c_[-np.sin(u), np.cos(u), np.zeros_like(u)]
    index = np.arange(ss.size).reshape(ss.shape)
    a, b = index[:-1, :-1].ravel(), index[:-1, 1:].ravel()
    c, d = index[1:, 1:].ravel(), index[1:, :-1].ravel()
    faces = np.c_[np.full(a.size, 4), a, b, c, d].ravel()
    mesh = pv.PolyData(radius * normals, faces=faces)
    mesh.active_texture_coordinates = np.c_[ss.ravel(), tt.ravel()]
    mesh = _with_tangents(mesh, normals, tangents).triangulate()
    data = mesh.GetPointData()  # triangulate keeps the arrays; make them active again
    data.SetNormals(data.GetArray("Normals"))
    data.SetTangents(data.GetArray("Tangents"))
    return mesh


def attach_bump_shader(actor: Any, fragment: str, uniforms: dict[str, Any],
                       textures: dict[str, Any]) -> Any:
    """Give `actor` one of the bump fragment shaders; returns its GLSLEffect."""
    from labkit.render.effects import GLSLEffect

    effect = GLSLEffect(actor, replacements=[
        dict(stage="vertex", tag="//VTK::PositionVC::Dec", code=_VS_DEC),
        dict(stage="vertex", tag="//VTK::PositionVC::Impl", code=_VS_IMPL),
        dict(stage="fragment", tag="//VTK::PositionVC::Dec", code=_FS_DEC),
        dict(stage="fragment", tag="//VTK::Light::Impl", code=fragment),
        # VTK would modulate our colour by its textures afterwards: nothing to do there
        dict(stage="fragment", tag="//VTK::TCoord::Impl", code=""),
    ], uniforms=uniforms)
    for name, texture in textures.items():
        effect.set_texture(name, texture)
    return effect
