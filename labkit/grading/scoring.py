"""One scoring rule for every route: ``labkit.check``, ``labkit grade``, nbgrader, Gradescope.

Whoever ran the student's function (the notebook's kernel, the grader's sandbox, an
nbgrader autograde), what came back is judged here, case by case, into an
:class:`~labkit.grading.judge.Outcome`, and the outcomes are scored here into a status,
points and a message. So the same submission earns the same points everywhere.

The rule:

* the first case raising ``NotImplementedError`` is the untouched stub: **not attempted**,
  0 points, and no further case is run;
* otherwise every case is run and the exercise earns ``points * passed / cases``, the
  cases being the public ones and the hidden ones together; a later
  ``NotImplementedError`` is an error of that case ("a part is not written yet");
* a case that expects an exception (bad input) counts as passed only when at least one
  case that expects a value passed too: a function that only raises earns nothing;
* a shader is the untouched stub when its first frame is labkit's "not yet" picture,
  whatever its text (:func:`labkit.grading.shader_exercise.is_stub_frame`);
* a run that ends early (timed out, crashed, ran out of memory, the cell does not define
  the function) earns 0 points, whatever it answered before; one that ends during a
  hidden case is reported in the hidden vocabulary (:func:`hidden_run_failure`).

A hidden case is reported in a fixed vocabulary (:data:`HIDDEN_MESSAGES`): nothing in its
message is derived from the student's text (an exception's name or message) or from
the case's input and expected answer.
"""

from __future__ import annotations

import re
import traceback
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from labkit.grading.exercise import Case, Exercise
from labkit.grading.judge import Outcome, compare_with_expected, raised_name

__all__ = [
    "DEFAULT_TIMEOUT",
    "HIDDEN_MESSAGES",
    "HIDDEN_RUN_FAILURES",
    "RUN_FAILURES",
    "Score",
    "case_outcome",
    "error_text",
    "hidden_case",
    "hidden_run_failure",
    "run_failed",
    "score",
    "settle",
]

#: Seconds an exercise's calls may take together, in the notebook and in ``labkit grade``.
DEFAULT_TIMEOUT = 10.0

#: Statuses of a run that ended before its answers could be judged (0 points); the
#: sandbox may name others.
RUN_FAILURES = ("timeout", "crashed", "memory", "missing", "error")

#: Everything a hidden case's message can say, whatever the student's function did.
HIDDEN_MESSAGES = ("passed", "wrong value", "wrong shape", "wrong type",
                   "NaN or infinity where the reference has numbers",
                   "booleans instead of numbers", "answer is not numbers",
                   "should raise an exception", "raised an exception",
                   "counts only once a case that expects a value passes (raising on every "
                   "input is not an answer)",  # a passed "must raise" case, alone
                   "not written yet (raised NotImplementedError)")

#: How a run that ended during a hidden case is reported, by its status: nothing the
#: student's code said (its exit text, a frame it wrote, its exit code) is kept.
HIDDEN_RUN_FAILURES = {"timeout": "did not finish in time during a hidden case",
                       "memory": "ran out of memory during a hidden case",
                       "crashed": "crashed during a hidden case"}

_STUB_PICTURE_DRAWN = "NotImplementedError: it draws labkit's 'not yet' picture (the stub)"
_STUB_IN_A_PART = "raised NotImplementedError (a part of the function is not written yet)"
_ONLY_RAISES = HIDDEN_MESSAGES[-2]
_STUB_UNTOUCHED = "not attempted (the stub still raises NotImplementedError)"
# judge's message for a failed comparison -> the hidden vocabulary
_HIDDEN_FAILURE = (("expected shape", "wrong shape"), ("expected a tuple", "wrong type"),
                   ("answer contains NaN", HIDDEN_MESSAGES[4]),
                   ("expected numbers; got booleans", HIDDEN_MESSAGES[5]),
                   ("answer must be numbers", HIDDEN_MESSAGES[6]),
                   ("answer is nested", HIDDEN_MESSAGES[6]),
                   ("should raise", HIDDEN_MESSAGES[7]))


@dataclass(frozen=True)
class Score:
    """An exercise's verdict: its status, its points and the one-line message of grades.csv.

    The status is one of ``passed, partial, failed, error, not attempted`` or a
    :data:`RUN_FAILURES` status.
    """

    status: str
    points: float
    message: str


def error_text(exc: BaseException, filename: str | None = None) -> str:
    """Say what a call raised as every route does: ``"Name: message (line L of your cell, in f)"``.

    The line is the last one in `filename` (the student's cell). The name
    carries the exception's ancestry (:func:`~labkit.grading.judge.raised_name`), so a
    case expecting ``ValueError`` accepts ``LinAlgError`` wherever the call ran.

    Examples
    --------
    >>> error_text(ValueError("bad N"))
    'ValueError: bad N'
    >>> error_text(KeyError("N"))
    "KeyError (subclass of LookupError): 'N'"
    """
    try:
        message = str(exc)
    except Exception:
        message = "(its message could not be shown)"
    if len(message) > 300:
        message = message[:297] + "..."
    where = ""
    if filename is not None:
        for frame, line in reversed(list(traceback.walk_tb(exc.__traceback__))):
            if frame.f_code.co_filename == filename:
                where = f" (line {line} of your cell, in {frame.f_code.co_name})"
                break
    return f"{raised_name(exc)}: {message}{where}"


