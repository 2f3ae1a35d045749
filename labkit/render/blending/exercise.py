"""Lecture 3's shader exercise scene: the row of cubes the student's fog covers.

:class:`FogShaderScene` is :class:`~labkit.render.blending.FogScene` as the host of a
shader exercise (:class:`labkit.grading.shader_exercise.GLSL`): the lecture's fog is replaced by
the student's function, after VTK's lighting (the call may use ``fragOutput0``, the lit
colour, and ``vertexVC``, the eye-space point); the uniforms ``fogMode`` (0 linear,
1 exp, 2 exp2), ``fogStart``, ``fogEnd``, ``fogDensity`` and ``fogColor`` stay. The
exercise itself is declared in ``labkit/grading/exercises/blending.py``.
"""

from __future__ import annotations

from typing import Any

from labkit.render.blending.fog import FOG_COLOR, FogScene
from labkit.render.student import StudentShader

__all__ = ["FogShaderScene"]


class FogShaderScene(StudentShader, FogScene):
    """:class:`~labkit.render.blending.FogScene` fogged by the student's function."""

    size = (192, 144)
    clear = "all"
    uniforms = ("fogMode", "fogStart", "fogEnd", "fogDensity", "fogColor")

    def build(self, plotter: Any) -> None:
        """Build the fog scene with the student's function and give it the fog colour."""
        super().build(plotter)
        self.effect.set_uniforms(fogColor=FOG_COLOR)
