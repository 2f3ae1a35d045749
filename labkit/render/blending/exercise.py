"""Lecture 3's shader exercise: the student writes fog in the fragment shader.

The student's GLSL defines ``vec3 applyFog(vec3 colour, float z)``: the fragment's lit
`colour` fogged at eye-plane distance `z`, with the uniforms ``fogMode`` (0 linear,
1 exp, 2 exp2), ``fogStart``, ``fogEnd``, ``fogDensity`` and ``fogColor`` declared by
VTK. The scene is :class:`~labkit.render.blending.FogScene`'s row of cubes.
:func:`render_fog_glsl` is what the exercise's checks call; the reference shader and the
stub are exercise data, in ``labkit/grading/exercises/blending.py``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from labkit.render.blending.fog import FOG_COLOR, FogScene
from labkit.render.student import NOT_YET, StudentShader, render_source, student_code

#: The source of a scene made without the student's: the "not yet" picture.
NOT_WRITTEN = ("vec3 applyFog(vec3 colour, float z)\n"
               "{\n"
               "  return labkitNotYet(gl_FragCoord.xy);\n"
               "}\n")

__all__ = ["NOT_WRITTEN", "FogShaderScene", "render_fog_glsl"]


_CALL = """//VTK::Light::Impl
  fragOutput0.rgb = applyFog(fragOutput0.rgb, -vertexVC.z);
"""


class FogShaderScene(StudentShader, FogScene):
    """:class:`~labkit.render.blending.FogScene` fogged by `source` (the student's
    ``applyFog``)"""

    size = (128, 96)
    not_written = NOT_WRITTEN
    shader_name = "your fog shader"

    def build(self, plotter: Any) -> None:
        super().build(plotter)
        # the lecture's fog is replaced by the student's, the uniforms stay
        self.effect.shader_property.ClearAllFragmentShaderReplacements()
        self.effect.replace(stage="fragment", tag="//VTK::Light::Dec",
                            code="//VTK::Light::Dec\n" + NOT_YET
                            + student_code(self.source, self.stub))
        self.effect.replace(stage="fragment", tag="//VTK::Light::Impl", code=_CALL)
        self.effect.set_uniforms(fogColor=FOG_COLOR)


_scenes: dict[str, FogShaderScene] = {}


def render_fog_glsl(source: str, *, stub: str = "", **params: Any) -> np.ndarray:
    """Render `source` at `params` (``mode``, ``start``, ``end``, ``density``):
    ``(96, 128, 3)`` uint8. The scene of each source is kept; at most four are kept."""
    return render_source(_scenes, lambda: FogShaderScene(source, stub=stub), source, params)
