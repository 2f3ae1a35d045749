"""``labkit.check``: run an exercise's cases on a student's function, in the notebook."""

from __future__ import annotations

import traceback
from collections.abc import Callable, Iterable
from typing import Any

from labkit.grading.exercise import Case
from labkit.grading.feedback import Report
from labkit.grading.judge import call_case, expected_answer, judge
from labkit.grading.registry import get_exercise

__all__ = ["check", "solution_or_reference"]


def _error_text(exc: BaseException) -> str:
    where = traceback.extract_tb(exc.__traceback__)
    line = f" (line {where[-1].lineno} of {where[-1].name})" if where else ""
    return f"{type(exc).__name__}: {exc}{line}"


def check(exercise_id: str, func: Callable[..., Any], *, cases: Iterable[Case] | None = None,
          hidden: bool = False) -> Report:
    """Run the exercise's public cases (or `cases`) on `func` and report.

    The report shows each case passed or failed, the failing input, expected vs got and
    a hint; in Jupyter it renders as HTML. A stub that still raises
    ``NotImplementedError`` is reported as "not attempted". With ``hidden=True`` the
    inputs of failing cases are not shown (the master notebooks' hidden tests).

    Examples
    --------
    >>> def lambert(N, L):
    ...     raise NotImplementedError
    >>> check("basics.lambert", lambert).status
    'not attempted'
    """
    exercise = get_exercise(exercise_id)
    if not callable(func):
        raise TypeError(f"func must be your function (e.g. {exercise.function}); got "
                        f"{func!r}")
    chosen = tuple(exercise.cases if cases is None else cases)
    if hidden:
        chosen = tuple(Case(c.args, c.kwargs, c.name, "", c.raises, True) for c in chosen)
    report = Report(exercise_id, max_points=exercise.points)
    for index, case in enumerate(chosen):
        expected = expected_answer(exercise, case)
        try:
            got = call_case(func, case)
        except Exception as exc:  # the student's bug is what we report
            outcome = judge(exercise, case, index, error=_error_text(exc), expected=expected)
        else:
            outcome = judge(exercise, case, index, got=got, expected=expected)
        report.outcomes.append(outcome)
        if outcome.status == "not attempted":
            break
    passed = sum(o.passed for o in report.outcomes)
    attempted = report.status != "not attempted"
    report.points = exercise.points * passed / len(chosen) if attempted else 0.0
    return report


def solution_or_reference(exercise_id: str, func: Callable[..., Any]) -> Callable[..., Any]:
    """Return the student's `func` once written, else the reference (and say so).

    Demo cells call this so a student copy runs top to bottom before any exercise is
    solved.

    Examples
    --------
    >>> def lambert(N, L):
    ...     raise NotImplementedError
    >>> f = solution_or_reference("basics.lambert", lambert)
    labkit: basics.lambert is not written yet, so this cell uses labkit's reference.
    >>> float(f([0, 0, 1], [0, 0, 1]))
    1.0
    """
    exercise = get_exercise(exercise_id)
    case = exercise.cases[0]
    try:
        call_case(func, case)
    except NotImplementedError:
        print(f"labkit: {exercise_id} is not written yet, so this cell uses labkit's reference.")
        return exercise.reference
    except Exception as exc:
        print(f"labkit: your {exercise.function} raised {type(exc).__name__}: {exc}; this cell "
              "uses labkit's reference until it works.")
        return exercise.reference
    return func
