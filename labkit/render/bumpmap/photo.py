"""Heights from a photograph (scikit-image's samples) on the lecture's square, and emboss."""

from __future__ import annotations

from typing import Any

import numpy as np

from labkit import bumpmap
from labkit.bumpmap.meshes import square_arrays
from labkit.bumpmap.square import LECTURE_CAMERA, light_position
from labkit.render.bumpmap.common import _square_effect, _TurningLight
from labkit.render.controls import Control, Dropdown, Slider
from labkit.render.plotter import place_camera
from labkit.render.textures import texture

__all__ = ["ImageBumpScene"]


class ImageBumpScene(_TurningLight):
    """Heights from a scikit-image sample photograph on the lecture's square.

    ``strength`` scales the heights — in the shader, by scaling the decoded normal's x
    and y, which is exact: normalize(k n_x, k n_y, n_z) is the normal of k·d. ``mode``
    shows the bump-mapped square or the emboss of the same heights (two texture reads
    a texel apart, towards the light, with gain 4 × strength).
    """

    def controls(self) -> list[Control]:
        """Return the turning light, the strength, the image and bump map or emboss."""
        return [*self._light_controls(theta=45.0),
                Slider("strength", 0.0, 4.0, 1.0, step=0.05, description="strength"),
                Dropdown("image", bumpmap.IMAGE_NAMES, "brick", description="image"),
                Dropdown("mode", ("bump map", "emboss"), "bump map", description="show")]

    #: heights are scaled so strength 1 gives slopes up to about 45° on most images
    height_scale = 24.0

    def build(self, plotter: Any) -> None:
        """Add the lecture's square with the brick photograph's maps."""
        from labkit.render.bumpmap.gpu import triangle_mesh

        self._textures: dict[str, tuple[Any, Any]] = {}
        normal, height = self._maps("brick")
        actor = plotter.add_mesh(triangle_mesh(square_arrays()), color="white")
        self.effect = _square_effect(actor, normal, height)
        self._image = "brick"
        place_camera(plotter, **LECTURE_CAMERA)

    def _maps(self, name: str) -> tuple[Any, Any]:
        """Return the normal and height textures of one image, made once per scene."""
        from labkit.render.bumpmap.gpu import grey_texture

        if name not in self._textures:
            encoded, heights = _image_maps(name, self.height_scale)
            self._textures[name] = (texture(encoded, origin="lower", interpolate=True),
                                    grey_texture(heights, interpolate=True))
        return self._textures[name]

    def update(self, *, theta: float, frame: int, strength: float, image: str, mode: str,
               **_: Any) -> None:
        """Switch the image's maps if it changed, then the light, strength and mode."""
        if image != self._image:
            normal, height = self._maps(image)
            self.effect.set_texture("normalMap", normal).set_texture("heightMap", height)
            self._image = image
        emboss = mode == "emboss"
        self.effect.set_uniforms(lightPositionMC=light_position(self._angle(theta)),
                                 normalScale=float(strength) * (4.0 if emboss else 1.0),
                                 embossMode=int(emboss))


def _image_maps(name: str, height_scale: float) -> tuple[np.ndarray, np.ndarray]:
    """Return the encoded normal map and the heights of image `name`.

    Both are kept in the process and on disk after the first time, so a switch of image
    then costs its textures only.
    """
    import labkit.bumpmap.core
    from labkit.render._cache import kept_arrays

    def make() -> tuple[np.ndarray, np.ndarray]:
        heights = _image_heights(name)
        normals = bumpmap.height_to_normals(height_scale * heights, 1.0, difference="central")
        return bumpmap.encode_normals(normals), heights

    recipe = f"photo bump maps {name!r} at height scale {height_scale!r}, 256²"
    encoded, heights = kept_arrays(recipe, make, code=(labkit.bumpmap.core, _image_heights))
    return encoded, heights


def _image_heights(name: str) -> Any:
    """Return :func:`labkit.bumpmap.image_heights` at 256², cached after the first time.

    Importing scikit-image's filters and blurring is slow; labkit's cache keeps the
    result on disk.
    """
    from importlib.metadata import version

    from labkit.bumpmap.core import image_heights
    from labkit.render._cache import cached_array

    return cached_array(f"image_heights({name!r}, size=256) with scikit-image "
                        f"{version('scikit-image')}",
                        lambda: image_heights(name, size=256), code=(image_heights,))
