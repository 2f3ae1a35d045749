"""Grading one submission: run each exercise in the sandbox, judge here, in plain data.

The :class:`Bundle` is what ``labkit assign`` wrote (the manifest), joined with the
registered :class:`~labkit.grading.Exercise` records; expected answers are computed once
by the references, in this trusted process. :func:`grade_submission` sends each
exercise's cell and inputs to a :class:`~labkit.grading.autograde.server_handle.ServerHandle` and
scores the plain answers that come back by the one rule of :mod:`labkit.grading.scoring`,
as ``labkit.check`` scores them in the notebook.
"""

from __future__ import annotations

import hashlib
import json
import re
import threading
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from labkit.grading.autograde._wire import NotPlain, decode, encode
from labkit.grading.autograde.server_handle import Limits, ServerHandle, ServerHandles, answer_limit
from labkit.grading.autograde.submission import load_submission
from labkit.grading.exercise import Case, Exercise
from labkit.grading.feedback import Feedback
from labkit.grading.judge import Outcome, expected_answer
from labkit.grading.notebook import collect_hidden_cases
from labkit.grading.scoring import (
    case_outcome,
    hidden_case,
    hidden_run_failure,
    run_failed,
    score,
    settle,
)
from labkit.grading.similarity import answer_of, apply_policy

__all__ = ["STATUSES", "USES_REFERENCE", "Bundle", "BundleError", "ExerciseResult",
           "SubmissionResult", "grade_submission"]

#: The note on an exercise whose solution reached for labkit beyond its building blocks.
USES_REFERENCE = "uses labkit's reference"
#: What the child's stand-in labkit says when it refuses a name (labkit.grading.blocks).
_REFUSED = re.compile(r"(labkit(?:\.[A-Za-z_][A-Za-z0-9_]*)*) is not available while ")

#: Every status a row of grades.csv can have.
STATUSES = ("passed", "partial", "failed", "error", "not attempted", "timeout", "crashed",
            "memory", "missing", "invalid")



class BundleError(ValueError):
    """The autograder folder is missing, malformed or names unknown exercises."""


@dataclass
class _Graded:
    """An exercise of the bundle, ready to grade: record, all cases, expected answers."""

    entry: Mapping[str, Any]
    exercise: Exercise
    cases: tuple[Case, ...]
    hidden_count: int
    _expected: list[Any] | None = None
    _lock: threading.Lock = field(default_factory=threading.Lock)

    _calls: list[bytes] | None = None
    _answer_limits: list[int] | None = None
    _stub_frame: list[Any] | None = None

    @property
    def stub_frame(self) -> Any:
        """Render a shader exercise's stub frame at its first case (None for Python).

        A first answer equal to it is the untouched stub.
        """
        if self.exercise.glsl is None:
            return None
        with self._lock:
            if self._stub_frame is None:
                case = self.cases[0]
                self._stub_frame = [self.exercise.glsl.render(self.exercise.glsl.stub_source,
                                                           *case.args, **case.kwargs)]
            return self._stub_frame[0]

    @property
    def expected(self) -> list[Any]:
        """The reference's answer to each case, computed once."""
        with self._lock:
            if self._expected is None:
                self._expected = [expected_answer(self.exercise, c) for c in self.cases]
            return self._expected

    @property
    def calls(self) -> list[bytes]:
        """Each case's inputs as a wire message, encoded once."""
        with self._lock:
            if self._calls is None:
                self._calls = [encode([tuple(c.args), dict(c.kwargs)]) for c in self.cases]
            return self._calls

    @property
    def answer_limits(self) -> list[int]:
        """The most bytes read for each case's answer (a multiple of the reference's)."""
        expected = self.expected
        with self._lock:
            if self._answer_limits is None:
                self._answer_limits = [answer_limit(e) for e in expected]
            return self._answer_limits


def _prepare(graded: _Graded) -> None:
    """Compute the expected answers and encode the inputs now.

    A case the reference cannot answer, or whose inputs are not plain data, is the
    instructor's to fix.
    """
    for index, case in enumerate(graded.cases):
        where = f"{graded.exercise.id}, {case.label(index)}"
        try:
            expected_answer(graded.exercise, case)
        except Exception as exc:
            raise BundleError(f"{where}: the reference fails on this case ({type(exc).__name__}:"
                              f" {exc})") from None
        if _not_plain_type(decode(encode([tuple(case.args), dict(case.kwargs)]))):
            raise BundleError(f"{where}: the inputs must be numbers, strings, lists, tuples, "
                              "dicts or numeric arrays")
    graded.expected  # noqa: B018  (computed once, here)
    graded.calls  # noqa: B018
    graded.answer_limits  # noqa: B018
    graded.stub_frame  # noqa: B018


