"""``labkit grade --nbgrader COURSE_DIR ASSIGNMENT``: an nbgrader course graded in the sandbox.

``nbgrader autograde`` runs the student's whole notebook in one kernel and the hidden
tests after it, in that same kernel: a solution cell can replace ``labkit.check`` (full
marks for nothing) or print the arguments it is called with (the hidden inputs, kept in
the autograded notebook that ``nbgrader generate_feedback`` hands to the student). This
route keeps nbgrader's folders, gradebook and tools, and grades with ``labkit grade``:

1. **The bundle.** Each notebook of the assignment in the gradebook is turned by ``labkit
   assign`` from its master, ``source/<assignment>/<notebook>.ipynb``, into a bundle in a
   temporary folder of the grader's own (student code cannot read it). nbgrader names a
   notebook by its file, so every submitted file is graded against the master of the
   same name, one bundle per notebook.
2. **Grading.** Each ``submitted/<student>/<assignment>/<notebook>.ipynb`` (a regular file
   within labkit's size cap; a link or anything else is refused and scores 0) is copied to
   ``RESULTS/.submitted/<notebook>/<student>.ipynb`` and graded by ``labkit grade`` into
   ``RESULTS/<notebook>/`` (grades.csv, the class report, a feedback page per student),
   so each exercise runs in its own sandboxed process and is judged in the grader. A
   rerun regrades only what changed.
3. **The gradebook**, through :class:`nbgrader.api.Gradebook` as ``nbgrader autograde``
   fills it: the student created when new, the submission with the time in
   ``timestamp.txt``, each exercise's hidden-tests grade cell given labkit's points as
   its ``auto_score`` (a manual score the instructor gave is kept and flagged for review),
   solution cells left unchanged commented "No response.", and nbgrader's own
   :class:`~nbgrader.preprocessors.AssignLatePenalties` applied. A grade cell that is not
   a labkit exercise's is left for manual grading. A notebook not handed in scores 0.
4. **The autograded notebook**, ``autograded/<student>/<assignment>/<notebook>.ipynb``:
   the submission sanitized by nbgrader's own preprocessors (outputs cleared, locked
   cells and their metadata restored from the gradebook), then each check cell given the
   public cases' verdicts and each hidden-tests cell the hidden ones, in the fixed
   vocabulary of :mod:`labkit.grading.scoring`, with its points as the cell's value
   (nbgrader's partial credit). A hidden-tests cell's source becomes a comment: nbgrader
   would have restored the tests, and ``generate_feedback`` would show their inputs to
   the student. No output of the student's code is kept. ``timestamp.txt`` is copied, so
   formgrader, ``nbgrader generate_feedback`` and ``nbgrader export`` work as after
   ``nbgrader autograde``.
"""

from __future__ import annotations

import argparse
import html
import json
import logging
import os
import re
import stat
import sys
import tempfile
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from labkit.grading._files import Refused, read_regular
from labkit.grading.autograde.grader import STATUSES, BundleError
from labkit.grading.autograde.options import add_run_options, limits_from
from labkit.grading.autograde.results import atomic_write, clean_text
from labkit.grading.autograde.server_handle import Limits
from labkit.grading.notebook import MAX_NOTEBOOK_BYTES
from labkit.grading.scoring import HIDDEN_MESSAGES
from labkit.grading.similarity import COPIED_POLICIES, MATCHES_REFERENCE

__all__ = ["NbgraderError", "grade_course", "main"]

#: What an exercise that ran but could not be judged case by case shows, by status: the
#: grader's own words, never the student's.
_FIXED = {"timeout": "did not finish within the time limit",
          "crashed": "the process running it ended abnormally",
          "memory": "ran out of memory",
          "missing": "no cell defines the function (the solution cell was deleted or "
                     "renamed)",
          "not attempted": "the stub still raises NotImplementedError",
          "error": "could not be run",
          "failed": "earned no points",
          "invalid": "this notebook could not be graded"}

_TIMESTAMP_BYTES = 1024
_SANITIZERS = ("ClearOutput", "DeduplicateIds", "OverwriteKernelspec", "OverwriteCells",
               "CheckCellMetadata")


