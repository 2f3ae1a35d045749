"""GL plumbing for the bump-map scenes (lecture 2): the bump shaders, meshes, heights.

Texture convention, the same as :mod:`labkit.bumpmap`: row 0 of an array is t = 0 and
rows run along +t, columns along +s (``origin="lower"`` for
:func:`labkit.render.textures.texture`). The meshes are :mod:`labkit.bumpmap.meshes`'s
arrays, which carry the texture coordinates, normals and tangents VTK's own
normal-texture path needs.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from labkit._validation import as_finite_array
from labkit.render.meshes import polydata
from labkit.render.textures import texture

__all__ = ["attach_bump_shader", "grey_texture", "triangle_mesh"]

# The fragment shaders read the fragment's model position; VTK's templates do not pass
# it, so these replacements add one varying.
_VS_DEC = "//VTK::PositionVC::Dec\nout vec3 bumpPositionMC;\n"
_VS_IMPL = "//VTK::PositionVC::Impl\n  bumpPositionMC = vertexMC.xyz;\n"
_FS_DEC = "//VTK::PositionVC::Dec\nin vec3 bumpPositionMC;\n"


def grey_texture(values: ArrayLike, *, interpolate: bool = False) -> Any:
    """Return a texture of values in [0, 1], ``(H, W)`` with row 0 at t = 0, as grey RGB8."""
    values = as_finite_array("values", values, ndim=2)
    grey = np.round(255 * np.clip(values, 0.0, 1.0)).astype(np.uint8)
    return texture(np.repeat(grey[..., None], 3, axis=-1), origin="lower",
                   interpolate=interpolate)


def triangle_mesh(arrays: dict[str, np.ndarray]) -> Any:
    """Return a ``pyvista.PolyData`` of triangles from the quads of a bump-map mesh.

    `arrays` is :func:`labkit.bumpmap.square_arrays` or
    :func:`labkit.bumpmap.sphere_arrays`; the normals and tangents are made active (the
    normal-texture path reads both).
    """
    mesh = polydata(**arrays).triangulate()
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
    for name, sampler in textures.items():
        effect.set_texture(name, sampler)
    return effect
