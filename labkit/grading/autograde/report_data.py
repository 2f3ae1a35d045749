"""What the class report reads from a results folder.

``labkit grade`` leaves, per submission, ``RESULTS/<folder>/grade.json`` (its rows, and
per exercise the status, points, run time and each case's verdict with the message
feedback shows) and, per run, an entry in ``RESULTS/runs.json`` (when, how long, the
workers, the sandbox layers, labkit's version and the bundle's exercises and cases).
:func:`load_results` reads them all back without trusting any of it: a folder whose
grading never finished, an unreadable record or one written by an older labkit becomes
a line saying what is missing, never an exception. The figures are computed from it by
:mod:`~labkit.grading.autograde.report_stats`.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

__all__ = ["NOT_RECORDED", "RUNS_FILE", "ExerciseRecord", "ReportError", "ResultsFolder",
           "StudentRecord", "load_results"]

#: The file under RESULTS that lists every grading run, oldest first.
RUNS_FILE = "runs.json"


class ReportError(ValueError):
    """RESULTS is not a folder that ``labkit grade --out`` wrote to."""


@dataclass
class ExerciseRecord:
    """One exercise of one submission, as grade.json recorded it.

    `cases` is each case's ``{"name", "hidden", "status", "message"}``; None when the
    record holds no case verdicts (written by a labkit older than the report).
    `seconds` is how long the exercise's code ran (None when not recorded). `answer` is
    the answer's canonical ``{"digest", "whole", "size", "reference"}``
    (:mod:`labkit.grading.similarity`): None when there was no answer to compare, and
    :data:`NOT_RECORDED` in a record older than the comparison.
    """

    exercise: str
    status: str
    points: float
    max_points: float
    message: str = ""
    seconds: float | None = None
    cases: list[dict[str, Any]] | None = None
    answer: dict[str, Any] | str | None = None


#: An :class:`ExerciseRecord`'s `answer` when grade.json does not say (an older labkit).
NOT_RECORDED = "not recorded"


def _answer(item: dict[str, Any]) -> dict[str, Any] | str | None:
    if "answer" not in item:
        return NOT_RECORDED
    answer = item["answer"]
    if not isinstance(answer, dict) or not isinstance(answer.get("digest"), str):
        return None
    size = answer.get("size")
    whole = answer.get("whole")
    return {"digest": answer["digest"][:64], "reference": answer.get("reference") is True,
            "size": size if isinstance(size, int) and not isinstance(size, bool) else 0,
            "whole": whole[:64] if isinstance(whole, str) else ""}


@dataclass
class StudentRecord:
    """One submission: its folder under RESULTS, its totals, or why it has no grade."""

    submission: str
    folder: str
    notebook: str | None
    points: float = 0.0
    max_points: float = 0.0
    ungradable: str | None = None
    exercises: dict[str, ExerciseRecord] = field(default_factory=dict)
    has_feedback: bool = False
    #: the student's id (None in records of an older labkit) and lateness, if recorded
    student: str | None = None
    late: dict[str, Any] | None = None


@dataclass
class ResultsFolder:
    """Everything the report is made from."""

    path: Path
    students: list[StudentRecord]
    runs: list[dict[str, Any]]
    problems: list[str]


def _number(value: Any, default: float = 0.0) -> float:
    if isinstance(value, bool):
        return default
    try:
        number = float(value)
    except (TypeError, ValueError, OverflowError):
        return default
    return number if number == number and abs(number) != float("inf") else default


def _text(value: Any) -> str:
    return value if isinstance(value, str) else ("" if value is None else str(value))


def _cases(value: Any) -> list[dict[str, Any]] | None:
    if not isinstance(value, list):
        return None
    return [{"name": _text(c.get("name")) or f"case {i + 1}", "hidden": c.get("hidden") is True,
             "status": _text(c.get("status")), "message": _text(c.get("message"))}
            for i, c in enumerate(value) if isinstance(c, dict)]


def _exercises(record: dict[str, Any]) -> dict[str, ExerciseRecord]:
    found: dict[str, ExerciseRecord] = {}
    details = record.get("exercises")
    if isinstance(details, list):
        for item in details:
            if isinstance(item, dict) and _text(item.get("exercise")):
                seconds = item.get("seconds")
                found[_text(item["exercise"])] = ExerciseRecord(
                    _text(item["exercise"]), _text(item.get("status")),
                    _number(item.get("points")), _number(item.get("max_points")),
                    _text(item.get("message")),
                    None if seconds is None else _number(seconds), _cases(item.get("cases")),
                    _answer(item))
        return found
    for row in record.get("rows") or ():  # an older record: grades.csv's rows alone
        if isinstance(row, dict) and _text(row.get("exercise")):
            found[row["exercise"]] = ExerciseRecord(
                row["exercise"], _text(row.get("status")), _number(row.get("points")),
                _number(row.get("max_points")), _text(row.get("message")), answer=NOT_RECORDED)
    return found


def _student(folder: Path, record: Any) -> StudentRecord:
    student = StudentRecord(folder.name, folder.name, None,
                            has_feedback=(folder / "feedback.html").is_file())
    if not isinstance(record, dict):
        student.ungradable = "its grade.json holds no record (rerun 'labkit grade --force')"
        return student
    student.submission = _text(record.get("submission")) or folder.name
    student.student = _text(record.get("student")) or None
    student.late = record.get("late") if isinstance(record.get("late"), dict) else None
    student.notebook = _text(record.get("notebook")) or None
    student.points = _number(record.get("score"))
    student.max_points = _number(record.get("max_points"))
    rows = [r for r in record.get("rows") or () if isinstance(r, dict)] \
        if isinstance(record.get("rows"), list) else []
    reason = _text(record.get("invalid")) or (
        f"the grader could not grade it: {_text(record['error'])}" if record.get("error")
        else "")
    whole = [r for r in rows if not _text(r.get("exercise"))]  # a row for the whole file
    if not reason and whole and len(whole) == len(rows):
        status = _text(whole[0].get("status")) or "invalid"
        reason = _text(whole[0].get("message")) or status
        if status != "invalid":
            reason = f"{status}: {reason}"
    if reason:
        student.ungradable = reason
        return student
    student.exercises = _exercises(record)
    if not student.exercises and student.notebook is None:
        student.ungradable = "its grade.json names no notebook and no exercise"
    return student


def _read_json(path: Path) -> tuple[Any, str]:
    try:
        return json.loads(path.read_text(encoding="utf-8")), ""
    except OSError as exc:
        return None, f"cannot be read ({exc.strerror or exc})"
    except ValueError as exc:
        return None, f"is not valid JSON ({exc})"


def _runs(path: Path, problems: list[str]) -> list[dict[str, Any]]:
    if not (path / RUNS_FILE).exists():
        problems.append(f"no {RUNS_FILE}: when, how and with which exercises the submissions "
                        "were graded is unknown (graded by an older labkit?)")
        return []
    runs, error = _read_json(path / RUNS_FILE)
    if error or not isinstance(runs, list):
        problems.append(f"{RUNS_FILE} {error or 'is not a list of runs'}; the runs are not "
                        "shown")
        return []
    return [run for run in runs if isinstance(run, dict)]


def load_results(path: str | Path) -> ResultsFolder:
    """Read every submission's record and the runs from a results folder.

    Raises
    ------
    ReportError
        When `path` is not a folder, or holds neither a graded submission nor a run.
    """
    path = Path(path)
    if not path.is_dir():
        raise ReportError(f"RESULTS must be the folder 'labkit grade --out' wrote; {path} "
                          f"{'is a file' if path.exists() else 'does not exist'}")
    problems: list[str] = []
    runs = _runs(path, problems)
    students = []
    for folder in sorted(p for p in path.iterdir() if p.is_dir() and not p.name.startswith(".")):
        grade_json = folder / "grade.json"
        if not grade_json.exists():
            if (folder / "results.json").exists() or (folder / "feedback.html").exists():
                students.append(StudentRecord(
                    folder.name, folder.name, None, has_feedback=False,
                    ungradable="grading did not finish (no grade.json); rerun 'labkit grade' "
                               "to grade it"))
            continue
        record, error = _read_json(grade_json)
        student = _student(folder, record)
        if error:
            student.ungradable = f"its grade.json {error}; rerun 'labkit grade --force'"
        students.append(student)
    if not students and not runs:
        raise ReportError(f"{path} holds no graded submission (no <folder>/grade.json) and no "
                          f"{RUNS_FILE}; run 'labkit grade AUTOGRADER_DIR SUBMISSION... --out "
                          f"{path}' first")
    return ResultsFolder(path, students, runs, problems)
