"""Exercises, checks, feedback, student copies and the autograder.

A course declares its own exercises with :class:`Exercise` and :class:`Case` (a shader
exercise with a :class:`GLSL` part) in its ``exercises.py``; see
:mod:`labkit.grading.registry` for where they are found and ``docs/instructors.md``.
"""

from __future__ import annotations

from labkit.grading.check import check, shader_scene, solution_or_reference
from labkit.grading.exercise import Case, Exercise
from labkit.grading.feedback import Feedback
from labkit.grading.registry import all_exercises, get_exercise, shipped
from labkit.grading.shader_exercise import GLSL

__all__ = ["GLSL", "Case", "Exercise", "Feedback", "all_exercises", "check", "get_exercise",
           "shader_scene", "shipped", "solution_or_reference"]