class NbgraderError(ValueError):
    """The course cannot be graded as asked: the message says what to fix.

    For example no gradebook entry, or no master.
    """


@dataclass
class _Notebook:
    """One notebook of the assignment: its bundle and which cells are whose."""

    name: str
    bundle: Path
    hidden: dict[str, tuple[str, int]]  # hidden-tests grade_id -> (exercise, hidden cases)
    checks: dict[str, str]  # check cell grade_id -> exercise
    points: dict[str, float]  # exercise -> points


@dataclass
class _Graded:
    """A student's notebook as graded: labkit's record, or why it has none."""

    record: dict[str, Any] | None = None
    problem: str | None = None  # refused before grading (a link, too big)
    staged: Path | None = None


@dataclass
class _Run:
    warnings: list[str] = field(default_factory=list)
    failed: list[str] = field(default_factory=list)
    scores: dict[tuple[str, str], tuple[float, float]] = field(default_factory=dict)


def _require_nbgrader() -> None:
    try:
        import nbgrader.api  # noqa: F401
    except ImportError as exc:
        raise NbgraderError(f"--nbgrader needs nbgrader installed in this environment "
                            f"(pip install 'nbgrader>=0.9'); importing it failed: {exc}"
                            ) from None


def _course(course_dir: Path) -> tuple[Any, Any]:
    """Return the course's nbgrader configuration and CourseDirectory.

    The configuration is its nbgrader_config.py, rooted at `course_dir` whatever the file
    says.
    """
    from nbgrader.coursedir import CourseDirectory
    from traitlets.config import Config
    from traitlets.config.loader import PyFileConfigLoader

    if not course_dir.is_dir():
        raise NbgraderError(f"COURSE_DIR must be an nbgrader course folder; {course_dir} "
                            "is not a folder")
    config = Config()
    if (course_dir / "nbgrader_config.py").is_file():
        try:
            config = PyFileConfigLoader("nbgrader_config.py", path=str(course_dir)
                                        ).load_config()
        except Exception as exc:  # the instructor's file: say where it fails
            raise NbgraderError(f"{course_dir / 'nbgrader_config.py'} cannot be loaded "
                                f"({type(exc).__name__}: {exc})") from None
    coursedir = CourseDirectory(config=config)
    coursedir.root = str(course_dir.resolve())
    return config, coursedir


def _sqlite_file(db_url: str) -> Path | None:
    return Path(db_url[len("sqlite:///"):]) if db_url.startswith("sqlite:///") else None


def _students(coursedir: Any, assignment: str, wanted: Sequence[str] | None) -> list[str]:
    """List the students with a submitted/<student>/<assignment>/ folder.

    They are found as nbgrader finds them (its directory structure, hidden names skipped).
    """
    import glob

    pattern = coursedir.format_path(coursedir.submitted_directory, "*", assignment)
    regex = re.compile(coursedir.format_path(coursedir.submitted_directory,
                                             "(?P<student>[^/]+)", re.escape(assignment),
                                             escape=True))
    found = []
    for folder in sorted(glob.glob(pattern)):
        match = regex.fullmatch(folder)
        if match and os.path.isdir(folder) and not os.path.islink(folder):
            student = match.group("student")
            if not student.startswith(".") and student.strip() == student:
                found.append(student)
    if wanted:
        missing = sorted(set(wanted) - set(found))
        if missing:
            folder = coursedir.format_path(coursedir.submitted_directory, missing[0],
                                           assignment)
            raise NbgraderError(f"--student {missing[0]!r}: no folder {folder}")
        found = [s for s in found if s in set(wanted)]
    return found


