"""Lecture 2's shader exercise scene: the square whose bump shading the student writes.

:class:`BumpShaderScene` is :class:`~labkit.render.bumpmap.BumpSquareScene` with its
turning light, as the host of a shader exercise (:class:`labkit.grading.shader_exercise.GLSL`): the
student's function is declared after the texture coordinates' declarations, and the
declaration's call replaces the lighting, which leaves the uniforms ``normalMap`` (the
map, 0.5 n + 0.5 in tangent space), ``frameT``, ``frameB``, ``frameN`` (the square's
frame) and ``diffuseProduct``, and the varying ``tcoordVCVSOutput`` and the model
points ``lightPositionMC`` and ``bumpPositionMC`` for the call. The exercise itself (its
signature, the shader that solves it, its views) is declared in
``labkit/grading/exercises/bumpmap.py``.
"""

from __future__ import annotations

from typing import Any

from labkit.render.bumpmap.square import BumpSquareScene
from labkit.render.student import StudentShader

__all__ = ["BumpShaderScene"]


class BumpShaderScene(StudentShader, BumpSquareScene):
    """:class:`~labkit.render.bumpmap.BumpSquareScene` shaded by the student's function."""

    size = (192, 192)
    student_at = "//VTK::TCoord::Dec"
    uniforms = ("normalMap", "frameT", "frameB", "frameN", "diffuseProduct")

    def student_effect(self) -> Any:
        """Return the square's bump effect, the one the student's code replaces."""
        return self.effect
