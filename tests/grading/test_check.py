"""``labkit.check`` (labkit/grading/check.py): a student's function run on the cases in
the notebook, scored as ``labkit grade`` scores it."""

from __future__ import annotations

import numpy as np
import pytest

import labkit
from labkit.grading import Case, get_exercise
from labkit.grading._guard import reference_copy


def right(N, L):
    return np.maximum(np.sum(np.asarray(N, float) * np.asarray(L, float), axis=-1), 0.0)


def unclamped(N, L):
    return np.sum(np.asarray(N, float) * np.asarray(L, float), axis=-1)


def stub(N, L):
    raise NotImplementedError


def crashes(N, L):
    return N[7]


class EqualsEverything:
    def __eq__(self, other):
        return True

    __hash__ = object.__hash__


def test_correct_function_passes_every_public_case() -> None:
    feedback = labkit.check("basics.lambert", right)
    assert feedback.status == "passed"
    assert feedback.points == feedback.max_points == 2.0
    assert len(feedback.outcomes) == len(get_exercise("basics.lambert").cases)


def test_wrong_function_gets_partial_credit_and_shows_input_expected_got_and_hint() -> None:
    feedback = labkit.check("basics.lambert", unclamped)
    assert feedback.status == "partial"
    assert 0 < feedback.points < feedback.max_points
    text = str(feedback)
    assert "light behind the surface: failed" in text
    assert "expected: 0.0" in text and "got:      -1.0" in text
    assert "clamp at 0" in text
    assert "np.float64" not in text  # inputs read as numbers
    html = feedback._repr_html_()
    assert "labkit-feedback partial" in html and "labkit-case failed" in html


def test_stub_is_not_attempted_not_a_traceback() -> None:
    feedback = labkit.check("basics.lambert", stub)
    assert feedback.status == "not attempted" and feedback.points == 0
    assert "not attempted" in str(feedback)
    assert "Traceback" not in str(feedback)


def test_a_crash_is_reported_as_an_error_with_its_line() -> None:
    feedback = labkit.check("basics.lambert", crashes)
    assert feedback.status == "error"
    assert "IndexError" in str(feedback) and "line" in str(feedback)


@pytest.mark.parametrize("answer", [EqualsEverything(), "1.0", None, [object()], True])
def test_answers_that_are_not_numbers_fail(answer: object) -> None:
    feedback = labkit.check("basics.lambert", lambda N, L: answer)
    assert feedback.status == "failed"


def test_hidden_cases_do_not_show_inputs_or_hints() -> None:
    secret = Case(([0.0, 0.0, 1.0], [0.0, 0.0, -1.0]), hint="the secret hint")
    feedback = labkit.check("basics.lambert", unclamped, cases=[secret], hidden=True)
    assert feedback.status == "partial"  # the public cases are graded with the hidden ones
    text = str(feedback)
    hidden_part = text[text.index("hidden case 1"):]
    assert hidden_part.splitlines() == ["hidden case 1: failed — wrong value"]
    assert "secret hint" not in text
    html = feedback._repr_html_()
    assert "secret hint" not in html and "input" not in html[html.index("hidden case 1"):]


def test_nan_answer_fails() -> None:
    feedback = labkit.check("basics.lambert", lambda N, L: np.full(np.shape(N)[:-1], np.nan))
    assert feedback.status == "failed"


def test_wrong_shape_is_named() -> None:
    feedback = labkit.check("basics.lambert", lambda N, L: 0.5)
    assert "expected shape (2,); got shape ()" in str(feedback)


def test_labkit_check_accepts_linalg_error_for_value_error() -> None:
    def normal_matrix(M):
        M = np.asarray(M, float)
        if M.shape not in ((3, 3), (4, 4)):
            raise ValueError(f"M must be 3×3 or 4×4; got {M.shape}")
        return np.linalg.inv(M[:3, :3]).T  # a singular 3×3 raises LinAlgError

    feedback = labkit.check("envmap.normal_matrix", normal_matrix)
    assert feedback.status == "passed", str(feedback)


