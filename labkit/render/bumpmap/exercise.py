"""Lecture 2's shader exercise: the student writes the bump-map fragment shader.

The student's GLSL defines ``vec3 bumpShade(vec2 st, vec3 toLight)``: the diffuse colour
of the lecture's square at texture coordinate `st`, `toLight` being the vector from the
fragment to the light in model coordinates. It decodes the normal map ``normalMap``
(0.5 n + 0.5, tangent space), takes the light into tangent space with the square's frame
``frameT``, ``frameB``, ``frameN`` and returns ``diffuseProduct`` times the diffuse term
(all uniforms declared by VTK). The scene is
:class:`~labkit.render.bumpmap.BumpSquareScene` with its turning light.
:func:`render_bump_glsl` is what the exercise's checks call; the reference shader and
the stub are exercise data, in ``labkit/grading/exercises/bumpmap.py``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from labkit.render.bumpmap.square import BumpSquareScene
from labkit.render.student import NOT_YET, StudentShader, render_source, student_code

#: The source of a scene made without the student's: the "not yet" picture.
NOT_WRITTEN = ("vec3 bumpShade(vec2 st, vec3 toLight)\n"
               "{\n"
               "  return labkitNotYet(gl_FragCoord.xy);\n"
               "}\n")

__all__ = ["NOT_WRITTEN", "BumpShaderScene", "render_bump_glsl"]


_CALL = """//VTK::Light::Impl
  gl_FragData[0] = vec4(clamp(bumpShade(tcoordVCVSOutput, lightPositionMC - bumpPositionMC),
                              0.0, 1.0), 1.0);
"""


class BumpShaderScene(StudentShader, BumpSquareScene):
    """:class:`~labkit.render.bumpmap.BumpSquareScene` shaded by `source` (the student's
    ``bumpShade``)"""

    size = (96, 96)
    not_written = NOT_WRITTEN
    shader_name = "your bump shader"

    def build(self, plotter: Any) -> None:
        super().build(plotter)
        prop = self.effect.shader_property
        prop.ClearFragmentShaderReplacement("//VTK::Light::Impl", True)
        self.effect.replace(stage="fragment", tag="//VTK::TCoord::Dec",
                            code="//VTK::TCoord::Dec\n" + NOT_YET
                            + student_code(self.source, self.stub))
        self.effect.replace(stage="fragment", tag="//VTK::Light::Impl", code=_CALL)


_scenes: dict[str, BumpShaderScene] = {}


def render_bump_glsl(source: str, *, stub: str = "", **params: Any) -> np.ndarray:
    """Render `source` at `params` (``theta``, ``difference``): ``(96, 96, 3)`` uint8.
    The scene of each source is kept; at most four are kept."""
    return render_source(_scenes, lambda: BumpShaderScene(source, stub=stub), source, params)