class Bundle:
    """The autograder folder: manifest, exercises and their hidden cases.

    Raises
    ------
    BundleError
        When the folder has no readable manifest, or names an exercise this labkit
        does not know.
    """

    def __init__(self, folder: str | Path) -> None:
        from labkit.grading.assign import MANIFEST_FORMAT
        from labkit.grading.registry import CourseError, all_exercises

        self.folder = Path(folder)
        path = self.folder / "manifest.json"
        if not self.folder.is_dir():
            raise BundleError(f"autograder folder {self.folder} does not exist")
        try:
            raw = path.read_bytes()
            self.manifest = json.loads(raw)
        except (OSError, ValueError) as exc:
            raise BundleError(f"{path} cannot be read ({exc}); is {self.folder} what 'labkit "
                              "assign' wrote to OUT/autograder?") from None
        if not isinstance(self.manifest, dict) or \
                self.manifest.get("format") != MANIFEST_FORMAT:
            raise BundleError(f"{path} is not a {MANIFEST_FORMAT} manifest")
        self.sha256 = hashlib.sha256(raw).hexdigest()
        self.notebooks: list[dict[str, Any]] = self.manifest["notebooks"]
        self.course = self._course()
        try:
            known = all_exercises(self.course)
        except CourseError as exc:
            raise BundleError(f"the bundle's course exercises cannot be loaded: {exc}"
                              ) from None
        self.exercises: dict[str, _Graded] = {}
        for notebook in self.notebooks:
            for entry in notebook["exercises"]:
                exercise = known.get(entry["id"])
                if exercise is None:
                    raise BundleError(f"the bundle grades {entry['id']!r}, which neither this "
                                      "labkit nor the bundle's course declares")
                hidden = entry.get("hidden")
                hidden_cases = collect_hidden_cases(hidden["source"], entry["id"],
                                                    entry["function"]) if hidden else ()
                hidden_cases = tuple(hidden_case(c, i + 1) for i, c in enumerate(hidden_cases))
                graded = _Graded(entry, exercise, exercise.cases + hidden_cases,
                                 len(hidden_cases))
                _prepare(graded)
                self.exercises[entry["id"]] = graded

    def _course(self) -> Path | None:
        """Return the bundle's copy of the course's exercises module (``course/``).

        Its files are checked against the manifest's sha256; None when it carries none.
        The grader loads exercises from here only, never from where it happens to run.
        """
        listed = self.manifest.get("course")
        if not listed:
            return None
        folder = (self.folder / "course").resolve()  # the shader server runs elsewhere
        if not isinstance(listed, dict):
            raise BundleError(f"{self.folder / 'manifest.json'}: 'course' must map files to "
                              "their sha256")
        for name, digest in listed.items():
            path = folder / name
            try:
                data = path.read_bytes()
            except OSError as exc:
                raise BundleError(f"the bundle's course file {path} cannot be read "
                                  f"({exc.strerror or exc})") from None
            if hashlib.sha256(data).hexdigest() != digest:
                raise BundleError(f"the bundle's course file {path} differs from what "
                                  "'labkit assign' wrote; assign again")
        return folder

    def max_points(self, notebook: Mapping[str, Any] | None = None) -> float:
        """Full marks of a notebook (or of the only notebook; 0 when ambiguous)."""
        if notebook is None:
            notebook = self.notebooks[0] if len(self.notebooks) == 1 else None
        return float(notebook["total_points"]) if notebook else 0.0


@dataclass
class ExerciseResult:
    """One row of grades.csv, with the case-by-case feedback behind it (None when nothing ran)."""

    exercise: str
    points: float
    max_points: float
    status: str
    message: str
    feedback: Feedback | None = None
    seconds: float = 0.0
    notes: list[str] = field(default_factory=list)
    cases: int = 0
    hidden_cases: int = 0
    #: The answer in canonical form (:class:`labkit.grading.similarity.Answer`), or None.
    answer: Any = None

    def __post_init__(self) -> None:
        """Round the run time to 0.1 s: a run's time says no more than that."""
        self.seconds = round(self.seconds, 1)  # a run's time says no more than this


@dataclass
class SubmissionResult:
    """Every exercise of one submission (or why it is invalid, or could not be graded)."""

    name: str
    path: str
    notebook: str | None
    exercises: list[ExerciseResult] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    invalid: str | None = None
    max_points: float = 0.0
    seconds: float = 0.0
    peak_child_kb: int = 0
    #: Why the grader could not grade (or write) it: an ``error`` row, retried next run.
    error: str | None = None

    @property
    def points(self) -> float:
        """Sum the points of the submission's exercises."""
        return sum(e.points for e in self.exercises)


def _not_plain_type(value: Any) -> str | None:
    if isinstance(value, NotPlain):
        return value.type_name
    if isinstance(value, (tuple, list)):
        for item in value:
            found = _not_plain_type(item)
            if found:
                return found
    if isinstance(value, dict):
        return next((found for found in map(_not_plain_type, value.values()) if found), None)
    return None


def _outcome_of_reply(graded: _Graded, index: int, kind: str, value: Any) -> Outcome:
    case, exercise = graded.cases[index], graded.exercise
    not_plain = _not_plain_type(value) if kind == "ok" else None
    if not_plain:
        kind, value = "not plain", not_plain
    return case_outcome(exercise, case, index, kind, value, graded.expected[index],
                        stub_frame=graded.stub_frame if index == 0 else None)