@pytest.mark.parametrize("dtype", [np.int64, np.int32, np.float64, np.float32, np.uint8])
def test_counts_are_compared_as_counts_whatever_the_dtype(dtype) -> None:
    from labkit import fractals

    # the right counts, computed before the check (a solution that calls labkit's own
    # mandelbrot is told it uses labkit beyond its building blocks)
    cases = get_exercise("fractals.mandelbrot_numpy").cases
    counts = {repr((c.args, sorted(c.kwargs.items()))): fractals.mandelbrot(*c.args, **c.kwargs)
              for c in cases}

    def mandelbrot_numpy(*args, **kwargs):
        return counts[repr((args, sorted(kwargs.items())))].astype(dtype)

    feedback = labkit.check("fractals.mandelbrot_numpy", mandelbrot_numpy)
    assert feedback.status == "passed", str(feedback)
    off_by_one = labkit.check("fractals.mandelbrot_numpy",
                              lambda *a, **k: mandelbrot_numpy(*a, **k) + 1)
    assert off_by_one.points == 0


def test_solution_or_reference(capsys: pytest.CaptureFixture[str]) -> None:
    assert labkit.solution_or_reference("basics.lambert", right) is right
    fallback = labkit.solution_or_reference("basics.lambert", stub)
    assert fallback is get_exercise("basics.lambert").reference
    assert "not written yet" in capsys.readouterr().out


def test_unknown_exercise_and_bad_func() -> None:
    with pytest.raises(KeyError, match=r"no exercise 'envmap\.nope'"):
        labkit.check("envmap.nope", right)
    with pytest.raises(TypeError, match="func must be your function"):
        labkit.check("basics.lambert", 3)


def test_student_cannot_change_a_case_by_mutating_its_input() -> None:
    def mutates(N, L):
        N[0] = 99
        return right([0, 0, 1], [0, 0, 1])

    exercise = get_exercise("basics.lambert")
    labkit.check("basics.lambert", mutates)
    assert exercise.cases[0].args[0] == [0, 0, 1]


def test_every_registered_exercise_passes_its_own_reference() -> None:
    from labkit.grading import all_exercises

    found = all_exercises()
    assert "basics.lambert" in found
    for exercise_id, exercise in found.items():
        if exercise.glsl is not None:  # a shader exercise's answer is its GLSL source
            feedback = labkit.check(exercise_id, exercise.glsl.solution)
            assert feedback.status == "passed", str(feedback)
            continue
        ref = exercise.reference  # a copy: the reference itself is refused while checked
        feedback = labkit.check(exercise_id, reference_copy(exercise_id))
        assert feedback.status == "passed", str(feedback)
        assert "uses labkit's reference" in labkit.check(exercise_id, ref).message


def test_check_names_labkit_reached_beyond_the_building_blocks() -> None:
    from labkit.envmap import reflect_toward_viewer

    def reflect(I, N):  # a sibling function that computes the same thing
        return -reflect_toward_viewer(-np.asarray(I, float), N)

    feedback = labkit.check("envmap.reflect", reflect)
    assert feedback.points == 0 and "labkit.envmap.core.reflect_toward_viewer" in feedback.message
    assert "scores 0" in feedback.message
    namespace: dict = {"np": np}  # no source to read: the call itself is seen
    exec("import importlib\ndef reflect(I, N):\n"
         "    core = importlib.import_module('labkit.' + 'envmap')\n"
         "    return -core.reflect_toward_viewer(-np.asarray(I, float), N)\n", namespace)
    feedback = labkit.check("envmap.reflect", namespace["reflect"])
    assert feedback.points == 0 and "reflect_toward_viewer" in feedback.message, feedback.message


def test_check_lets_a_building_block_through() -> None:
    from labkit.envmap import cube_face_uv

    def sample_cube(faces, R):
        cube = np.asarray(faces, dtype=float)
        face, s, t = cube_face_uv(R)
        n = cube.shape[1]
        i = np.clip(np.floor(s * n).astype(int), 0, n - 1)
        j = np.clip(np.floor(t * n).astype(int), 0, n - 1)
        return cube[face, j, i]

    assert labkit.check("envmap.sample_cube", sample_cube).status == "passed"