def _bundles(coursedir: Any, assignment: str, names: Sequence[str],
             gradebook_cells: Mapping[str, Mapping[str, float]], folder: Path,
             warn: Any) -> list[_Notebook]:
    """Make one labkit bundle per notebook from the masters in source/<assignment>/.

    Each is checked against the grade cells nbgrader recorded for them.
    """
    from labkit._errors import AssignError
    from labkit.grading.assign import assign

    source = Path(coursedir.format_path(coursedir.source_directory, ".", assignment))
    notebooks = []
    for name in names:
        master = source / f"{name}.ipynb"
        if not master.is_file():
            raise NbgraderError(f"the gradebook lists notebook {name!r} of {assignment!r}, "
                                f"but its master {master} is missing")
        try:
            manifest = assign([master], folder / name, warn=None)
        except AssignError as exc:
            raise NbgraderError(f"the master {master} is not a labkit master: {exc}"
                                ) from None
        entry = manifest["notebooks"][0]
        hidden, points = {}, {}
        for exercise in entry["exercises"]:
            points[exercise["id"]] = float(exercise["points"])
            if exercise["hidden"] is None:
                warn(f"{name}: exercise {exercise['id']} has no hidden-tests cell, so "
                     "nbgrader has no grade cell for its points; it is graded in "
                     f"RESULTS/{name}/ only")
                continue
            cell = exercise["hidden"]["grade_id"]
            recorded = gradebook_cells[name].get(cell)
            if recorded is None or float(recorded) != float(exercise["points"]):
                raise NbgraderError(
                    f"the gradebook's notebook {name!r} does not match its master (grade "
                    f"cell {cell!r}: {'missing' if recorded is None else recorded} points "
                    f"in the gradebook, {exercise['points']:g} in {master}); run 'nbgrader "
                    f"generate_assignment {assignment} --force' to record the master again")
            hidden[cell] = (exercise["id"], int(exercise["hidden"]["cases"]))
        others = sorted(set(gradebook_cells[name]) - set(hidden))
        if others:
            warn(f"{name}: grade cell(s) {', '.join(others)} grade no labkit exercise; "
                 "they are left for manual grading in formgrader")
        checks = {c["grade_id"]: c["exercise"] for c in entry["locked_cells"]
                  if c["role"] == "check" and c["exercise"] and c["grade_id"]}
        notebooks.append(_Notebook(name, folder / name / "autograder", hidden, checks,
                                   points))
    return notebooks


def _copy_regular(source: Path, target: Path, limit: int) -> str | None:
    """Copy `source` to `target` if it is a regular file of at most `limit` bytes.

    It is read by :func:`labkit.grading._files.read_regular` (opened without following a
    link); otherwise this says why not.
    """
    try:
        data = read_regular(source, limit)
    except Refused as refused:
        return {"missing": "missing", "link": "is a symbolic link, not a file",
                "unreadable": f"cannot be read ({refused.detail})",
                "not regular": "is not a regular file"}.get(
                    refused.reason, f"is larger than {limit // 2**20} MB")
    target.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(target, data)
    return None


def _grade_notebook(notebook: _Notebook, students: Sequence[str], coursedir: Any,
                    assignment: str, results: Path, options: Mapping[str, Any],
                    run: _Run) -> dict[str, _Graded]:
    """Stage every student's copy of `notebook` and grade them with ``labkit grade``."""
    from labkit.grading.autograde.scheduler import grade

    staging = results / ".submitted" / notebook.name
    graded: dict[str, _Graded] = {}
    by_path: dict[str, str] = {}
    for student in students:
        submitted = Path(coursedir.format_path(coursedir.submitted_directory, student,
                                               assignment)) / f"{notebook.name}.ipynb"
        staged = staging / f"{student}.ipynb"
        problem = _copy_regular(submitted, staged, MAX_NOTEBOOK_BYTES)
        if problem is not None:
            staged.unlink(missing_ok=True)
            graded[student] = _Graded(problem=problem)
            continue
        graded[student] = _Graded(staged=staged)
        by_path[clean_text(staged.name)] = student
    for stale in staging.glob("*.ipynb") if staging.is_dir() else ():
        if clean_text(stale.name) not in by_path:
            stale.unlink(missing_ok=True)
    if not by_path:
        return graded
    out = results / notebook.name
    to_grade = [path for s in by_path.values() if (path := graded[s].staged) is not None]
    stats = grade(notebook.bundle, to_grade, out, **options)
    for warning in stats.warnings:
        if warning not in run.warnings:
            run.warnings.append(warning)
    for path in out.rglob("grade.json"):
        try:
            record = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        # staged files are named after their students, all in one folder: the file's
        # name says whose record it is, whether the record keeps its path whole or not
        where = record.get("path") if isinstance(record, dict) else None
        owner = by_path.get(clean_text(os.path.basename(where))) \
            if isinstance(where, str) else None
        earlier = graded[owner].record if owner is not None else None
        if owner is not None and (earlier is None or str(record.get("graded_at", "")) >=
                                  str(earlier.get("graded_at", ""))):
            graded[owner].record = record  # the latest, should a renamed folder linger
    for student, item in graded.items():
        if item.staged is not None and (item.record is None or item.record.get("error")):
            run.failed.append(f"{student}/{notebook.name}")
    return graded


