"""The lecture's square: the ``bumpMap`` demo and two comparisons on it.

Per-vertex against per-fragment lighting, and our shader beside VTK's own normal
texture.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from labkit import bumpmap
from labkit.bumpmap.meshes import square_arrays
from labkit.bumpmap.square import (
    FOCAL_POINT,
    KD,
    LECTURE_CAMERA,
    SQUARE_FRAME,
    coded_normal_map,
    light_position,
    shade_square,
    square_normal_map,
)
from labkit.render.bumpmap.common import (
    _DIFFERENCES,
    _SIDE,
    _square_effect,
    _TurningLight,
)
from labkit.render.controls import Control, Dropdown, Toggle
from labkit.render.plotter import place_camera
from labkit.render.textures import texture

__all__ = ["BumpSquareScene", "NormalTextureScene", "VertexFragmentScene"]


class BumpSquareScene(_TurningLight):
    """The lecture's ``bumpMap`` demo: one square, per-fragment diffuse in tangent space.

    Parameters: ``theta`` (degrees; the light is at (5.5 sin θ, 2, 5.5 cos θ)),
    ``frame`` (the play control), ``difference`` (how the normals were computed) and
    ``as_coded``: the texture exactly as ``bumpMap.js`` lays it out, which shades the
    raised square as a sunken one (:func:`coded_normal_map`).
    """

    def controls(self) -> list[Control]:
        """Return the turning light, the differences' menu and the as-coded toggle."""
        return [*self._light_controls(),
                Dropdown("difference", _DIFFERENCES, "forward", description="differences"),
                Toggle("as_coded", False,
                       description="as coded (bumpMap.js's texture layout: a sunken square)")]

    def normal_map(self, difference: str, as_coded: bool) -> np.ndarray:
        """Return the 256×256 RGB8 normal texture these parameters shade with."""
        return coded_normal_map() if as_coded else square_normal_map(difference)

    def build(self, plotter: Any) -> None:
        """Add the square with our bump shader and a texture for every choice of map."""
        from labkit.render.bumpmap.gpu import triangle_mesh

        self.textures = {name: texture(square_normal_map(name), origin="lower")
                         for _, name in _DIFFERENCES}
        self.textures["as coded"] = texture(coded_normal_map(), origin="lower")
        actor = plotter.add_mesh(triangle_mesh(square_arrays()), color="white")
        self.effect = _square_effect(actor, self.textures["forward"])
        self._shown = "forward"
        place_camera(plotter, **LECTURE_CAMERA)

    def cpu_render(self, **changes: Any) -> np.ndarray:
        """Return the frame for the current parameters computed in numpy (no GPU).

        It is what :meth:`render` must match.
        """
        self.set(**changes)
        p = self.params
        return shade_square(self.normal_map(p["difference"], p["as_coded"]),
                            light_position(self._angle(**p)), size=self.size[1])

    def update(self, *, theta: float, difference: str, as_coded: bool, **_: Any) -> None:
        """Move the light and show the chosen normal map."""
        self.light = light_position(self._angle(theta))
        self.effect.set_uniforms(lightPositionMC=self.light)
        shown = "as coded" if as_coded else difference
        if shown != self._shown:
            self.effect.set_texture("normalMap", self.textures[shown])
            self._shown = shown


