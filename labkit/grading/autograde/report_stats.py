"""The class report's figures as plain data: what ``summary.json`` holds.

Per exercise: how many submissions of its notebook had each outcome (:data:`OUTCOMES`),
the distribution of points, the median time its code ran, each case's pass rate (of the
submissions whose code ran that case; a case *stands out* when under half pass it and
its rate lies 25 points or more below the median of the exercise's other cases, as an
unfair hidden case would), and the commonest failure messages, grouped with their
numbers normalised (:func:`normalise`), each with one student to look at, and the
similarity of the answers: which match labkit's reference and which groups of students
gave the same answer (:mod:`labkit.grading.similarity`). Per student: the total and each
exercise's outcome. What the students' code wrote about a hidden case is no more than
feedback shows: a hidden case appears by its label ("hidden case 2") with a message of
the fixed hidden vocabulary (:data:`labkit.grading.scoring.HIDDEN_MESSAGES`); a recorded
message outside it (a record from an older labkit) is replaced by the vocabulary's word
for its status. The case's input is the instructor's own: the page (not this summary)
shows it in a column of its own, read from the bundle
(:func:`~labkit.grading.autograde.report.hidden_inputs`).
"""

from __future__ import annotations

import re
import statistics
import time
from collections.abc import Iterable
from typing import Any

import labkit
from labkit.grading.autograde.report_data import (
    NOT_RECORDED,
    ExerciseRecord,
    ResultsFolder,
    StudentRecord,
    _number,
    _text,
)
from labkit.grading.scoring import HIDDEN_MESSAGES
from labkit.grading.similarity import Answer, same_answers

__all__ = ["OUTCOMES", "SUMMARY_FORMAT", "normalise", "outcome_of", "summarise"]

#: The ``format`` field of summary.json.
SUMMARY_FORMAT = "labkit-class-summary/2"

#: An exercise's outcome for one submission, in the report's order: a status of
#: grades.csv (:data:`~labkit.grading.autograde.grader.STATUSES`), by the same word, or
#: "no result". "error": its code raised on every case (or the cell did not run);
#: "missing": the notebook has no cell defining the function; "no result": the notebook
#: should have it but the record lacks it (graded with an older bundle).
OUTCOMES = ("passed", "partial", "failed", "not attempted", "error", "timeout", "crashed",
            "memory", "missing", "no result")
_TOP_FAILURES = 8
_NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?(?!\w)")
_SLOT = "\ue000"  # where a number was, in a grouping key
_HIDDEN_FALLBACK = {"error": "raised an exception", "not attempted": HIDDEN_MESSAGES[-1]}


def normalise(message: str) -> str:
    """`message` with every number replaced by ``#``, so near-identical messages group.

    Examples
    --------
    >>> normalise("largest difference 0.31 (tolerance 1e-06)")
    'largest difference # (tolerance #)'
    >>> normalise("expected shape (2,); got shape (2, 3) in cube_face_uv2")
    'expected shape (#,); got shape (#, #) in cube_face_uv2'
    """
    return _NUMBER.sub("#", message)


def outcome_of(record: ExerciseRecord) -> str:
    """Return the :data:`OUTCOMES` entry of one exercise record (an unknown status is its own)."""
    if record.status in ("failed", "not attempted") and (
            record.message.startswith("not attempted")
            or (record.cases and record.cases[0]["status"] == "not attempted")):
        return "not attempted"
    return record.status or "no result"


def _shown(case: dict[str, Any]) -> str:
    message = " ".join((case["message"] or case["status"]).split())
    if case["hidden"] and message not in HIDDEN_MESSAGES:
        # a record older than the fixed vocabulary: say no more than the vocabulary would
        return _HIDDEN_FALLBACK.get(case["status"], "wrong value")
    return message


def _failures_of(record: ExerciseRecord, outcome: str) -> list[tuple[str, str]]:
    """(case label or "", message) for what went wrong in one exercise record."""
    if outcome in ("passed", "not attempted"):
        return []
    found = [(c["name"], _shown(c)) for c in record.cases or ()
             if c["status"] not in ("passed", "not attempted")]
    return found or [("", " ".join((record.message or outcome).split()))]


def _display(key: str, numbers: list[list[str]]) -> str:
    """Return the grouping key with each number slot filled: the number, or the range seen."""
    parts = key.split(_SLOT)
    text = parts[0]
    for slot, part in enumerate(parts[1:]):
        seen = sorted({n[slot] for n in numbers if slot < len(n)}, key=_number)
        if len(seen) <= 1:
            text += seen[0] if seen else "#"
        else:
            low, high = (f"{_number(n):.3g}" for n in (seen[0], seen[-1]))
            text += f"{low}–{high}"
        text += part
    return text