def _rows(record: Mapping[str, Any] | None) -> dict[str, Mapping[str, Any]]:
    if not record or record.get("invalid") or record.get("error"):
        return {}
    return {row["exercise"]: row for row in record.get("rows", ()) if row.get("exercise")}


def _details(record: Mapping[str, Any] | None) -> dict[str, Mapping[str, Any]]:
    if not record:
        return {}
    return {d["exercise"]: d for d in record.get("exercises", ()) if isinstance(d, dict)}


def _status(row: Mapping[str, Any] | None) -> str:
    status = row.get("status") if row else None
    return status if status in STATUSES else "error"


def _summary(exercise: str, row: Mapping[str, Any] | None, detail: Mapping[str, Any] | None,
             points: float) -> str:
    """One line in the grader's words: status, points, cases passed."""
    status = _status(row)
    earned = float(row["points"]) if row else 0.0
    cases = list(detail.get("cases", ())) if detail else []
    text = f"{exercise}: {status} — {earned:.3g}/{points:g} points"
    if cases and status != "not attempted":
        public = [c for c in cases if not c.get("hidden")]
        hidden = [c for c in cases if c.get("hidden")]
        passed = [c for c in cases if c.get("status") == "passed"]
        text += (f"; {len(passed)}/{len(cases)} cases passed (public "
                 f"{sum(c.get('status') == 'passed' for c in public)}/{len(public)}, hidden "
                 f"{sum(c.get('status') == 'passed' for c in hidden)}/{len(hidden)})")
    else:
        text += f"; {_FIXED.get(status, _FIXED['error'])}"
    return text


def _case_lines(detail: Mapping[str, Any] | None, hidden: bool) -> list[str]:
    """Each case's verdict; a hidden case only in the fixed vocabulary."""
    lines: list[str] = []
    for number, case in enumerate(detail.get("cases", ()) if detail else (), 1):
        if bool(case.get("hidden")) != hidden:
            continue
        status = case.get("status") if case.get("status") in STATUSES else "error"
        message = str(case.get("message") or "")
        if hidden:  # numbered here, worded only from the fixed vocabulary
            message = message if message in HIDDEN_MESSAGES else status
            lines.append(f"hidden case {len(lines) + 1}: {message}")
        else:
            label = str(case.get("name") or f"case {number}")
            message = message if len(message) <= 300 else message[:297] + "..."
            lines.append(f"{label}: {status}" + (f" — {message}" if message else ""))
    return lines


def _verdict_output(summary: str, lines: Sequence[str], status: str) -> dict[str, Any]:
    """Return a display_data output: the summary and the case lines, as text and as HTML."""
    items = "".join(f"<li>{html.escape(line)}</li>" for line in lines)
    page = (f"<div class='labkit-feedback {status.replace(' ', '-')}'><b>"
            f"{html.escape(summary)}</b><ul>{items}</ul><p>Graded by labkit grade in its "
            "sandbox.</p></div>")
    return {"output_type": "display_data", "metadata": {},
            "data": {"text/plain": "\n".join([summary, *(f"  {x}" for x in lines)]),
                     "text/html": page}}


def _hidden_source(exercise: str, cases: int) -> str:
    return (f"# The {cases} hidden case(s) of {exercise} were graded by 'labkit grade "
            "--nbgrader'\n# in its sandbox; their inputs are kept in the source notebook, "
            "not here.\n")


def _preprocess(classes: Iterable[str], nb: Any, resources: dict[str, Any], config: Any,
                log: logging.Logger) -> Any:
    import nbgrader.preprocessors as preprocessors

    for name in classes:
        nb, resources = getattr(preprocessors, name)(config=config, log=log).preprocess(
            nb, resources)
    return nb


