"""The scenes of lecture 2, bump maps: the lecture's square, VTK's normal texture, the
orange, per-vertex against per-fragment lighting, and heights from a photograph.

Every scene turns a light around the surface: ``theta`` (degrees) places it, and the
play control adds the lecture's 0.01 rad a frame on top, as ``bumpMap.js`` does with
``t += 1``. Updates only change uniforms, textures' contents or vertex colours.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np

from labkit import bumpmap
from labkit._bumpmap_reference import (
    EYE,
    FOCAL_POINT,
    HALF_HEIGHT,
    KD,
    SQUARE_FRAME,
    UP,
    light_position,
    shade_square,
    square_hit,
)
from labkit.render.controls import Control, Dropdown, Play, Slider
from labkit.render.effects import read_shader
from labkit.render.gallery import figure
from labkit.render.scene import Scene

__all__ = ["SQUARE_FRAME", "BumpSquareScene", "ImageBumpScene", "NormalTextureScene",
           "OrangeScene", "VertexFragmentScene", "light_position", "shade_square", "square_hit",
           "square_normal_map"]

RADIANS_PER_FRAME = 0.01  # bumpMap.js: light angle 0.01 t, t += 1 a frame
_DIFFERENCES = (("forward (bumpMap.js)", "forward"), ("backward (slides)", "backward"),
                ("central", "central"))
#: Where the two squares of a side-by-side scene sit, ∓ along the screen's x: 256 px of a
#: 1024-px-wide window whose half-height is 0.75, so each half is the lecture's view.
_SIDE = 0.75 * np.array([1.0, 0.0, -1.0]) / np.sqrt(2.0)


@lru_cache(maxsize=8)
def square_normal_map(difference: str = "forward") -> np.ndarray:
    """The lecture's normal texture: 256×256 RGB8 from the 257×257 raised square."""
    normals = bumpmap.height_to_normals(bumpmap.square_heights(), difference=difference)
    return bumpmap.encode_normals(normals[:256, :256])


def _square_effect(actor: Any, normal_texture: Any, height_texture: Any = None) -> Any:
    """Our bump shader on a square; without heights the emboss branch reads a flat map."""
    from labkit.render.bumpmap_textures import attach_bump_shader, grey_texture

    if height_texture is None:
        height_texture = grey_texture(np.zeros((2, 2)))
    return attach_bump_shader(actor, read_shader("bumpmap_square.frag"),
                              _square_uniforms(light_position(0.0)),
                              {"normalMap": normal_texture, "heightMap": height_texture})


def _square_uniforms(light: np.ndarray) -> dict[str, Any]:
    T, B, N = SQUARE_FRAME
    return dict(lightPositionMC=light, frameT=T, frameB=B, frameN=N, diffuseProduct=KD,
                normalScale=1.0, embossMode=0, texelSize=1.0 / 256)


def _lecture_camera(plotter: Any, *, focal_point: Any = FOCAL_POINT,
                    half_height: float = HALF_HEIGHT) -> None:
    camera = plotter.camera
    shift = np.asarray(focal_point) - np.asarray(FOCAL_POINT)
    camera.position = tuple(np.asarray(EYE) + shift)
    camera.focal_point = tuple(focal_point)
    camera.up = UP
    camera.parallel_projection = True
    camera.parallel_scale = half_height
    # the square lies well inside ortho's ±5.5 depth range; VTK needs a positive near
    camera.clipping_range = (0.01, 5.5 + float(np.linalg.norm(np.subtract(EYE, FOCAL_POINT))))
    plotter.camera_set = True


class _TurningLight(Scene):
    """Shared controls and the light angle: ``theta`` plus 0.01 rad a played frame."""

    lighting = None

    def _light_controls(self, theta: float = 0.0) -> list[Control]:
        return [Play("frame", 0, 100_000, 0, interval_ms=40, description="play"),
                Slider("theta", 0.0, 360.0, theta, step=0.5, description="light angle θ (°)")]

    def _angle(self, theta: float, frame: int) -> float:
        seen = getattr(self, "_frame_seen", 0)
        self._spin = getattr(self, "_spin", 0.0) + RADIANS_PER_FRAME * max(0, frame - seen)
        self._frame_seen = frame
        return float(np.radians(theta)) + self._spin


