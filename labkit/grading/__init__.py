"""Exercises, checks, feedback, student copies and the autograder.

A course declares its own exercises with :class:`Exercise` and :class:`Case` (a shader
exercise with a :class:`GLSL` part) in its ``exercises.py``; see
:mod:`labkit.grading.registry` for where they are found and ``docs/instructors.md``.
"""

from __future__ import annotations

from labkit.grading.check import check, shader_scene, solution_or_reference
from labkit.grading.exercise import Case, Exercise
from labkit.grading.feedback import Report
from labkit.grading.glsl import GLSL
from labkit.grading.registry import all_exercises, get_exercise, shipped

__all__ = ["GLSL", "Case", "Exercise", "Report", "all_exercises", "check", "get_exercise",
           "shader_scene", "shipped", "solution_or_reference"]