def _autograded(notebook: _Notebook, student: str, item: _Graded, coursedir: Any,
                config: Any, assignment: str, log: logging.Logger) -> None:
    """Write autograded/<student>/<assignment>/<notebook>.ipynb.

    It is the sanitized submission with labkit's verdicts as the check and hidden cells'
    outputs; solution cells left as released ("No response.") are noted in the gradebook.
    """
    import nbformat
    from nbgrader import utils
    from nbgrader.api import Gradebook

    assert item.staged is not None  # only a staged notebook is written back
    text = item.staged.read_text(encoding="utf-8", errors="replace")
    nb = nbformat.reads(text, as_version=4)
    resources = {"nbgrader": {"notebook": notebook.name, "assignment": assignment,
                              "student": student, "db_url": coursedir.db_url}}
    nb = _preprocess(_SANITIZERS, nb, resources, config, log)
    rows, details = _rows(item.record), _details(item.record)
    with Gradebook(coursedir.db_url, coursedir.course_id) as gradebook:
        for cell in nb.cells:
            if utils.is_solution(cell) or utils.is_task(cell):
                comment = gradebook.find_comment(cell.metadata.nbgrader["grade_id"],
                                                 notebook.name, assignment, student)
                unchanged = cell.metadata.nbgrader.get("checksum") == \
                    utils.compute_checksum(cell)
                comment.auto_comment = "No response." if unchanged and \
                    not utils.is_task(cell) else None
        gradebook.db.commit()
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        cell.outputs, cell.execution_count = [], None
        name = cell.get("metadata", {}).get("nbgrader", {}).get("grade_id")
        if name in notebook.hidden:
            exercise, count = notebook.hidden[name]
            row = rows.get(exercise)
            summary = _summary(exercise, row, details.get(exercise), notebook.points[exercise])
            cell.source = _hidden_source(exercise, count)
            earned = float(row["points"]) if row else 0.0
            cell.outputs = [
                nbformat.from_dict(_verdict_output(summary, _case_lines(
                    details.get(exercise), hidden=True), _status(row))),
                nbformat.from_dict({"output_type": "execute_result", "execution_count": None,
                                    "metadata": {}, "data": {"text/plain": repr(earned)}})]
        elif name in notebook.checks:
            exercise = notebook.checks[name]
            row = rows.get(exercise)
            summary = _summary(exercise, row, details.get(exercise), notebook.points[exercise])
            lines = _case_lines(details.get(exercise), hidden=False)
            answer = (details.get(exercise) or {}).get("answer")
            if isinstance(answer, dict) and answer.get("reference"):
                lines.append(f"{MATCHES_REFERENCE} (after normalising names, comments and "
                             "layout)")
            cell.outputs = [nbformat.from_dict(_verdict_output(summary, lines, _status(row)))]
    nb = _preprocess(["CheckCellMetadata"], nb, resources, config, log)
    folder = Path(coursedir.format_path(coursedir.autograded_directory, student, assignment))
    folder.mkdir(parents=True, exist_ok=True)
    target = folder / f"{notebook.name}.ipynb"
    atomic_write(target, nbformat.writes(nb).encode("utf-8"))
    os.chmod(target, 0o664 if coursedir.groupshared else 0o444)


def _record_grades(notebook: _Notebook, student: str, assignment: str, item: _Graded,
                   gradebook: Any) -> None:
    """Set each grade cell's auto_score from labkit's rows, as nbgrader's SaveAutoGrades does.

    A notebook not handed in scores 0, as under ``nbgrader autograde``; a refused or
    unreadable one scores 0 and is flagged for review; one the grader could not grade has no
    score yet (flagged; a rerun grades it).
    """
    from nbgrader.api import GradeCell

    submitted = gradebook.find_submission_notebook(notebook.name, assignment, student)
    rows = _rows(item.record)
    refused = item.problem not in (None, "missing") or bool(
        item.record and item.record.get("invalid"))
    unfinished = item.problem is None and (item.record is None or
                                           bool(item.record.get("error")))
    for grade in submitted.grades:
        if not isinstance(grade.cell, GradeCell):
            continue  # a task cell is graded by hand, as nbgrader leaves it
        if item.problem == "missing":
            grade.auto_score, grade.needs_manual_grade = 0.0, False
            continue
        owner = notebook.hidden.get(grade.name)
        if owner is None or unfinished:
            grade.auto_score = None
        elif refused:
            grade.auto_score = 0.0
        else:
            row = rows.get(owner[0])
            grade.auto_score = float(row["points"]) if row else 0.0
        grade.needs_manual_grade = (grade.manual_score is not None or grade.auto_score is None
                                    or refused)
    gradebook.db.commit()