def hidden_case(case: Case, number: int) -> Case:
    """`case` as a hidden case: labelled ``hidden case <number>``, no hint, ``hidden=True``."""
    return Case(case.args, case.kwargs, f"hidden case {number}", "", case.raises, True)


def _hide(outcome: Outcome) -> Outcome:
    """Say the same verdict in the hidden vocabulary, with no input, answer or picture."""
    if outcome.status == "passed":
        message = "passed"
    elif outcome.status == "error":
        message = "raised an exception"
    elif outcome.status == "not attempted":
        message = HIDDEN_MESSAGES[-1]
    else:
        text = re.sub(r"^(item \d+: )+", "", outcome.message)
        message = next((said for start, said in _HIDDEN_FAILURE if text.startswith(start)),
                       "wrong value")
    return Outcome(outcome.case, outcome.index, outcome.status, message)


def case_outcome(exercise: Exercise, case: Case, index: int, kind: str, value: Any,
                 expected: Any, *, stub_frame: Any = None) -> Outcome:
    """Judge what one call gave.

    `kind` is ``"ok"`` with the answer as `value`, ``"error"`` with :func:`error_text`
    of what the call raised, or ``"not plain"`` with the type name of an answer that was
    not plain data. `expected` is the reference's answer to `case`; `stub_frame`, for a
    shader exercise, the stub's frame at this case: a frame equal to it is the untouched
    stub, as a Python stub's ``NotImplementedError`` is.
    """
    if kind == "ok" and stub_frame is not None:
        from labkit.grading.shader_exercise import is_stub_frame

        if is_stub_frame(value, stub_frame):
            kind, value = "error", _STUB_PICTURE_DRAWN
    if kind == "error":
        outcome = compare_with_expected(exercise, case, index, error=str(value), expected=expected)
        if outcome.status == "not attempted" and index > 0:
            outcome = Outcome(case, index, "error", _STUB_IN_A_PART, expected=expected)
    elif kind == "not plain":  # the grader's wire carried only this type name
        outcome = Outcome(case, index, "failed", f"answer must be numbers, arrays or tuples "
                          f"of them; got {value}", expected=expected)
    elif kind == "ok":
        outcome = compare_with_expected(exercise, case, index, got=value, expected=expected)
    else:
        raise ValueError(f"kind must be 'ok', 'error' or 'not plain'; got {kind!r}")
    return _hide(outcome) if case.hidden else outcome


def settle(outcomes: Sequence[Outcome]) -> list[Outcome]:
    """Fail each passed "must raise" case of `outcomes` when no case expecting a value passed.

    Refusing bad input is not an answer by itself. Both routes show the outcomes
    settled, so the cases listed agree with the points.

    Examples
    --------
    >>> cases = (Case(name="value"), Case(name="bad input", raises="ValueError"))
    >>> [o.status for o in settle([Outcome(cases[0], 0, "error", "ValueError: no"),
    ...                            Outcome(cases[1], 1, "passed")])]
    ['error', 'failed']
    """
    if any(o.passed and o.case.raises is None for o in outcomes):
        return list(outcomes)
    return [Outcome(o.case, o.index, "failed", _ONLY_RAISES, expected=o.expected)
            if o.passed else o for o in outcomes]


def score(cases: Sequence[Case], outcomes: Sequence[Outcome], max_points: float) -> Score:
    """Status, points and message of an exercise whose calls all came back.

    Examples
    --------
    >>> cases = (Case(name="a"), Case(name="b"))
    >>> s = score(cases, [Outcome(cases[0], 0, "passed"),
    ...                   Outcome(cases[1], 1, "error", _STUB_IN_A_PART)], 2.0)
    >>> s.status, s.points
    ('partial', 1.0)
    >>> score(cases, [Outcome(cases[0], 0, "not attempted")], 2.0).points
    0.0
    """
    if not outcomes or outcomes[0].status == "not attempted":
        return Score("not attempted", 0.0, _STUB_UNTOUCHED)
    outcomes = settle(outcomes)
    passed = sum(o.passed for o in outcomes)
    total = len(cases)
    if passed == total:
        status = "passed"
    elif passed:
        status = "partial"
    else:
        status = "error" if any(o.status == "error" for o in outcomes) else "failed"
    hidden = sum(c.hidden for c in cases)
    public_passed = sum(o.passed for o in outcomes if not o.case.hidden)
    text = f"{passed}/{total} cases passed (public {public_passed}/{total - hidden}"
    text += f", hidden {passed - public_passed}/{hidden})" if hidden else ")"
    failing = next((o for o in outcomes if not o.passed), None)
    if failing is not None:
        text += f"; {failing.case.label(failing.index)}: {failing.message or failing.status}"
    return Score(status, max_points * passed / total, text)


def hidden_run_failure(status: str) -> str:
    """Say how a run that ended during a hidden case ended, from its status alone.

    Examples
    --------
    >>> hidden_run_failure("crashed")
    'crashed during a hidden case'
    """
    return HIDDEN_RUN_FAILURES.get(status, "ended early during a hidden case")


def run_failed(status: str, function: str, message: str) -> Score:
    """Score a run that ended before its answers could be judged: 0 points.

    Examples
    --------
    >>> run_failed("timeout", "reflect", "did not finish within 10 s").message
    'reflect() did not finish within 10 s'

    """
    if status in ("ok", "passed", "partial", "failed", "not attempted"):
        raise ValueError(f"status must say how a run ended early, e.g. {RUN_FAILURES}; got "
                         f"{status!r}")
    text = f"{function}() {message}" if status not in ("missing", "error") else message
    return Score(status, 0.0, text)