class BumpSquareScene(_TurningLight):
    """The lecture's ``bumpMap`` demo: one square, per-fragment diffuse in tangent space.

    Parameters: ``theta`` (degrees; the light is at (5.5 sin θ, 2, 5.5 cos θ)),
    ``frame`` (the play control) and ``difference`` (how the normals were computed).
    """

    def controls(self) -> list[Control]:
        return [*self._light_controls(),
                Dropdown("difference", _DIFFERENCES, "forward", description="differences")]

    def build(self, plotter: Any) -> None:
        from labkit.render.bumpmap_textures import rgb_texture, square_mesh

        self.textures = {name: rgb_texture(square_normal_map(name)) for _, name in _DIFFERENCES}
        actor = plotter.add_mesh(square_mesh(), color="white")
        self.effect = _square_effect(actor, self.textures["forward"])
        self._shown = "forward"
        _lecture_camera(plotter)

    def cpu_reference(self, **changes: Any) -> np.ndarray:
        """The frame these parameters give, computed in numpy (no GPU): what
        :meth:`render` must match. Played frames count as in the last render."""
        params = {**self.params, **changes}
        angle = float(np.radians(params["theta"])) + getattr(self, "_spin", 0.0)
        return shade_square(square_normal_map(params["difference"]), light_position(angle),
                            size=self.size[1])

    def update(self, *, theta: float, frame: int, difference: str, **_: Any) -> None:
        self.light = light_position(self._angle(theta, frame))
        self.effect.set_uniforms(lightPositionMC=self.light)
        if difference != self._shown:
            self.effect.set_texture("normalMap", self.textures[difference])
            self._shown = difference


class NormalTextureScene(_TurningLight):
    """Our GLSL bump shader (left) and VTK's built-in normal texture (right), same map.

    VTK's path needs point normals and tangents on the mesh (``square_mesh`` has both)
    and Phong interpolation; its light is a positional VTK light at the same place
    relative to its square.
    """

    size = (1024, 512)

    def controls(self) -> list[Control]:
        return self._light_controls(theta=30.0)

    def build(self, plotter: Any) -> None:
        import pyvista as pv

        from labkit.render.bumpmap_textures import rgb_texture, square_mesh

        texture = rgb_texture(square_normal_map("forward"))
        ours = plotter.add_mesh(square_mesh(offset=-_SIDE), color="white")
        self.effect = _square_effect(ours, texture)
        theirs = plotter.add_mesh(square_mesh(offset=_SIDE), color="white", ambient=0.0,
                                  diffuse=KD, specular=0.0, interpolation="phong")
        theirs.GetProperty().SetNormalTexture(texture)
        self.vtk_light = pv.Light(light_type="scene light", positional=True, cone_angle=180,
                                  intensity=1.0)
        plotter.add_light(self.vtk_light)
        _lecture_camera(plotter)

    def update(self, *, theta: float, frame: int, **_: Any) -> None:
        light = light_position(self._angle(theta, frame))
        # the meshes are the unit square moved by ∓_SIDE: model coordinates include it
        self.effect.set_uniforms(lightPositionMC=light - _SIDE)
        self.vtk_light.position = tuple(light + _SIDE)
        self.vtk_light.focal_point = tuple(np.asarray(FOCAL_POINT) + _SIDE)


@lru_cache(maxsize=4)
def _orange_maps(strength: float) -> tuple[np.ndarray, np.ndarray]:
    heights = bumpmap.orange_heights((256, 512), count=900, radius=0.055, seed=2)
    normals = bumpmap.sphere_normal_map(heights, strength=strength)
    return normals, bumpmap.encode_normals(normals)


_ORANGE = np.array([1.0, 0.55, 0.1])
_ORANGE_AMBIENT, _ORANGE_DIFFUSE = 0.15, 0.85
_ORANGE_STRENGTH = 0.012


def _orange_light(angle: float) -> np.ndarray:
    return np.array([4.0 * np.sin(angle), -4.0 * np.cos(angle), 1.5])


def _bake_orange(normals: np.ndarray, light: np.ndarray) -> np.ndarray:
    """The texture-of-shading: the orange's colours for one light, as RGB8 texels."""
    height, width = normals.shape[:2]
    u = 2 * np.pi * (np.arange(width) + 0.5) / width
    v = np.pi * ((np.arange(height) + 0.5) / height - 0.5)
    p, p_u, p_v = bumpmap.sphere_patch(*np.meshgrid(u, v))
    frame = bumpmap.tangent_frame(p_u, p_v)
    world = np.einsum("...ji,...j->...i", frame, normals)  # tangent → world: frameᵀ n
    to_light = light - p
    to_light /= np.linalg.norm(to_light, axis=-1, keepdims=True)
    kd = np.maximum(np.sum(world * to_light, axis=-1), 0.0)
    colour = _ORANGE * (_ORANGE_AMBIENT + _ORANGE_DIFFUSE * kd)[..., None]
    return np.round(255 * np.clip(colour, 0, 1)).astype(np.uint8)


