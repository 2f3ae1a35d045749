"""Lecture 1's shader exercise: the student writes the mirror's fragment shader.

The student's GLSL defines ``vec3 mirror(vec3 P, vec3 N, vec3 eye)``: the colour a mirror
shows at world point `P` with (interpolated, not unit) normal `N`, seen from `eye`, by
reflecting the incident vector and looking the reflected one up in the cube map
``actortexture``. The scene is :class:`~labkit.render.envmap.MirrorSphere`: the mirror
sphere in the labelled room, its eye on an orbit. :func:`render_mirror_glsl` is what the
exercise's checks call; the reference shader and the stub are exercise data, in
``labkit/grading/exercises/envmap.py``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from labkit.render.envmap.beyond import MirrorSphere
from labkit.render.student import NOT_YET, StudentShader, render_source, student_code

#: The source of a scene made without the student's: the "not yet" picture.
NOT_WRITTEN = ("vec3 mirror(vec3 P, vec3 N, vec3 eye)\n"
               "{\n"
               "  return labkitNotYet(gl_FragCoord.xy);\n"
               "}\n")

__all__ = ["NOT_WRITTEN", "MirrorShaderScene", "render_mirror_glsl"]


_CALL = "fragOutput0 = vec4(clamp(mirror(envPosition, envNormal, envEye), 0.0, 1.0), 1.0);\n"


class MirrorShaderScene(StudentShader, MirrorSphere):
    """:class:`~labkit.render.envmap.MirrorSphere` whose mirror runs `source` (the
    student's ``mirror``)"""

    size = (96, 96)
    not_written = NOT_WRITTEN
    shader_name = "your mirror shader"

    def build(self, plotter: Any) -> None:
        super().build(plotter)
        effect = self.mirror.effect
        # the mirror's lighting code is the student's; the sky keeps labkit's
        effect.shader_property.ClearFragmentShaderReplacement("//VTK::Light::Impl", True)
        effect.replace(stage="fragment", tag="//VTK::TCoord::Dec",
                       code="//VTK::TCoord::Dec\n" + NOT_YET
                       + student_code(self.source, self.stub))
        effect.replace(stage="fragment", tag="//VTK::Light::Impl", code=_CALL)


_scenes: dict[str, MirrorShaderScene] = {}


def render_mirror_glsl(source: str, *, stub: str = "", **params: Any) -> np.ndarray:
    """Render `source` at `params` (``azimuth``, ``elevation``, ``environment``):
    ``(96, 96, 3)`` uint8. The scene of each source is kept; at most four are kept."""
    return render_source(_scenes, lambda: MirrorShaderScene(source, stub=stub), source, params)
