"""labkit.check, feedback and the judging of answers as plain data."""

from __future__ import annotations

import numpy as np
import pytest

import labkit
from labkit.grading import Case, Exercise, get_exercise
from labkit.grading._guard import reference_copy
from labkit.grading.judge import NotPlainError, compare_with_expected, plain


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
    report = labkit.check("basics.lambert", right)
    assert report.status == "passed"
    assert report.points == report.max_points == 2.0
    assert len(report.outcomes) == len(get_exercise("basics.lambert").cases)


def test_wrong_function_gets_partial_credit_and_shows_input_expected_got_and_hint() -> None:
    report = labkit.check("basics.lambert", unclamped)
    assert report.status == "partial"
    assert 0 < report.points < report.max_points
    text = str(report)
    assert "light behind the surface: failed" in text
    assert "expected: 0.0" in text and "got:      -1.0" in text
    assert "clamp at 0" in text
    assert "np.float64" not in text  # inputs read as numbers
    html = report._repr_html_()
    assert "labkit-feedback partial" in html and "labkit-case failed" in html


def test_stub_is_not_attempted_not_a_traceback() -> None:
    report = labkit.check("basics.lambert", stub)
    assert report.status == "not attempted" and report.points == 0
    assert "not attempted" in str(report)
    assert "Traceback" not in str(report)


def test_a_crash_is_reported_as_an_error_with_its_line() -> None:
    report = labkit.check("basics.lambert", crashes)
    assert report.status == "error"
    assert "IndexError" in str(report) and "line" in str(report)


@pytest.mark.parametrize("answer", [EqualsEverything(), "1.0", None, [object()], True])
def test_answers_that_are_not_numbers_fail(answer: object) -> None:
    report = labkit.check("basics.lambert", lambda N, L: answer)
    assert report.status == "failed"


def test_plain_refuses_objects_and_copies_arrays() -> None:
    with pytest.raises(NotPlainError):
        plain(EqualsEverything())
    array = np.ones(3)
    copied = plain(array)
    copied[0] = 5
    assert array[0] == 1


def test_hidden_cases_do_not_show_inputs_or_hints() -> None:
    secret = Case(([0.0, 0.0, 1.0], [0.0, 0.0, -1.0]), hint="the secret hint")
    report = labkit.check("basics.lambert", unclamped, cases=[secret], hidden=True)
    assert report.status == "partial"  # the public cases are graded with the hidden ones
    text = str(report)
    hidden_part = text[text.index("hidden case 1"):]
    assert hidden_part.splitlines() == ["hidden case 1: failed — wrong value"]
    assert "secret hint" not in text
    html = report._repr_html_()
    assert "secret hint" not in html and "input" not in html[html.index("hidden case 1"):]


def test_nan_answer_fails() -> None:
    report = labkit.check("basics.lambert", lambda N, L: np.full(np.shape(N)[:-1], np.nan))
    assert report.status == "failed"


def test_wrong_shape_is_named() -> None:
    report = labkit.check("basics.lambert", lambda N, L: 0.5)
    assert "expected shape (2,); got shape ()" in str(report)


def test_raises_cases() -> None:
    exercise = Exercise("basics.lambert", reference=right,
                        cases=(Case(([0, 0, 2], [0, 0, 1]), raises="ValueError"),))
    assert compare_with_expected(exercise, exercise.cases[0], 0, error="ValueError: bad").passed
    assert compare_with_expected(exercise, exercise.cases[0], 0, got=1.0).status == "failed"
    assert compare_with_expected(exercise, exercise.cases[0], 0,
                                 error="TypeError: bad").status == "error"


class _NotAnImage(ValueError):
    """A student's own exception class, derived from the one a case expects."""


@pytest.mark.parametrize("raised", [np.linalg.LinAlgError("Singular matrix"),
                                    _NotAnImage("not 2-D"), ValueError("bad")],
                         ids=["LinAlgError", "own subclass", "ValueError itself"])
def test_a_case_expecting_an_exception_accepts_its_subclasses(raised: Exception) -> None:
    from labkit.grading.scoring import error_text

    exercise = Exercise("basics.lambert", reference=right,
                        cases=(Case(([0, 0, 2], [0, 0, 1]), raises="ValueError"),))
    outcome = compare_with_expected(exercise, exercise.cases[0], 0, error=error_text(raised))
    assert outcome.passed, outcome.message
    assert "ValueError" in outcome.message


