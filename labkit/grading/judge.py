"""Judging one answer against the reference's, in plain data.

Answers are normalised to plain values first (numbers, strings, numpy arrays of
numbers, tuples of those), so an object that claims to equal everything is judged by
its numbers, and the grader can carry answers between processes without pickle.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

import numpy as np

from labkit.grading.exercise import Case, Exercise

__all__ = ["Outcome", "call_case", "compare_with_expected", "expected_answer", "plain",
           "raised_name"]


def raised_name(exc: BaseException) -> str:
    """Name a raised exception as an error text names it: its class, then its ancestors.

    The ancestors are the classes it derives from below :class:`Exception`
    (``"LinAlgError (subclass of ValueError)"``).

    The error text is all that comes back from where the student's code ran (the
    notebook's kernel or the grader's sandbox), so it carries the ancestry that lets a
    case expecting ``ValueError`` accept any subclass of it on every route.

    Examples
    --------
    >>> raised_name(ValueError("bad"))
    'ValueError'
    >>> raised_name(np.linalg.LinAlgError("Singular matrix"))
    'LinAlgError (subclass of ValueError)'
    """
    above = [k.__name__ for k in type(exc).__mro__[1:]
             if k not in (Exception, BaseException, object)]
    name = type(exc).__name__
    return f"{name} (subclass of {', '.join(above)})" if above else name


# "Name" or "Name (subclass of A, B)", the head of an error text before its first colon
_RAISED = re.compile(r"\s*([^\s():,]+)(?: \(subclass of ([^()]*)\))?\s*")


def _raised_classes(error: str) -> tuple[str, ...]:
    """Read the class names an error text says were raised: the class, then its ancestors.

    The tuple is empty when the text names no exception (e.g. an answer not sent).
    """
    found = _RAISED.fullmatch(error.partition(":")[0])
    if found is None:
        return ()
    return (found.group(1), *(n.strip() for n in (found.group(2) or "").split(",")
                              if n.strip()))


def _shown(error: str) -> str:
    """Return the error text as a student reads it (``"LinAlgError: Singular matrix"``).

    The class's ancestry, there for judging, is left out.
    """
    head, colon, rest = error.partition(":")
    found = _RAISED.fullmatch(head)
    return f"{found.group(1)}{colon}{rest}" if found else error


def _raises_as_required(case: Case, raised: tuple[str, ...]) -> bool:
    """Tell whether E or a subclass of it was raised, for a case expecting class E."""
    return bool(raised) and (case.raises in raised
                             or case.raises in ("Exception", "BaseException"))


class NotPlainError(TypeError):
    """An answer that is not made of numbers, strings, arrays and tuples."""


def plain(value: Any, *, _depth: int = 0) -> Any:
    """Convert an answer to plain data: Python scalars, str, numeric ndarrays, tuples.

    Examples
    --------
    >>> plain((1, np.float32(2.5), [3, 4]))
    (1, 2.5, array([3, 4]))
    >>> plain(object())
    Traceback (most recent call last):
    ...
    labkit.grading.judge.NotPlainError: answer must be numbers, arrays or tuples of them; got object
    """
    if _depth > 4:
        raise NotPlainError("answer is nested too deeply (more than 4 levels)")
    if value is None or isinstance(value, (bool, str)):
        return value
    if type(value) is int and not -2**63 <= value < 2**64:
        return float(value) if abs(value) < 2**1023 else float("inf") if value > 0 else \
            float("-inf")  # a number numpy holds: judged by its value, not refused
    if type(value) in (int, float) or isinstance(value, (np.integer, np.floating, np.bool_)):
        return value.item() if isinstance(value, np.generic) else value
    if type(value) is tuple:
        return tuple(plain(v, _depth=_depth + 1) for v in value)
    if type(value) is list:
        try:
            array = np.array(value)
        except ValueError:
            return tuple(plain(v, _depth=_depth + 1) for v in value)
        if array.dtype.kind in "biuf":
            return array
        return tuple(plain(v, _depth=_depth + 1) for v in value)
    if type(value) is np.ndarray and value.dtype.kind in "biuf":
        return np.array(value, copy=True)
    raise NotPlainError(f"answer must be numbers, arrays or tuples of them; got "
                        f"{type(value).__name__}")


@dataclass
class Outcome:
    """The verdict on one case."""

    case: Case
    index: int
    status: str  # "passed", "failed", "error", "not attempted"
    message: str = ""
    expected: Any = None
    got: Any = None
    diff_image: np.ndarray | None = None

    @property
    def passed(self) -> bool:
        """Whether the case passed."""
        return self.status == "passed"


def _shape_of(value: Any) -> str:
    if isinstance(value, np.ndarray):
        return f"array of shape {value.shape} and dtype {value.dtype}"
    return type(value).__name__


def _as_unit_image(image: np.ndarray) -> np.ndarray:
    if image.dtype.kind in "ui":
        return image.astype(np.float64) / 255.0
    return image.astype(np.float64)


def _compare_images(exercise: Exercise, expected: np.ndarray, got: np.ndarray
                    ) -> tuple[bool, str, np.ndarray | None]:
    difference = np.abs(_as_unit_image(got) - _as_unit_image(expected))
    if difference.ndim == 3:
        difference = difference.max(axis=-1)
    within = difference <= exercise.pixel_tolerance + 1e-12
    fraction = float(within.mean()) if within.size else 1.0
    # The picture shows where the answer is off: red where beyond tolerance.
    picture = np.zeros((*difference.shape, 3), dtype=np.uint8)
    picture[..., 0] = np.where(within, 0, 255)
    picture[..., 1] = np.clip(difference * 255 * 4, 0, 255).astype(np.uint8) * within
    ok = fraction >= exercise.pixel_fraction
    message = (f"{100 * fraction:.2f}% of pixels within {255 * exercise.pixel_tolerance:.0f}/255 "
               f"(need {100 * exercise.pixel_fraction:.0f}%)")
    return ok, message, picture


def _compare(exercise: Exercise, expected: Any, got: Any) -> tuple[bool, str, np.ndarray | None]:
    if isinstance(expected, tuple):
        if not isinstance(got, tuple) or len(got) != len(expected):
            return False, (f"expected a tuple of {len(expected)} values; got "
                           f"{_shape_of(got)}"), None
        for i, (e, g) in enumerate(zip(expected, got, strict=True)):
            ok, message, picture = _compare(exercise, e, g)
            if not ok:
                return False, f"item {i}: {message}", picture
        return True, "", None
    if isinstance(expected, str) or expected is None or isinstance(expected, bool):
        ok = type(got) is type(expected) and got == expected
        return ok, "" if ok else f"expected {expected!r}; got {got!r}", None
    expected_array = np.asarray(expected)
    if isinstance(got, (str, tuple)) or got is None:
        return False, f"expected {_shape_of(expected_array)}; got {_shape_of(got)}", None
    got_array = np.asarray(got)
    if got_array.dtype == bool and expected_array.dtype != bool:
        return False, (f"expected numbers; got booleans ({_shape_of(got_array)}): True is "
                       "not 1.0 here"), None
    if got_array.shape != expected_array.shape:
        return False, (f"expected shape {expected_array.shape}; got shape {got_array.shape}"), None
    if exercise.compare == "image":
        return _compare_images(exercise, expected_array, got_array)
    if got_array.dtype.kind == "f" and not np.all(np.isfinite(got_array)):
        if not np.array_equal(np.isnan(got_array), np.isnan(expected_array.astype(float))):
            return False, "answer contains NaN or infinity where the reference does not", None
    if exercise.compare == "exact":
        ok = bool(np.array_equal(got_array, expected_array))
        return ok, "" if ok else "values differ", None
    ok = bool(np.allclose(got_array, expected_array, atol=exercise.atol, rtol=exercise.rtol,
                          equal_nan=True))
    if ok:
        return True, "", None
    worst = float(np.nanmax(np.abs(got_array.astype(float) - expected_array.astype(float))))
    return False, f"largest difference {worst:.3g} (tolerance {exercise.atol:g})", None


def compare_with_expected(exercise: Exercise, case: Case, index: int, *, got: Any = None,
          error: str | None = None, expected: Any = None) -> Outcome:
    """Judge an answer (or the name and message of what the call raised).

    `error` is ``"ExceptionName: message"`` when the student's call raised (the name as
    :func:`raised_name` writes it). A case that expects an exception class passes when
    that class or any subclass of it was raised (``LinAlgError`` for ``ValueError``).
    The caller passes `expected` already computed by the reference (see
    :func:`expected_answer`).
    """
    if error is not None:
        raised = _raised_classes(error)
        if raised[:1] == ("NotImplementedError",):
            return Outcome(case, index, "not attempted", "not attempted yet (the stub still "
                           "raises NotImplementedError)")
        if case.raises is not None and _raises_as_required(case, raised):
            said = case.raises if raised[0] == case.raises else \
                f"{raised[0]}, a {case.raises},"
            return Outcome(case, index, "passed", f"raised {said} as required")
        return Outcome(case, index, "error", f"raised {_shown(error)}", expected=expected)
    if case.raises is not None:
        return Outcome(case, index, "failed", f"should raise {case.raises}; returned a value "
                       "instead", expected=f"{case.raises} raised", got=got)
    try:
        got = plain(got)
    except NotPlainError as exc:
        return Outcome(case, index, "failed", str(exc), expected=expected)
    except (ValueError, TypeError, OverflowError, MemoryError, RecursionError) as exc:
        return Outcome(case, index, "failed", f"answer cannot be read as numbers "
                       f"({type(exc).__name__})", expected=expected)
    try:
        ok, message, picture = _compare(exercise, expected, got)
    except (ValueError, TypeError, OverflowError, FloatingPointError, MemoryError,
            RecursionError) as exc:  # e.g. an object array numpy cannot subtract
        return Outcome(case, index, "failed", f"answer cannot be compared with the "
                       f"reference's ({type(exc).__name__}: it is not plain numbers of the "
                       "expected kind)", expected=expected)
    return Outcome(case, index, "passed" if ok else "failed", message, expected=expected, got=got,
                   diff_image=picture)


def call_case(func: Any, case: Case) -> Any:
    """Call `func` on deep copies of the case's inputs.

    So a function that mutates its arguments cannot change the case for the next caller.
    """
    import copy

    return func(*copy.deepcopy(case.args), **copy.deepcopy(dict(case.kwargs)))


def expected_answer(exercise: Exercise, case: Case) -> Any:
    """Compute the reference's answer to a case, as plain data (None for ``raises``)."""
    if case.raises is not None:
        return None
    return plain(call_case(exercise.reference, case))