class VertexFragmentScene(_TurningLight):
    """The same bump lit per vertex (left) and per fragment (right).

    Left, shaded at the mesh's vertices on the CPU and interpolated (Gouraud); right,
    our bump shader.

    With the lecture's single polygon (``cells`` = 1) the per-vertex square shows no
    bump at all; only when the triangles shrink to the texels does it catch up.
    """

    size = (1024, 512)

    def controls(self) -> list[Control]:
        """Return the turning light and the per-vertex square's cells per side."""
        return [*self._light_controls(theta=300.0),
                Dropdown("cells", (1, 16, 64, 256), 64, description="cells per side")]

    def build(self, plotter: Any) -> None:
        """Add a per-vertex square for every cell count, and the per-fragment square."""
        from labkit.render.bumpmap.gpu import triangle_mesh

        encoded = square_normal_map("forward")
        self.normals = bumpmap.decode_normals(encoded)
        self.meshes: dict[int, Any] = {}
        self.actors: dict[int, Any] = {}
        for cells in (1, 16, 64, 256):
            mesh = triangle_mesh(square_arrays(cells, offset=-_SIDE))
            mesh.point_data["colours"] = np.zeros((mesh.n_points, 3), np.uint8)
            actor = plotter.add_mesh(mesh, scalars="colours", rgb=True, lighting=False,
                                     interpolate_before_map=False)
            actor.visibility = False
            self.meshes[cells], self.actors[cells] = mesh, actor
        fragment = plotter.add_mesh(triangle_mesh(square_arrays(offset=_SIDE)), color="white")
        self.effect = _square_effect(fragment, texture(encoded, origin="lower"))
        place_camera(plotter, **LECTURE_CAMERA)

    def update(self, *, theta: float, frame: int, cells: int, **_: Any) -> None:
        """Move the light; shade the chosen per-vertex square's vertices on the CPU."""
        light = light_position(self._angle(theta))
        # the fragment-lit square's model coordinates are the unit square moved by +_SIDE
        self.effect.set_uniforms(lightPositionMC=light + _SIDE)
        for count, actor in self.actors.items():
            actor.visibility = count == cells
        mesh = self.meshes[cells]
        square = mesh.points + _SIDE
        tcoords = np.asarray(mesh.active_texture_coordinates)
        size = self.normals.shape[0]
        col = np.clip((tcoords[:, 0] * size).astype(int), 0, size - 1)
        row = np.clip((tcoords[:, 1] * size).astype(int), 0, size - 1)
        L = (light - square) @ SQUARE_FRAME.T
        grey = bumpmap.diffuse_tangent_space(self.normals[row, col], L, kd=KD)
        mesh.point_data["colours"][:] = np.round(255 * grey)[:, None].astype(np.uint8)
        mesh.Modified()


class NormalTextureScene(_TurningLight):
    """Our GLSL bump shader (left) and VTK's built-in normal texture (right), same map.

    VTK's path needs point normals and tangents on the mesh (``square_arrays`` has both)
    and Phong interpolation; its light is a positional VTK light at the same place
    relative to its square.
    """

    size = (1024, 512)

    def controls(self) -> list[Control]:
        """Return the turning light."""
        return self._light_controls(theta=30.0)

    def build(self, plotter: Any) -> None:
        """Add our square, VTK's normal-textured square and its positional light."""
        import pyvista as pv

        from labkit.render.bumpmap.gpu import triangle_mesh

        normal_map = texture(square_normal_map("forward"), origin="lower")
        ours = plotter.add_mesh(triangle_mesh(square_arrays(offset=-_SIDE)), color="white")
        self.effect = _square_effect(ours, normal_map)
        theirs = plotter.add_mesh(triangle_mesh(square_arrays(offset=_SIDE)), color="white",
                                  ambient=0.0, diffuse=KD, specular=0.0, interpolation="phong")
        theirs.GetProperty().SetNormalTexture(normal_map)
        self.vtk_light = pv.Light(light_type="scene light", positional=True, cone_angle=180,
                                  intensity=1.0)
        plotter.add_light(self.vtk_light)
        place_camera(plotter, **LECTURE_CAMERA)

    def update(self, *, theta: float, frame: int, **_: Any) -> None:
        """Move our shader's light and VTK's to the same place relative to each square."""
        light = light_position(self._angle(theta))
        # the meshes are the unit square moved by ∓_SIDE: model coordinates include it
        self.effect.set_uniforms(lightPositionMC=light - _SIDE)
        self.vtk_light.position = tuple(light + _SIDE)
        self.vtk_light.focal_point = tuple(np.asarray(FOCAL_POINT) + _SIDE)
