"""Judging one answer against the expected one (labkit/grading/judge.py): plain data only,
exceptions by class and ancestry, image answers by their pixels."""

from __future__ import annotations

import numpy as np
import pytest

from labkit.grading import Case, Exercise
from labkit.grading.judge import NotPlainError, compare_with_expected, plain


def right(N, L):
    return np.maximum(np.sum(np.asarray(N, float) * np.asarray(L, float), axis=-1), 0.0)


class EqualsEverything:
    def __eq__(self, other):
        return True

    __hash__ = object.__hash__


def test_plain_refuses_objects_and_copies_arrays() -> None:
    with pytest.raises(NotPlainError):
        plain(EqualsEverything())
    array = np.ones(3)
    copied = plain(array)
    copied[0] = 5
    assert array[0] == 1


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
