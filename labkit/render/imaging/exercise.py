"""Lecture 4's shader exercise scene: an image filtered by the student's function.

:class:`SobelShaderScene` is the host of a shader exercise
(:class:`labkit.grading.shader_exercise.GLSL`): one
:class:`~labkit.render.imaging.gpu.TexturePass` on an n×m window over an n×m image makes
one fragment a texel; the call may use the texture coordinate ``tcoordVCVSOutput`` and
``labkitD``, one texel; the function may read the sampler ``image`` and the uniform
``gain`` (all declared by VTK). The exercise itself is declared in
``labkit/grading/exercises/imaging.py``.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np

from labkit import imaging
from labkit.render.controls import Control, Dropdown, Slider
from labkit.render.imaging.gpu import TexturePass, float_texture
from labkit.render.scene import Scene
from labkit.render.student import StudentShader

__all__ = ["IMAGES", "SobelShaderScene"]


#: The pictures the exercise filters, by name (made n×n for an n-pixel frame).
IMAGES = {"terrain": lambda n: imaging.synthetic_terrain(n, seed=7),
          "sinc": imaging.sinc_hat,
          "squares": lambda n: np.kron(np.indices((4, 4)).sum(axis=0) % 2,
                                       np.ones((n // 4, n // 4))).astype(float)}


@lru_cache(maxsize=8)
def _picture(name: str, width: int, height: int) -> np.ndarray:
    """Return the image `name` cut to the frame (made n × n), once a process.

    Kept because the terrain's noise costs more than a frame.
    """
    picture = IMAGES[name](max(width, height))[:height, :width]
    picture.flags.writeable = False
    return picture


#: What the pass runs before the declaration's call: ``labkitD``, one texel.
_TEXEL = "vec2 labkitD = vec2(1.0) / vec2(textureSize(image, 0));\n  "


class SobelShaderScene(StudentShader, Scene):
    """The image filtered by the student's function, one texel a pixel.

    Parameters: ``image`` (one of :data:`IMAGES`) and ``gain``.
    """

    preview_scale = 2  # a preview of every other texel, each exact (frame_texels)
    size = (128, 128)
    uniforms = ("image", "gain")

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self._pass: TexturePass | None = None
        self._image: str | None = None
        self._textures: dict[str, Any] = {}
        super().__init__(*args, **kwargs)

    def controls(self) -> list[Control]:
        """Offer the image to filter and the gain."""
        return [Dropdown("image", tuple(IMAGES), "terrain", description="image"),
                Slider("gain", 0.05, 4.0, 1.0, step=0.05, description="gain")]

    def open(self) -> Any:
        """Make the texture pass that runs the student's call once a texel; return its plotter."""
        if self._pass is None:
            width, height = self.size
            self._pass = TexturePass(width, height, _TEXEL + self.call.rstrip() + "\n",
                                     {"image": np.zeros((height, width))})
            # after VTK's declaration of the sampler, which its own TCoord::Dec writes
            self._pass.effect.replace(stage="fragment", tag="//VTK::TCoord::Dec",
                                      code="//VTK::TCoord::Dec\n"
                                      + self.student_declarations())
            self.plotter = self._pass.plotter
        return self.plotter

    def update(self, *, image: str, gain: float, **_: Any) -> None:
        """Bind the chosen image's texture (one upload an image) and set the gain."""
        texture_pass = self._pass
        assert texture_pass is not None, "open() makes the pass before the first update"
        if image != self._image:
            width, height = self.size
            if image not in self._textures:  # one texture an image, in this window
                self._textures[image] = float_texture(_picture(image, width, height))
            texture_pass.set_texture("image", self._textures[image])
            self._image = image
        texture_pass.set_uniforms(gain=float(gain))

    def drawn_size(self, size: tuple[int, int]) -> None:
        """Frame the quad one texel a pixel for the viewport drawn next."""
        assert self._pass is not None, "open() makes the pass before anything is drawn"
        self._pass.frame_viewport(size)

    def close(self) -> None:
        """Close the pass's window and forget its textures."""
        if self._pass is not None:
            self._pass.close()
            self._pass, self._image, self.plotter = None, None, None
            self._textures = {}

