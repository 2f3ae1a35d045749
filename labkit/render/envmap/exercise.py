"""Lecture 1's shader exercise scene: the mirror sphere whose shader the student writes.

:class:`MirrorShaderScene` is :class:`~labkit.render.envmap.MirrorSphere` (the mirror
sphere in the labelled room, its eye on an orbit) as the host of a shader exercise
(:class:`labkit.grading.shader_exercise.GLSL`): the mirror's lighting code is the student's, the
sky keeps labkit's. The call may use the varyings ``envPosition``, ``envNormal`` (world
coordinates, not unit) and the uniform ``envEye``; the function may look up the cube
map ``actortexture``. The exercise itself is declared in
``labkit/grading/exercises/envmap.py``.
"""

from __future__ import annotations

from typing import Any

from labkit.render.envmap.scenes import MirrorSphere
from labkit.render.student import StudentShader

__all__ = ["MirrorShaderScene"]


class MirrorShaderScene(StudentShader, MirrorSphere):
    """:class:`~labkit.render.envmap.MirrorSphere` whose mirror runs the student's function."""

    size = (192, 192)
    student_at = "//VTK::TCoord::Dec"
    uniforms = ("actortexture", "envViewRotation")

    def student_effect(self) -> Any:
        """Return the mirror's effect, the one the student's code replaces."""
        return self.mirror.effect