def _catalogue(runs: Iterable[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Exercise id -> notebook, points and cases, from the runs (a later run wins)."""
    found: dict[str, dict[str, Any]] = {}
    for run in runs:
        for notebook in run.get("notebooks") or ():
            if not isinstance(notebook, dict):
                continue
            for entry in notebook.get("exercises") or ():
                if not isinstance(entry, dict) or not _text(entry.get("id")):
                    continue
                cases = [{"name": _text(c.get("name")), "hidden": c.get("hidden") is True}
                         for c in entry.get("cases") or () if isinstance(c, dict)]
                found[_text(entry["id"])] = {"notebook": _text(notebook.get("name")) or None,
                                             "max_points": _number(entry.get("points")),
                                             "cases": cases}
    return found


def _exercise(exercise_id: str, entry: dict[str, Any], students: list[StudentRecord]
              ) -> dict[str, Any]:
    counts = dict.fromkeys(OUTCOMES, 0)
    points: list[float] = []
    seconds: list[float] = []
    cases = {c["name"]: {**c, "passed": 0, "ran": 0} for c in entry["cases"]}
    groups: dict[str, dict[str, Any]] = {}
    without_cases = 0
    for student in students:
        record = student.exercises.get(exercise_id)
        if record is None:
            counts["no result"] += 1
            continue
        outcome = outcome_of(record)
        counts[outcome] = counts.get(outcome, 0) + 1
        points.append(record.points)
        if record.seconds is not None and record.seconds >= 0 and outcome != "missing":
            seconds.append(record.seconds)
        without_cases += record.cases is None
        for case in record.cases or ():
            if case["status"] == "not attempted":  # the stub: the case did not run
                continue
            row = cases.setdefault(case["name"], {"name": case["name"], "hidden": case["hidden"],
                                                  "passed": 0, "ran": 0})
            row["ran"] += 1
            row["passed"] += case["status"] == "passed"
        for label, message in _failures_of(record, outcome):
            group = groups.setdefault(_NUMBER.sub(_SLOT, message),
                                      {"students": {}, "cases": {}, "numbers": []})
            group["students"].setdefault(student.folder, student)
            if label:
                group["cases"][label] = None
            group["numbers"].append(_NUMBER.findall(message))
    rates = {name: row["passed"] / row["ran"] for name, row in cases.items() if row["ran"]}
    for name, row in cases.items():
        row["pass_rate"] = rates.get(name)
        others = [rate for other, rate in rates.items() if other != name]
        row["stands_out"] = bool(name in rates and others and rates[name] < 0.5
                                 and statistics.median(others) - rates[name] >= 0.25)
    ordered = sorted(groups.items(), key=lambda kv: (-len(kv[1]["students"]), kv[0]))
    failures = []
    for key, group in ordered[:_TOP_FAILURES]:
        members = list(group["students"].values())
        example = next((s for s in members if s.has_feedback), members[0])
        failures.append({"message": _display(key, group["numbers"]),
                         "pattern": key.replace(_SLOT, "#"), "students": len(members),
                         "cases": sorted(group["cases"], key=list(cases).index),
                         "example": {"submission": example.submission,
                                     "feedback": _feedback(example)}})
    total = len(students)
    similarity = _similarity(exercise_id, students)
    distinct: dict[float, int] = {}
    for value in points:
        distinct[round(value, 6)] = distinct.get(round(value, 6), 0) + 1
    return {
        "id": exercise_id, "notebook": entry["notebook"], "max_points": entry["max_points"],
        "submissions": total, "outcomes": counts,
        "shares": {k: (v / total if total else 0.0) for k, v in counts.items()},
        "points": {"mean": statistics.fmean(points) if points else None,
                   "median": statistics.median(points) if points else None,
                   "counts": sorted(distinct.items())},
        "median_seconds": statistics.median(seconds) if seconds else None,
        "timed_runs": len(seconds), "without_case_verdicts": without_cases,
        "cases": list(cases.values()), "failures": failures,
        "more_failures": max(0, len(ordered) - _TOP_FAILURES), "similarity": similarity}


def _similarity(exercise_id: str, students: list[StudentRecord]) -> dict[str, Any]:
    """Find which answers match labkit's reference, and the groups of the same answer.

    The stub and a missing cell are no answer to compare.
    """
    answers, unrecorded = {}, 0
    for student in students:
        record = student.exercises.get(exercise_id)
        if record is None or outcome_of(record) in ("not attempted", "missing"):
            continue
        if record.answer == NOT_RECORDED:
            unrecorded += 1
        elif isinstance(record.answer, dict):
            answers[student.folder] = Answer(**record.answer)
    by_folder = {s.folder: s for s in students}

    def who(folder: str) -> dict[str, Any]:
        return {"submission": by_folder[folder].submission,
                "feedback": _feedback(by_folder[folder])}

    groups = same_answers(answers, key=lambda f: by_folder[f].submission)
    return {"compared": len(answers), "not_recorded": unrecorded,
            "matches_reference": [who(f) for f, a in sorted(
                answers.items(), key=lambda fa: by_folder[fa[0]].submission) if a.reference],
            "groups": [{**g, "students": [who(f) for f in g["students"]]} for g in groups]}


def _feedback(student: StudentRecord) -> str | None:
    return f"{student.folder}/feedback.html" if student.has_feedback else None


def _missing(exercises: list[dict[str, Any]], ungradable: int) -> list[str]:
    lines = []
    if ungradable:
        lines.append(f"{ungradable} submission(s) could not be graded; they head the students "
                     "table with the reason")
    for exercise in exercises:
        name, counts = exercise["id"], exercise["outcomes"]
        if not exercise["submissions"]:
            lines.append(f"{name}: no submission of {exercise['notebook']} was graded")
        if counts["missing"]:
            lines.append(f"{name}: missing from {counts['missing']} notebook(s) (no cell "
                         "defines its function); scored 0")
        if counts["no result"]:
            lines.append(f"{name}: {counts['no result']} submission(s) have no result for it "
                         "(graded with an older bundle?); rerun 'labkit grade --force'")
        if exercise["similarity"]["not_recorded"]:
            lines.append(f"{name}: {exercise['similarity']['not_recorded']} record(s) hold no "
                         "answer digest (graded by an older labkit), so the similarity section "
                         "leaves them out; rerun 'labkit grade --force' to compare them")
        if exercise["without_case_verdicts"]:
            lines.append(f"{name}: {exercise['without_case_verdicts']} record(s) hold no case "
                         "verdicts (graded by an older labkit), so its case pass rates leave "
                         "them out; rerun 'labkit grade --force' to fill them in")
    return lines


def _late(student: StudentRecord) -> dict[str, Any] | None:
    """Return the lateness the report shows.

    Seconds late, the penalty's share and points, and the points after it (the raw points
    stay ``points``).
    """
    late = student.late
    if not late:
        return None
    try:
        penalty = float(late.get("penalty_points") or 0.0)
        return {"late_seconds": float(late.get("late_seconds") or 0.0),
                "penalty": float(late.get("penalty") or 0.0), "penalty_points": penalty,
                "after_penalty": max(0.0, student.points - penalty),
                "extension": str(late.get("extension") or "")}
    except (TypeError, ValueError):
        return None


def summarise(folder: ResultsFolder) -> dict[str, Any]:
    """Every figure of the report, as JSON-ready data (the content of summary.json)."""
    graded = [s for s in folder.students if s.ungradable is None]
    catalogue = _catalogue(folder.runs)
    for student in graded:  # exercises no recorded run lists: from the records
        for record in student.exercises.values():
            catalogue.setdefault(record.exercise, {"notebook": None, "cases": [],
                                                   "max_points": record.max_points})
    exercises = []
    for exercise_id, entry in catalogue.items():
        students = [s for s in graded if exercise_id in s.exercises
                    or (entry["notebook"] is not None and s.notebook == entry["notebook"])]
        exercises.append(_exercise(exercise_id, entry, students))
    notebooks: dict[str, list[StudentRecord]] = {}
    for student in graded:
        notebooks.setdefault(student.notebook or "(unknown)", []).append(student)
    ordered = sorted(folder.students, key=lambda s: (s.ungradable is None, s.submission))
    ungradable = len(folder.students) - len(graded)
    return {
        "format": SUMMARY_FORMAT, "labkit": labkit.__version__,
        "generated_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "submissions": {"total": len(folder.students), "graded": len(graded),
                        "ungradable": ungradable},
        "notebooks": [{"name": name, "submissions": len(members),
                       "max_points": max(s.max_points for s in members),
                       "mean_points": statistics.fmean(s.points for s in members),
                       "median_points": statistics.median(s.points for s in members)}
                      for name, members in sorted(notebooks.items())],
        "exercises": exercises,
        "students": [{"submission": s.submission, "folder": s.folder, "feedback": _feedback(s),
                      "notebook": s.notebook, "points": s.points, "max_points": s.max_points,
                      "ungradable": s.ungradable, "student": s.student,
                      "late": _late(s),
                      "outcomes": {k: outcome_of(r) for k, r in s.exercises.items()}}
                     for s in ordered],
        "runs": [{k: v for k, v in run.items() if k != "notebooks"} for run in folder.runs],
        "missing": folder.problems + _missing(exercises, ungradable),
    }