@pytest.mark.parametrize("raised", [TypeError("bad"), KeyError("N"), ZeroDivisionError("x")])
def test_a_case_expecting_an_exception_refuses_other_classes(raised: Exception) -> None:
    from labkit.grading.scoring import error_text

    exercise = Exercise("basics.lambert", reference=right,
                        cases=(Case(([0, 0, 2], [0, 0, 1]), raises="ValueError"),))
    outcome = compare_with_expected(exercise, exercise.cases[0], 0, error=error_text(raised))
    assert outcome.status == "error"
    assert outcome.message.startswith(f"raised {type(raised).__name__}: ")  # no ancestry
    assert compare_with_expected(exercise, exercise.cases[0], 0,
                 error="the answer could not be sent: ValueError: x").status == "error"


def test_labkit_check_accepts_linalg_error_for_value_error() -> None:
    def normal_matrix(M):
        M = np.asarray(M, float)
        if M.shape not in ((3, 3), (4, 4)):
            raise ValueError(f"M must be 3×3 or 4×4; got {M.shape}")
        return np.linalg.inv(M[:3, :3]).T  # a singular 3×3 raises LinAlgError

    report = labkit.check("envmap.normal_matrix", normal_matrix)
    assert report.status == "passed", str(report)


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

    report = labkit.check("fractals.mandelbrot_numpy", mandelbrot_numpy)
    assert report.status == "passed", str(report)
    off_by_one = labkit.check("fractals.mandelbrot_numpy",
                              lambda *a, **k: mandelbrot_numpy(*a, **k) + 1)
    assert off_by_one.points == 0


def test_image_answers_get_a_difference_picture() -> None:
    reference = np.zeros((8, 8, 3), np.uint8)
    exercise = Exercise("basics.image", reference=lambda: reference, cases=(Case(),),
                        compare="image")
    wrong = reference.copy()
    wrong[:4] = 200
    outcome = compare_with_expected(exercise, exercise.cases[0], 0, got=wrong, expected=reference)
    assert outcome.status == "failed"
    assert outcome.diff_image is not None and outcome.diff_image.shape == (8, 8, 3)
    assert (outcome.diff_image[:4, :, 0] == 255).all() and (outcome.diff_image[4:, :, 0] == 0).all()
    assert "50.00% of pixels" in outcome.message
    close = reference + 3
    assert compare_with_expected(exercise, exercise.cases[0], 0, got=close,
                                 expected=reference).passed


def test_the_report_of_an_image_answer_embeds_the_picture() -> None:
    from labkit.grading.feedback import Feedback

    reference = np.zeros((8, 8, 3), np.uint8)
    exercise = Exercise("basics.image", reference=lambda: reference, cases=(Case(),),
                        compare="image")
    outcome = compare_with_expected(exercise, exercise.cases[0], 0, got=reference + 100,
                                    expected=reference)
    html = Feedback("basics.image", [outcome])._repr_html_()
    assert "class='labkit-diff' src='data:image/png;base64," in html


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


@pytest.mark.parametrize("bad_id", ["reflect", "envmap.", ".reflect", "env map.reflect"])
def test_exercise_ids_must_be_module_dot_function(bad_id: str) -> None:
    with pytest.raises(ValueError, match=r"<module>\.<function>"):
        Exercise(bad_id, reference=right, cases=(Case(),))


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
            report = labkit.check(exercise_id, exercise.glsl.solution)
            assert report.status == "passed", str(report)
            continue
        ref = exercise.reference  # a copy: the reference itself is refused while checked
        report = labkit.check(exercise_id, reference_copy(exercise_id))
        assert report.status == "passed", str(report)
        assert "uses labkit's reference" in labkit.check(exercise_id, ref).message


def test_check_names_labkit_reached_beyond_the_building_blocks() -> None:
    from labkit.envmap import reflect_toward_viewer

    def reflect(I, N):  # a sibling function that computes the same thing
        return -reflect_toward_viewer(-np.asarray(I, float), N)

    report = labkit.check("envmap.reflect", reflect)
    assert report.points == 0 and "labkit.envmap.core.reflect_toward_viewer" in report.message
    assert "scores 0" in report.message
    namespace: dict = {"np": np}  # no source to read: the call itself is seen
    exec("import importlib\ndef reflect(I, N):\n"
         "    core = importlib.import_module('labkit.' + 'envmap')\n"
         "    return -core.reflect_toward_viewer(-np.asarray(I, float), N)\n", namespace)
    report = labkit.check("envmap.reflect", namespace["reflect"])
    assert report.points == 0 and "reflect_toward_viewer" in report.message, report.message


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