def _refused_name(graded: _Graded, run: Any) -> str | None:
    """Return the labkit name the solution reached for beyond its building blocks.

    It is read where the cell or a public case met the refusal (a hidden case's text is
    never read).
    """
    texts = [run.cell_error or ""] + [str(value) for (kind, value), case in
                                      zip(run.answers, graded.cases, strict=False)
                                      if kind == "error" and not case.hidden]
    for text in texts:
        found = _REFUSED.search(text)
        if found and len(found[1]) <= 120:
            return found[1]
    return None


def _grade_exercise(servers: ServerHandle | ServerHandles, graded: _Graded, source: str | None,
                    limits: Limits) -> ExerciseResult:
    entry, exercise = graded.entry, graded.exercise
    points = float(entry["points"])
    if source is None:
        return ExerciseResult(exercise.id, 0.0, points, "missing",
                              f"no cell defines {exercise.function}() (the solution cell "
                              f"{entry['solution_cell']!r} was deleted or renamed)")
    graded.expected  # computed here, before the clock starts  # noqa: B018
    calls = graded.calls
    own = entry.get("limits") or {}
    limits = Limits(timeout=own.get("timeout", limits.timeout),
                    memory_mb=own.get("memory_mb", limits.memory_mb), fsize_mb=limits.fsize_mb,
                    disk_mb=limits.disk_mb)
    shader = exercise.glsl is not None
    server = servers.for_exercise(shader) if isinstance(servers, ServerHandles) else servers
    run = server.run(source, exercise.function, calls, limits, exercise=exercise.id,
                     answer_limits=graded.answer_limits,
                     glsl=exercise.id if shader else None, blocks=exercise.blocks)
    refused = None if shader else _refused_name(graded, run)
    if refused:  # whatever else it did
        blocks = ", ".join(exercise.blocks) or "none"
        return ExerciseResult(exercise.id, 0.0, points, "failed", USES_REFERENCE + (
            f" or another part of labkit: {refused} is not available while {exercise.id} is "
            f"graded (its building blocks: {blocks})"), seconds=run.seconds)
    if run.status != "ok":
        message = run.message
        if run.ended_at is not None and run.ended_at < len(graded.cases) and \
                graded.cases[run.ended_at].hidden:
            message = hidden_run_failure(run.status)  # nothing the child said is kept
        verdict = run_failed(run.status, exercise.function, message)
        return ExerciseResult(exercise.id, 0.0, points, verdict.status, verdict.message,
                              seconds=run.seconds)
    feedback = Feedback(exercise.id, max_points=points)
    for index, (kind, value) in enumerate(run.answers):
        feedback.outcomes.append(_outcome_of_reply(graded, index, kind, value))
    feedback.outcomes = settle(feedback.outcomes)
    verdict = score(graded.cases, feedback.outcomes, points)
    feedback.status, feedback.points, feedback.message = verdict.status, verdict.points, \
        verdict.message
    result = ExerciseResult(exercise.id, feedback.points, points, verdict.status,
                            verdict.message, feedback, run.seconds)
    if run.cell_error:
        result.notes.append(f"the cell raised {run.cell_error.split(' (line')[0]} after "
                            f"defining {exercise.function}(); the function was still graded")
    return result


def grade_submission(bundle: Bundle, servers: ServerHandle | ServerHandles, path: str | Path, *,
                     name: str, limits: Limits | None = None, copied: str = "flag"
                     ) -> SubmissionResult:
    """Grade one submission file; never raises for anything the file contains.

    `servers` run the exercises: one job's
    :class:`~labkit.grading.autograde.server_handle.ServerHandles` (a Python server and a
    shader server), or one ServerHandle for a bundle of one kind. Each
    answer is also compared, as text, with labkit's reference: a match is noted in the
    feedback and, with `copied` ``"zero"``, scores 0
    (:func:`labkit.grading.similarity.apply_policy`).
    """
    limits = Limits() if limits is None else limits
    started = time.monotonic()
    submission = load_submission(path, bundle.notebooks)
    result = SubmissionResult(name, str(path), None, max_points=bundle.max_points())
    if submission.invalid:
        result.invalid = submission.invalid
        result.seconds = round(time.monotonic() - started, 1)
        return result
    notebook = submission.notebook
    assert notebook is not None  # a valid submission always has its notebook
    result.notebook = notebook["name"]
    result.max_points = bundle.max_points(notebook)
    result.notes = list(submission.notes)
    for entry in notebook["exercises"]:
        graded = bundle.exercises[entry["id"]]
        located = submission.cells.get(entry["id"])
        source = located.source if located else None
        exercise_result = _grade_exercise(servers, graded, source, limits)
        apply_policy(exercise_result, answer_of(graded.exercise, source), copied)
        exercise_result.cases, exercise_result.hidden_cases = len(graded.cases), \
            graded.hidden_count
        exercise_result.notes[:0] = submission.exercise_notes.get(entry["id"], [])
        if exercise_result.notes:
            exercise_result.message += "; " + "; ".join(exercise_result.notes)
        result.exercises.append(exercise_result)
    result.seconds = round(time.monotonic() - started, 1)
    return result