def _flag(notebook: _Notebook, student: str, assignment: str, coursedir: Any) -> None:
    """Mark every grade of the student's notebook for review in formgrader."""
    from nbgrader.api import Gradebook

    with Gradebook(coursedir.db_url, coursedir.course_id) as gradebook:
        for grade in gradebook.find_submission_notebook(notebook.name, assignment,
                                                        student).grades:
            grade.needs_manual_grade = True
        gradebook.db.commit()


def _late_penalty(notebook: _Notebook, student: str, assignment: str, coursedir: Any,
                  config: Any, log: logging.Logger) -> None:
    """Apply nbgrader's own late-penalty step (its plugin, as the course configures it)."""
    import nbformat

    resources = {"nbgrader": {"notebook": notebook.name, "assignment": assignment,
                              "student": student, "db_url": coursedir.db_url}}
    _preprocess(["AssignLatePenalties"], nbformat.v4.new_notebook(), resources, config, log)


def _timestamp(folder: Path, warn: Any) -> Any:
    """Return the submission time in `folder`/timestamp.txt, as nbgrader reads it, or None."""
    from nbgrader.utils import parse_utc

    path = folder / "timestamp.txt"
    try:
        info = path.lstat()
    except OSError:
        return None
    if not stat.S_ISREG(info.st_mode) or info.st_size > _TIMESTAMP_BYTES:
        warn(f"{path} is not a small regular file; the submission has no time")
        return None
    text = path.read_text(encoding="utf-8", errors="replace").strip()
    if not text:
        return None
    try:
        return parse_utc(text)
    except (ValueError, OverflowError):
        warn(f"{path} holds no time nbgrader can read; the submission has no time")
        return None


def _say(run: _Run) -> Any:
    def warn(message: str) -> None:
        if message not in run.warnings:
            run.warnings.append(message)
    return warn


