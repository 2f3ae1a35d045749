"""Exercises, checks, feedback, student copies and the autograder."""

from __future__ import annotations

from labkit.grading.check import check, shader_scene, solution_or_reference
from labkit.grading.exercise import Case, Exercise
from labkit.grading.feedback import Report
from labkit.grading.registry import all_exercises, get_exercise

__all__ = ["Case", "Exercise", "Report", "all_exercises", "check", "get_exercise",
           "shader_scene", "solution_or_reference"]
