"""A student's GLSL in a lecture's scene (labkit/render/student.py): compile errors in the
student's own lines, the scene's source and stub, frames that depend on their own
parameters alone."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest

import labkit
from labkit.grading._render_helper import shared_renderer
from labkit.grading.registry import all_exercises, get_exercise

pytestmark = pytest.mark.render


SHADERS = sorted(i for i, e in all_exercises().items() if e.glsl is not None)


#: The time limit of the checks below, which test outcomes, not speed: on a loaded
#: machine the fog exercise's reference can take longer than a student's 10 s default.
TIMEOUT = 60


@pytest.fixture(scope="module", autouse=True)
def _helper() -> Iterator[None]:
    yield
    shared_renderer().close()


def test_a_compile_error_is_said_in_the_students_lines() -> None:
    exercise = get_exercise("fractals.mandelbrot_glsl")
    broken = exercise.glsl.solution.replace("int count = maxIter;", "int count = maxIter")
    line = broken.split("\n").index("  int count = maxIter") + 1
    feedback = labkit.check(exercise.id, broken, timeout=TIMEOUT)
    assert feedback.status == "error"
    message = feedback.outcomes[0].message
    assert f"line {line + 1}: error" in message or f"line {line}: error" in message, message
    assert "vtkShaderProgram" not in message and "#version" not in message
    assert "| " in message  # the offending line quoted


def test_a_frame_depends_on_its_own_parameters_alone() -> None:
    """The grader computes the expected frames in one process and the student's in
    another: a parameter one case sets must not leak into the next."""
    exercise = get_exercise("envmap.mirror_glsl")
    first = exercise.reference(**exercise.cases[0].kwargs)
    exercise.reference(azimuth=10.0, elevation=5.0, environment="six colours")
    assert np.array_equal(exercise.reference(**exercise.cases[0].kwargs), first)


@pytest.mark.parametrize("exercise_id", SHADERS)
def test_each_exercise_scene_takes_a_str_draws_not_yet_without_one_and_names_its_errors(
        exercise_id: str) -> None:
    from labkit._errors import ShaderError

    scene_class = type(get_exercise(exercise_id).glsl.scene(""))
    with pytest.raises(TypeError, match="source must be your GLSL as a str; got int"):
        scene_class(42)
    assert scene_class().source == scene_class.stub_source != ""
    with scene_class("this is not glsl") as scene, pytest.raises(ShaderError) as caught:
        scene.render()
    assert scene_class.shader_name in str(caught.value) and scene.plotter is None