class OrangeScene(_TurningLight):
    """The slides' orange: a dimple normal map (left) against the same dimples' shading
    baked into a colour texture for a light at ``baked_at`` degrees (right).

    While the light turns the bump-mapped orange follows it; the baked one keeps its
    old shadows: "will not be correct if we move viewer or light".
    """

    size = (1024, 512)

    def controls(self) -> list[Control]:
        return [*self._light_controls(theta=0.0),
                Slider("baked_at", 0.0, 360.0, 0.0, step=5.0, description="baked for θ (°)")]

    def build(self, plotter: Any) -> None:
        from labkit.render.bumpmap_textures import attach_bump_shader, rgb_texture, sphere_mesh

        normals, encoded = _orange_maps(_ORANGE_STRENGTH)
        self.normals = normals
        # 96×48 quads leave the outline within 0.2 px of a circle at this zoom; the
        # dimples come from the texture, not the mesh
        sphere = sphere_mesh(1.0, 96, 48)
        bumped = plotter.add_mesh(sphere, color="white")
        bumped.position = (-1.15, 0.0, 0.0)
        self.effect = attach_bump_shader(
            bumped, read_shader("bumpmap_sphere.frag"),
            dict(lightPositionMC=_orange_light(0.0), baseColor=_ORANGE,
                 ambientLevel=_ORANGE_AMBIENT, diffuseLevel=_ORANGE_DIFFUSE),
            {"normalMap": rgb_texture(encoded, interpolate=True)})
        self.baked_texture = rgb_texture(_bake_orange(normals, _orange_light(0.0)),
                                         interpolate=True)
        baked = plotter.add_mesh(sphere.copy(), texture=self.baked_texture, lighting=False)
        baked.position = (1.15, 0.0, 0.0)
        for actor in (bumped, baked):  # closed surfaces: skip the back half (2× faster)
            actor.GetProperty().BackfaceCullingOn()
        self._baked_at = 0.0
        camera = plotter.camera
        camera.position, camera.focal_point, camera.up = (0, -8, 1.6), (0, 0, 0), (0, 0, 1)
        camera.parallel_projection = True
        camera.parallel_scale = 1.2
        camera.clipping_range = (1.0, 20.0)
        plotter.camera_set = True

    def update(self, *, theta: float, frame: int, baked_at: float, **_: Any) -> None:
        self.effect.set_uniforms(lightPositionMC=_orange_light(self._angle(theta, frame)))
        if baked_at != self._baked_at:
            from vtkmodules.util.numpy_support import vtk_to_numpy

            baked = _bake_orange(self.normals, _orange_light(np.radians(baked_at)))
            image = self.baked_texture.GetInput()
            pixels = vtk_to_numpy(image.GetPointData().GetScalars())
            pixels[:] = baked.reshape(-1, 3)  # rows already run along +t in VTK's image
            image.Modified()
            self._baked_at = baked_at


class VertexFragmentScene(_TurningLight):
    """The same bump lit per vertex (left: shaded at the mesh's vertices on the CPU and
    interpolated, Gouraud) and per fragment (right: our bump shader).

    With the lecture's single polygon (``cells`` = 1) the per-vertex square shows no
    bump at all; only when the triangles shrink to the texels does it catch up.
    """

    size = (1024, 512)

    def controls(self) -> list[Control]:
        return [*self._light_controls(theta=300.0),
                Dropdown("cells", (1, 16, 64, 256), 64, description="cells per side")]

    def build(self, plotter: Any) -> None:
        from labkit.render.bumpmap_textures import rgb_texture, square_mesh

        encoded = square_normal_map("forward")
        self.normals = bumpmap.decode_normals(encoded)
        self.meshes: dict[int, Any] = {}
        self.actors: dict[int, Any] = {}
        for cells in (1, 16, 64, 256):
            mesh = square_mesh(cells, offset=-_SIDE)
            mesh.point_data["colours"] = np.zeros((mesh.n_points, 3), np.uint8)
            actor = plotter.add_mesh(mesh, scalars="colours", rgb=True, lighting=False,
                                     interpolate_before_map=False)
            actor.visibility = False
            self.meshes[cells], self.actors[cells] = mesh, actor
        fragment = plotter.add_mesh(square_mesh(offset=_SIDE), color="white")
        self.effect = _square_effect(fragment, rgb_texture(encoded))
        _lecture_camera(plotter)

    def update(self, *, theta: float, frame: int, cells: int, **_: Any) -> None:
        light = light_position(self._angle(theta, frame))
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


