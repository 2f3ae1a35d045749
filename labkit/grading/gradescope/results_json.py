"""Gradescope's ``results.json`` for one graded submission.

Each exercise becomes two Gradescope tests: its public cases, ``visible``, and its hidden
cases, ``after_published`` (students see them once the instructor publishes grades).
The two share the exercise's points in proportion to their cases, and add up to exactly
what ``labkit grade`` gave the exercise; a hidden test's output uses the fixed words of
:data:`labkit.grading.scoring.HIDDEN_MESSAGES` only.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from labkit.grading.autograde.grader import ExerciseResult, SubmissionResult
from labkit.grading.scoring import RUN_FAILURES

__all__ = ["merge_results", "results_json"]

_ICONS = {"passed": "✔", "failed": "✘", "error": "⚠", "not attempted": "…"}


def _lines(exercise: ExerciseResult, hidden: bool) -> list[str]:
    if exercise.feedback is None:
        return []
    return [f"{_ICONS.get(o.status, '?')} {o.case.label(o.index)}: {o.status}"
            + (f" — {o.message}" if o.message else "")
            for o in exercise.feedback.outcomes if o.case.hidden == hidden]


def _tests(exercise: ExerciseResult) -> list[dict[str, Any]]:
    total = exercise.cases or 1
    public = total - exercise.hidden_cases
    # shown to two decimals (1.64, not 1.636364); the hidden test takes the rest, so the
    # two add up to the exercise's points, and the submission's score is exact
    public_max = round(exercise.max_points * public / total, 2)
    scored = exercise.feedback is not None and exercise.status not in (
        "not attempted", *RUN_FAILURES)
    outcomes = exercise.feedback.outcomes if exercise.feedback is not None else []
    public_passed = sum(o.passed for o in outcomes if not o.case.hidden)
    public_score = round(exercise.max_points * public_passed / total, 2) if scored else 0.0
    passed = "passed" if exercise.status == "passed" else "failed"
    if scored:  # what the hidden cases did is the hidden test's to say
        head = f"{exercise.status}: {public_passed}/{public} public cases passed"
        head += "".join(f"; {note}" for note in exercise.notes)
    else:
        head = f"{exercise.status}: {exercise.message}"
    tests = [{"name": f"{exercise.exercise}: public cases", "score": public_score,
              "max_score": public_max, "status": passed, "visibility": "visible",
              "output": "\n".join([head, *_lines(exercise, hidden=False)]),
              "tags": [exercise.status]}]
    if exercise.hidden_cases:
        hidden_passed = sum(o.passed for o in outcomes if o.case.hidden)
        text = (f"{hidden_passed}/{exercise.hidden_cases} hidden cases passed" if scored else
                f"{exercise.status}: the hidden cases were not judged")
        tests.append({"name": f"{exercise.exercise}: hidden cases",
                      "score": round(exercise.points - public_score, 6),
                      "max_score": round(exercise.max_points - public_max, 6),
                      "status": passed, "visibility": "after_published",
                      "output": "\n".join([text, *_lines(exercise, hidden=True)]),
                      "tags": [exercise.status]})
    return tests


def results_json(result: SubmissionResult) -> dict[str, Any]:
    """Gradescope's autograder results for one submission (see the module docs)."""
    tests = [test for exercise in result.exercises for test in _tests(exercise)]
    for number, test in enumerate(tests, start=1):
        test["number"] = str(number)
    output = result.error or result.invalid or "\n".join(result.notes)
    return {"score": round(result.points, 6), "execution_time": round(result.seconds, 3),
            "output": output, "visibility": "visible", "stdout_visibility": "hidden",
            "tests": tests}


def merge_results(parts: Sequence[dict[str, Any]], *, output: str = "") -> dict[str, Any]:
    """One results.json from those of several notebooks of one submission.

    Examples
    --------
    >>> merge_results([{"score": 1.5, "tests": [{"name": "a"}], "output": "",
    ...                 "execution_time": 0.5}])["score"]
    1.5
    >>> merge_results([], output="no notebook")["output"]
    'no notebook'
    """
    tests = [dict(test) for part in parts for test in part.get("tests", [])]
    for number, test in enumerate(tests, start=1):
        test["number"] = str(number)
    texts = [output] + [part["output"] for part in parts if part.get("output")]
    return {"score": round(sum(part.get("score", 0.0) for part in parts), 6),
            "execution_time": round(sum(part.get("execution_time", 0.0) for part in parts), 3),
            "output": "\n".join(t for t in texts if t), "visibility": "visible",
            "stdout_visibility": "hidden", "tests": tests}
