"""The slides' orange: a dimple normal map against the same dimples baked into a photo.

The photo is a colour texture holding the dimples' shading under one light.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np

from labkit import bumpmap
from labkit.bumpmap.meshes import sphere_arrays
from labkit.render.bumpmap.common import _TurningLight
from labkit.render.controls import Control, Slider
from labkit.render.effects import read_shader
from labkit.render.plotter import place_camera
from labkit.render.textures import replace_texels, texture

__all__ = ["OrangeScene"]


@lru_cache(maxsize=4)
def _orange_maps(strength: float) -> tuple[np.ndarray, np.ndarray]:
    # 900 dart-thrown dimples and their normals are slow to make: made once, then read
    # from labkit's cache
    from labkit.bumpmap import core, surfaces
    from labkit.render._cache import cached_array, kept_arrays

    def make() -> tuple[np.ndarray, np.ndarray]:
        heights = cached_array("orange_heights((256, 512), count=900, radius=0.055, seed=2)",
                               lambda: bumpmap.orange_heights((256, 512), count=900,
                                                              radius=0.055, seed=2),
                               code=(surfaces.orange_heights,))
        normals = bumpmap.sphere_normal_map(heights, strength=strength)
        return normals, bumpmap.encode_normals(normals)

    normals, encoded = kept_arrays(f"orange normals, strength={float(strength)!r}", make,
                                   code=(core, surfaces))
    return normals, encoded


_ORANGE = np.array([1.0, 0.55, 0.1])
_ORANGE_AMBIENT, _ORANGE_DIFFUSE = 0.15, 0.85
_ORANGE_STRENGTH = 0.012


def _orange_light(angle: float) -> np.ndarray:
    return np.array([4.0 * np.sin(angle), -4.0 * np.cos(angle), 1.5])


def _bake_orange(normals: np.ndarray, light: np.ndarray,
                 surface: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
                 ) -> np.ndarray:
    """Return a photograph of the dimpled peel taken with the light at `light`.

    The texels are RGB8 holding half the colour (see ``bumpmap_photo.frag``).

    The photo is the orange's colour times the dimples' shading relative to the smooth
    sphere's under that light: lit by the same light on a smooth sphere it gives exactly
    the bump-mapped picture; lit by any other, the smooth shading is right and the
    dimples' light and shade stay where they were. `surface` is :func:`_orange_surface`
    of `normals`, when the caller keeps it.
    """
    p, world, smooth = _orange_surface(normals) if surface is None else surface
    to_light = light - p
    to_light /= np.sqrt(np.einsum("...i,...i->...", to_light, to_light))[..., None]
    bumped = np.maximum(np.einsum("...i,...i->...", world, to_light), 0.0)
    plain = np.maximum(np.einsum("...i,...i->...", smooth, to_light), 0.0)
    ratio = (_ORANGE_AMBIENT + _ORANGE_DIFFUSE * bumped) / (
        _ORANGE_AMBIENT + _ORANGE_DIFFUSE * plain)
    photo = np.multiply.outer(ratio, 255 * _ORANGE / 2)
    return np.round(np.clip(photo, 0, 255)).astype(np.uint8)


def _orange_surface(normals: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return each texel's point, dimpled normal and smooth normal on the sphere.

    The dimpled normal is in world space, the smooth one the sphere's unit normal; no
    light yet.
    """
    height, width = normals.shape[:2]
    u = 2 * np.pi * (np.arange(width) + 0.5) / width
    v = np.pi * ((np.arange(height) + 0.5) / height - 0.5)
    p, p_u, p_v = bumpmap.sphere_patch(*np.meshgrid(u, v))
    frame = bumpmap.tangent_frame(p_u, p_v)
    world = np.einsum("...ji,...j->...i", frame, normals)  # tangent → world: frameᵀ n
    return p, world, p / np.linalg.norm(p, axis=-1, keepdims=True)


class OrangeScene(_TurningLight):
    """The slides' orange: a dimple normal map against a photograph of the dimples.

    Left, the normal map; right, a photograph of the same dimpled peel, taken with the
    light at ``baked_at`` degrees, on a lit sphere.

    Both spheres are lit by the same turning light, so on both the terminator moves. On
    the left every dimple follows the light; on the right the dimples keep the light and
    shade of the photograph: "will not be correct if we move viewer or light". At
    ``theta == baked_at`` the two agree.
    """

    size = (1024, 512)

    def controls(self) -> list[Control]:
        """Return the turning light and the angle the photo was taken at."""
        return [*self._light_controls(theta=0.0),
                Slider("baked_at", 0.0, 360.0, 0.0, step=5.0, description="baked for θ (°)")]

    def build(self, plotter: Any) -> None:
        """Add the bump-mapped sphere and the photographed one, each with its shader."""
        from labkit.render.bumpmap.gpu import attach_bump_shader, triangle_mesh

        normals, encoded = _orange_maps(_ORANGE_STRENGTH)
        self.normals = normals
        self._surface = _orange_surface(normals)
        # 96×48 quads leave the outline within 0.2 px of a circle at this zoom; the
        # dimples come from the texture, not the mesh
        sphere = triangle_mesh(sphere_arrays(1.0, 96, 48))
        bumped = plotter.add_mesh(sphere, color="white")
        bumped.position = (-1.15, 0.0, 0.0)
        self.effect = attach_bump_shader(
            bumped, read_shader("bumpmap_sphere.frag"),
            dict(lightPositionMC=_orange_light(0.0), baseColor=_ORANGE,
                 ambientLevel=_ORANGE_AMBIENT, diffuseLevel=_ORANGE_DIFFUSE),
            {"normalMap": texture(encoded, origin="lower", interpolate=True)})
        self.baked_texture = texture(_bake_orange(normals, _orange_light(0.0), self._surface),
                                     origin="lower", interpolate=True)
        baked = plotter.add_mesh(sphere.copy(), color="white")
        baked.position = (1.15, 0.0, 0.0)
        self.photo_effect = attach_bump_shader(
            baked, read_shader("bumpmap_photo.frag"),
            dict(lightPositionMC=_orange_light(0.0), ambientLevel=_ORANGE_AMBIENT,
                 diffuseLevel=_ORANGE_DIFFUSE),
            {"photoMap": self.baked_texture})
        for actor in (bumped, baked):  # closed surfaces: skip the back half
            actor.GetProperty().BackfaceCullingOn()
        self._baked_at = (0.0, 1)  # (baked_at, texel step) of the photo in the texture
        place_camera(plotter, (0, -8, 1.6), up=(0, 0, 1), ortho=1.2, clipping=(1.0, 20.0))

    def update(self, *, theta: float, frame: int, baked_at: float, **_: Any) -> None:
        """Move the light on both spheres; take the photo again if `baked_at` moved."""
        light = _orange_light(self._angle(theta))
        self.effect.set_uniforms(lightPositionMC=light)
        self.photo_effect.set_uniforms(lightPositionMC=light)
        # a preview's photo is baked from every other texel (a quarter of the work)
        step = 2 if self.drawing_scale > 1 else 1
        if (baked_at, step) != self._baked_at:
            normals, surface = self.normals, self._surface
            if step > 1:
                p, world, smooth = surface
                normals, surface = normals[::step, ::step], (
                    p[::step, ::step], world[::step, ::step], smooth[::step, ::step])
            baked = _bake_orange(normals, _orange_light(np.radians(baked_at)), surface)
            replace_texels(self.baked_texture, baked, origin="lower")
            self._baked_at = (baked_at, step)