def grade_course(course_dir: str | Path, assignment: str, *, out: str | Path | None = None,
                 students: Sequence[str] | None = None, jobs: int = 1,
                 limits: Limits | None = None, force: bool = False, progress: bool = True,
                 report: bool = True, copied: str = "flag") -> dict[str, Any]:
    """Grade an nbgrader course's submissions of `assignment` in labkit's sandbox.

    `copied` is ``labkit grade --copied``: an answer equal to labkit's reference is
    flagged (``"flag"``) or scores 0 (``"zero"``) (:mod:`labkit.grading.similarity`).

    Fills nbgrader's gradebook and ``autograded/`` as ``nbgrader autograde`` does (see the
    module's description); labkit's own results go to `out`, by default
    ``COURSE_DIR/labkit-grade/<assignment>/``.

    Returns
    -------
    dict
        ``scores`` ({(student, notebook): (score, max_score)} from the gradebook),
        ``failed`` (``student/notebook`` not graded: a rerun retries them), ``warnings``
        and ``results`` (the folder of labkit's results).

    Raises
    ------
    NbgraderError
        When the course cannot be graded as asked: no gradebook or no such assignment
        in it, a master missing or not a labkit master, no submissions.
    """
    _require_nbgrader()
    from nbgrader.api import Gradebook, MissingEntry
    from traitlets import TraitError

    course_dir = Path(course_dir)
    config, coursedir = _course(course_dir)
    try:
        coursedir.assignment_id = assignment
    except TraitError as exc:
        raise NbgraderError(f"ASSIGNMENT {assignment!r}: {exc}") from None
    if not assignment or assignment != coursedir.assignment_id or "/" in assignment:
        raise NbgraderError(f"ASSIGNMENT must be an nbgrader assignment name (no '/', no "
                            f"surrounding spaces); got {assignment!r}")
    database = _sqlite_file(coursedir.db_url)
    if database is not None and not database.is_file():
        raise NbgraderError(f"the course has no gradebook ({database} does not exist); run "
                            f"'nbgrader generate_assignment {assignment}' in {course_dir} first")
    with Gradebook(coursedir.db_url, coursedir.course_id) as gradebook:
        try:
            recorded = gradebook.find_assignment(assignment)
        except MissingEntry:
            raise NbgraderError(f"the gradebook has no assignment {assignment!r}; run "
                                f"'nbgrader generate_assignment {assignment}' first") from None
        names = sorted(n.name for n in recorded.notebooks)
        cells = {n.name: {c.name: float(c.max_score) for c in n.grade_cells}
                 for n in recorded.notebooks}
    if not names:
        raise NbgraderError(f"the gradebook's assignment {assignment!r} has no notebooks; "
                            f"run 'nbgrader generate_assignment {assignment} --force'")
    learners = _students(coursedir, assignment, students)
    if not learners:
        pattern = coursedir.format_path(coursedir.submitted_directory, "*", assignment)
        raise NbgraderError(f"no submissions: no folder matches {pattern} (run 'nbgrader "
                            "collect' or copy them there)")
    results = Path(out) if out is not None else course_dir / "labkit-grade" / assignment
    run = _Run()
    warn = _say(run)
    options = {"jobs": jobs, "limits": Limits() if limits is None else limits,
               "force": force, "progress": progress, "report": report, "copied": copied}
    with tempfile.TemporaryDirectory(prefix="labkit-nbgrader-") as folder:
        notebooks = _bundles(coursedir, assignment, names, cells, Path(folder), warn)
        graded = {nb.name: _grade_notebook(nb, learners, coursedir, assignment, results,
                                           options, run) for nb in notebooks}
    # nbgrader's preprocessors log each locked cell they restore (every hidden-tests cell,
    # emptied in the student copies): only their errors are news here
    log = logging.Logger("labkit.nbgrader", level=logging.ERROR)
    for student in learners:
        submitted = Path(coursedir.format_path(coursedir.submitted_directory, student,
                                               assignment))
        autograded = Path(coursedir.format_path(coursedir.autograded_directory, student,
                                                assignment))
        timestamp = _timestamp(submitted, warn)
        with Gradebook(coursedir.db_url, coursedir.course_id) as gradebook:
            gradebook.update_or_create_student(student)
            times = {} if timestamp is None else {"timestamp": timestamp}
            # nbgrader builds a new submission from objects of the session; flushing
            # half-made ones (SQLAlchemy's autoflush) only warns, then is redone
            with gradebook.db.no_autoflush:
                gradebook.update_or_create_submission(assignment, student, **times)
            for notebook in notebooks:
                _record_grades(notebook, student, assignment, graded[notebook.name][student],
                               gradebook)
        for notebook in notebooks:
            item = graded[notebook.name][student]
            target = autograded / f"{notebook.name}.ipynb"
            readable = item.staged is not None and item.record is not None and \
                not item.record.get("invalid") and not item.record.get("error")
            if not readable:
                if target.exists():
                    target.unlink()  # an earlier run's copy would show other grades
                if item.problem not in (None, "missing"):
                    warn(f"{student}/{notebook.name}.ipynb {item.problem}: 0 points, flagged "
                         "for review in formgrader")
                continue
            try:
                _autograded(notebook, student, item, coursedir, config, assignment, log)
            except Exception as exc:  # nbgrader refuses metadata the student corrupted
                if target.exists():
                    target.unlink()
                # the exception's text may quote the student's file: only its type is said
                warn(f"{student}/{notebook.name}.ipynb: nbgrader cannot sanitize it "
                     f"({type(exc).__name__}), so it has no autograded notebook; labkit's "
                     "points are in the gradebook, flagged for review in formgrader")
                _flag(notebook, student, assignment, coursedir)
            _late_penalty(notebook, student, assignment, coursedir, config, log)
        if autograded.is_dir() and _copy_regular(submitted / "timestamp.txt",
                                                 autograded / "timestamp.txt",
                                                 _TIMESTAMP_BYTES) is None:
            os.chmod(autograded / "timestamp.txt",
                     0o664 if coursedir.groupshared else 0o444)
    with Gradebook(coursedir.db_url, coursedir.course_id) as gradebook:
        for student in learners:
            for notebook in notebooks:
                entry = gradebook.find_submission_notebook(notebook.name, assignment, student)
                run.scores[(student, notebook.name)] = (float(entry.score),
                                                        float(entry.max_score))
    return {"scores": run.scores, "failed": sorted(set(run.failed)),
            "warnings": run.warnings, "results": results}


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``labkit grade --nbgrader COURSE_DIR ASSIGNMENT`` and return its exit status.

    0 when every submission was graded, 1 when some could not be (a rerun retries them), 2
    for misuse.
    """
    parser = argparse.ArgumentParser(
        prog="labkit grade --nbgrader",
        usage="labkit grade --nbgrader COURSE_DIR ASSIGNMENT [options]",
        description="Grade an nbgrader course's submitted/<student>/ASSIGNMENT/ notebooks "
                    "in labkit's sandbox, instead of 'nbgrader autograde' (which runs the "
                    "student's code in the kernel that runs the tests, so its grades can "
                    "be forged). The masters are source/ASSIGNMENT/; run 'nbgrader "
                    "generate_assignment ASSIGNMENT' first.",
        epilog="Writes the points into nbgrader's gradebook and the autograded notebooks "
               "into autograded/<student>/ASSIGNMENT/, so formgrader, 'nbgrader "
               "generate_feedback' and 'nbgrader export' work as after 'nbgrader "
               "autograde'; labkit's own results (grades.csv, report.html, feedback per "
               "student) go to RESULTS/<notebook>/. Student copies: either nbgrader's "
               "(release/) or 'labkit assign''s; the hidden tests come from source/, never "
               "from the copy. 'nbgrader autograde' itself needs nbgrader's copies: "
               "'labkit assign''s have no hidden-tests cells, which it would score 0 "
               "without a word.")
    parser.add_argument("--nbgrader", required=True, metavar="COURSE_DIR",
                        help="the nbgrader course folder (with nbgrader_config.py)")
    parser.add_argument("assignment", metavar="ASSIGNMENT", help="the assignment's name")
    parser.add_argument("--student", action="append", metavar="ID",
                        help="grade only this student (repeatable)")
    parser.add_argument("--out", metavar="RESULTS",
                        help="labkit's results folder (default: COURSE_DIR/labkit-grade/"
                             "ASSIGNMENT)")
    add_run_options(parser)
    parser.add_argument("--force", action="store_true",
                        help="regrade submissions already graded")
    parser.add_argument("--copied", choices=COPIED_POLICIES, default="flag",
                        help="an answer equal to labkit's reference: 'flag' notes it, 'zero' "
                             "also scores it 0 (default: %(default)s)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar or summary")
    parser.add_argument("--no-report", action="store_true",
                        help="skip labkit's class report of each notebook")
    args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))
    from labkit.grading.autograde.scheduler import UsageError

    try:
        outcome = grade_course(args.nbgrader, args.assignment, out=args.out,
                               students=args.student, jobs=args.jobs,
                               limits=limits_from(args),
                               force=args.force, progress=not args.quiet,
                               report=not args.no_report, copied=args.copied)
    except (NbgraderError, BundleError, UsageError, RuntimeError) as exc:
        print(f"labkit grade: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("labkit grade: interrupted; what was graded is saved (rerun to resume)",
              file=sys.stderr)
        return 130
    if not args.quiet:
        width = max(len(s) for s, _ in outcome["scores"]) if outcome["scores"] else 7
        print(f"{'student':<{width}}  notebook  score")
        for (student, notebook), (score, most) in sorted(outcome["scores"].items()):
            print(f"{student:<{width}}  {notebook}  {score:.4g} / {most:.4g}")
        print(f"\ngradebook and autograded/ updated for {len({s for s, _ in outcome['scores']})}"
              f" student(s); labkit's results in {outcome['results']}")
        for warning in outcome["warnings"]:
            print(f"labkit grade: warning: {warning}", file=sys.stderr)
    for failed in outcome["failed"]:
        print(f"labkit grade: {failed} could not be graded; rerun to retry", file=sys.stderr)
    return 1 if outcome["failed"] else 0