class ImageBumpScene(_TurningLight):
    """Heights from a scikit-image sample photograph on the lecture's square.

    ``strength`` scales the heights — in the shader, by scaling the decoded normal's x
    and y, which is exact: normalize(k n_x, k n_y, n_z) is the normal of k·d. ``mode``
    shows the bump-mapped square or the emboss of the same heights (two texture reads
    a texel apart, towards the light, with gain 4 × strength).
    """

    def controls(self) -> list[Control]:
        return [*self._light_controls(theta=45.0),
                Slider("strength", 0.0, 4.0, 1.0, step=0.05, description="strength"),
                Dropdown("image", bumpmap.IMAGE_NAMES, "brick", description="image"),
                Dropdown("mode", ("bump map", "emboss"), "bump map", description="show")]

    #: heights are scaled so strength 1 gives slopes up to about 45° on most images
    height_scale = 24.0

    def build(self, plotter: Any) -> None:
        from labkit.render.bumpmap_textures import square_mesh

        self._textures: dict[str, tuple[Any, Any]] = {}
        normal, height = self._maps("brick")
        actor = plotter.add_mesh(square_mesh(), color="white")
        self.effect = _square_effect(actor, normal, height)
        self._image = "brick"
        _lecture_camera(plotter)

    def _maps(self, name: str) -> tuple[Any, Any]:
        """The normal and height textures of one image, made once per scene."""
        from labkit.render.bumpmap_textures import grey_texture, rgb_texture

        if name not in self._textures:
            heights = bumpmap.image_heights(name, size=256)
            normals = bumpmap.height_to_normals(self.height_scale * heights, 1.0,
                                                difference="central")
            self._textures[name] = (rgb_texture(bumpmap.encode_normals(normals),
                                                interpolate=True),
                                    grey_texture(heights, interpolate=True))
        return self._textures[name]

    def update(self, *, theta: float, frame: int, strength: float, image: str, mode: str,
               **_: Any) -> None:
        if image != self._image:
            normal, height = self._maps(image)
            self.effect.set_texture("normalMap", normal).set_texture("heightMap", height)
            self._image = image
        emboss = mode == "emboss"
        self.effect.set_uniforms(lightPositionMC=light_position(self._angle(theta, frame)),
                                 normalScale=float(strength) * (4.0 if emboss else 1.0),
                                 embossMode=int(emboss))


# -- gallery ---------------------------------------------------------------------------
@figure("bump_square.png", lecture="02",
        description="bumpMap: the raised square on one polygon, light at θ = 60°")
def _bump_square() -> np.ndarray:
    with BumpSquareScene() as scene:
        return scene.render(theta=60.0)


@figure("bump_orange.png", lecture="02",
        description="the orange: dimples as a normal map on a sphere, light at θ = 40°")
def _bump_orange() -> np.ndarray:
    with OrangeScene() as scene:
        return scene.render(theta=40.0)[:, :512]


@figure("bump_baked_vs_bump.png", lecture="02",
        description="bump map (left) vs shading baked for θ = 0 (right), light moved to 90°")
def _bump_baked_vs_bump() -> np.ndarray:
    with OrangeScene() as scene:
        return scene.render(theta=90.0, baked_at=0.0)


@figure("bump_vertex_vs_fragment.png", lecture="02",
        description="per-vertex (left, 16×16 cells) vs per-fragment (right) lighting")
def _bump_vertex_vs_fragment() -> np.ndarray:
    with VertexFragmentScene() as scene:
        return scene.render(cells=16)


@figure("bump_normal_texture.png", lecture="02",
        description="our GLSL bump shader (left) and VTK's normal texture (right)")
def _bump_normal_texture() -> np.ndarray:
    with NormalTextureScene() as scene:
        return scene.render()
