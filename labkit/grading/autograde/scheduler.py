"""Schedule one ``labkit grade`` run: what to grade, on which fork servers, in what order.

:func:`grade` is the run, in stages, each a function of this module:

1. :func:`locate_submissions` finds the notebooks and names each one;
2. :func:`_plan` reads what RESULTS already holds, gives each submission its results
   folder and leaves out those graded before with the same fingerprint (the resume);
3. :func:`_start_servers` starts one :class:`~.server_handle.ServerHandles` per job, in
   parallel, and refuses a machine whose sandbox cannot isolate student code;
4. :func:`_grade_all` hands the plan to one thread per job: each grades a submission
   (:func:`~.grader.grade_submission`), writes its folder
   (:func:`~.results.write_submission`) and rewrites grades.csv at most every
   :data:`_CSV_EVERY` seconds, so a reader sees the run progress;
5. :func:`_finish` closes the servers, lets :class:`~.term.Term` record students and
   lateness, writes the final grades.csv and fills the :class:`RunStats`;
6. the class report (:mod:`~.report`) is recorded and written, unless told not to.

A submission the grader fails on, or whose results cannot be written, becomes an
``error`` row and the run goes on; only misuse raises.
"""

from __future__ import annotations

import glob
import hashlib
import json
import os
import queue
import sys
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from labkit.grading.autograde.grader import (
    Bundle,
    SubmissionResult,
    grade_submission,
)
from labkit.grading.autograde.progress import Progress
from labkit.grading.autograde.results import (
    clean_text,
    done_rows,
    fingerprint,
    remove_temporary_files,
    rows_of,
    write_grades_csv,
    write_submission,
)
from labkit.grading.autograde.scratch import scratch_folder
from labkit.grading.autograde.server_handle import Limits, ServerHandles
from labkit.grading.similarity import COPIED_POLICIES

__all__ = ["RunStats", "UsageError", "find_submissions", "grade", "locate_submissions"]

#: Seconds between two rewrites of grades.csv while the run goes on.
_CSV_EVERY = 2.0


class UsageError(ValueError):
    """Misuse of the command: the message says what to fix."""


@dataclass
class RunStats:
    """What one run did: returned by :func:`grade`, printed by the command, kept in runs.json.

    Attributes
    ----------
    graded, skipped
        Submissions graded now, and those left as an earlier run graded them.
    failed
        Names of the submissions without a grade (the grader failed on them, or their
        results could not be written); a rerun grades exactly these.
    invalid
        Names of the files that are no notebook of the assignment.
    records
        Each planned submission's ``{"submission", "rows"}``, in the order found.
    seconds
        Wall time of the grading, the class report left out.
    workers
        Jobs that ran (each a :class:`~.server_handle.ServerHandles`); 0 when nothing
        needed grading.
    sandbox
        The sandbox layers any child reported, in order (``no-<layer> (why)`` for one
        a server lacked).
    warnings
        What the instructor should know: missing layers, a bundle that student code
        can read, failed or invalid submissions, the roster's remarks.
    restarts
        Fork servers that went down and were started again.
    peak_child_kb, server_rss_kb
        The largest exercise process's and the largest fork server's peak memory.
    replaced
        Results folders of earlier runs removed because a student was graded again.
    report, report_seconds
        The class report's page (None when not written) and the time it took.
    """

    graded: int = 0
    skipped: int = 0
    failed: list[str] = field(default_factory=list)
    invalid: list[str] = field(default_factory=list)
    records: list[dict[str, Any]] = field(default_factory=list)
    seconds: float = 0.0
    workers: int = 0
    sandbox: tuple[str, ...] = ()
    warnings: list[str] = field(default_factory=list)
    restarts: int = 0
    peak_child_kb: int = 0
    server_rss_kb: int = 0
    replaced: list[str] = field(default_factory=list)
    report: Path | None = None
    report_seconds: float = 0.0


@dataclass(frozen=True)
class _Task:
    """One submission to grade: its file, its name, its results folder, its fingerprint."""

    path: Path
    name: str
    folder: str
    fingerprint: str


@dataclass
class _Run:
    """The state the grading threads share (guarded by `lock`)."""

    bundle: Bundle
    results: Path
    term: Any
    limits: Limits
    copied: str
    records: dict[str, dict[str, Any]]
    bar: Progress
    stats: RunStats
    lock: threading.Lock = field(default_factory=threading.Lock)
    last_csv: float = field(default_factory=time.monotonic)
    write_errors: list[str] = field(default_factory=list)


def find_submissions(arguments: Sequence[str]) -> list[Path]:
    """Expand files, folders (their ``*.ipynb``, recursively) and glob patterns.

    Parameters
    ----------
    arguments
        What the command line names as submissions.

    Returns
    -------
    list of Path
        Each notebook once, in the order found.

    Raises
    ------
    UsageError
        For a path that does not exist and matches nothing, or when nothing is found.
    """
    return [path for path, _ in locate_submissions(arguments)]


def locate_submissions(arguments: Sequence[str]) -> list[tuple[Path, str]]:
    """Find each submission :func:`find_submissions` finds, with its name.

    The name is the file's path relative to the folder it was found in
    (``alice/lab01/x.ipynb`` names the student), or its file name; names that two files
    share are made longer by their folders until unique.
    """
    found: list[tuple[Path, str]] = []
    for argument in arguments:
        path = Path(argument)
        if path.is_dir():
            found.extend((p, p.relative_to(path).as_posix()) for p in sorted(path.rglob("*.ipynb"))
                         if ".ipynb_checkpoints" not in p.parts and p.is_file())
        elif path.exists():
            found.append((path, path.name))
        elif glob.has_magic(argument):
            matches = sorted(Path(p) for p in glob.glob(argument, recursive=True))
            if not matches:
                raise UsageError(f"no file matches {argument!r}")
            found.extend((p, p.name) for p in matches if p.is_file())
        else:
            raise UsageError(f"submission {argument!r} does not exist")
    unique: dict[Path, str] = {}
    for path, name in found:
        unique.setdefault(path.resolve(), name)
    if not unique:
        raise UsageError("no submissions found (give .ipynb files, folders or globs)")
    return list(_distinct(unique).items())


def _distinct(names: dict[Path, str]) -> dict[Path, str]:
    """Lengthen each name that several paths share by their folders."""
    names = dict(names)
    for _ in range(64):
        counts: dict[str, int] = {}
        for name in names.values():
            counts[name] = counts.get(name, 0) + 1
        shared = [p for p, n in names.items() if counts[n] > 1]
        if not shared:
            return names
        for path in shared:
            depth = names[path].count("/") + 1
            parts = path.parts[-depth - 1:]
            names[path] = "/".join(parts) if len(parts) > depth else path.as_posix()
    return {path: path.as_posix() for path in names}


def _own_folder(results: Path, folder: str, path: Path) -> str:
    """Return `folder`, unless an earlier run put another file's results there.

    Then the folder ends in ``%%`` and a hash of the path, which no other name does.
    """
    try:
        record = json.loads((results / folder / "grade.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return folder
    if isinstance(record, dict) and record.get("path") not in (None, clean_text(path)):
        return f"{folder}%%{hashlib.sha1(os.fsencode(path)).hexdigest()[:12]}"
    return folder


def grade(autograder: str | Path, submissions: Sequence[str | Path], out: str | Path, *,
          jobs: int = 1, limits: Limits | None = None, force: bool = False,
          progress: bool = True, stream: Any = None, report: bool = True,
          copied: str = "flag", weak_sandbox: bool = False, roster: Any = None,
          student: str | None = None, deadline: str | None = None,
          late_penalty: str | None = None) -> RunStats:
    """Grade `submissions` against the bundle; write RESULTS; return what the run did.

    `copied` is what an answer equal to labkit's reference gets: ``"flag"`` (a note in
    its feedback and the report) or ``"zero"`` (0 points for that exercise).

    Each submission's student (:func:`~labkit.grading.autograde.roster.student_of`) is
    `student` (one submission only), or found from Gradescope's metadata, the `roster`
    (a :class:`~labkit.grading.autograde.roster.Roster` or the path of its CSV) or the
    path. A student the roster, `student` or Gradescope names has the results folder of
    their id; a student found from the path alone keeps the folder of the path. Grading
    a student again replaces their earlier results (another folder of the same student
    and notebook is removed), so the class is counted by student.

    With `deadline` (ISO 8601) each grade.json records when the file was submitted and
    its lateness (:mod:`~labkit.grading.autograde.deadlines`; the roster's extensions
    apply) and, with `late_penalty` (``"10%/day,max=3d"``), its penalty, kept apart from
    the raw points.

    With `report` (the default) the run is recorded in RESULTS/runs.json and the class
    report, RESULTS/report.html and summary.json, is rewritten at the end. Each
    submission's results go to a folder of its own, named by its path
    (:func:`~labkit.grading.autograde.results.folder_name`).

    Raises
    ------
    BundleError, UsageError
        For misuse (no bundle, no submissions), or a machine where no sandbox layer
        isolates the child in some respect (unless `weak_sandbox` accepts that);
        nothing a submission contains raises.
    """
    limits = Limits() if limits is None else limits
    if copied not in COPIED_POLICIES:
        raise UsageError(f"copied must be one of {', '.join(COPIED_POLICIES)}; got {copied!r}")
    bundle = Bundle(autograder)
    located = locate_submissions([str(s) for s in submissions])
    term = _term(bundle, located, roster=roster, student=student, deadline=deadline,
                 late_penalty=late_penalty)
    results = Path(out)
    try:
        results.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"cannot use {results} as the results folder ({exc.strerror or exc})"
                         ) from None
    records = _earlier_records(results)
    _one_assignment(results, bundle, records)
    plan, todo = _plan(results, bundle, located, term, records, copied=copied, force=force)
    remove_temporary_files(results)
    stats = RunStats(skipped=len(plan) - len(todo))
    run = _Run(bundle, results, term, limits, copied, records,
               Progress(len(located), done=stats.skipped, enabled=progress, stream=stream),
               stats)
    started = time.monotonic()
    servers: list[ServerHandles] = []
    with scratch_folder() as scratch:
        try:
            if todo:
                servers = _start_servers(bundle, scratch, max(1, min(jobs, len(todo))),
                                         weak_sandbox=weak_sandbox)
                _grade_all(run, servers, todo)
        finally:
            _finish(run, servers, plan)
    run.bar.finish()
    if run.write_errors:
        raise UsageError(run.write_errors[0])
    stats.seconds = time.monotonic() - started
    _summarise(run, servers, plan)
    if report:
        stats.report = _class_report(results, bundle, stats, limits)
    return stats


def _earlier_records(results: Path) -> dict[str, dict[str, Any]]:
    """Read every grade.json in `results` by folder: grades.csv covers earlier runs too."""
    records: dict[str, dict[str, Any]] = {}
    for existing in results.glob("*/grade.json"):
        try:
            record = json.loads(existing.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        if isinstance(record, dict) and isinstance(record.get("rows"), list):
            records[existing.parent.name] = record
    return records


def _plan(results: Path, bundle: Bundle, located: Sequence[tuple[Path, str]], term: Any,
          records: dict[str, dict[str, Any]], *, copied: str, force: bool
          ) -> tuple[list[tuple[Path, str, str]], list[_Task]]:
    """Give each submission its folder; return them all and those to grade now.

    A submission whose folder holds results with its fingerprint (the file, the bundle
    and the copy policy) is skipped unless `force`; the record of one to grade again is
    dropped from `records`, so grades.csv never shows it twice.
    """
    plan = [(path, name, _own_folder(results, term.folder(path, name), path))
            for path, name in located]
    todo = []
    for path, name, folder in plan:
        print_ = fingerprint(path, bundle.sha256 + ("" if copied == "flag" else copied))
        if not force and done_rows(results / folder, print_) is not None:
            continue
        records.pop(folder, None)
        todo.append(_Task(path, name, folder, print_))
    return plan, todo


def _start_servers(bundle: Bundle, scratch: Path, count: int, *, weak_sandbox: bool
                   ) -> list[ServerHandles]:
    """Start `count` jobs' fork servers at once; refuse a sandbox that cannot isolate.

    A server that fails to start, or a refusal, closes them all before raising, so
    none outlives this call unless it is returned.
    """
    shaders = any(g.exercise.glsl is not None for g in bundle.exercises.values())
    servers = [ServerHandles(scratch, shaders=shaders, course=bundle.course)
               for _ in range(count)]
    failures: list[BaseException] = []

    def start(server: ServerHandles) -> None:
        try:
            server.start()
        except BaseException as exc:
            failures.append(exc)

    starters = [threading.Thread(target=start, args=(s,)) for s in servers]
    for thread in starters:
        thread.start()
    for thread in starters:
        thread.join()
    try:
        if failures:
            raise failures[0]
        missing = servers[0].isolation_problems()
        if missing and not weak_sandbox:
            raise UsageError("the sandbox cannot isolate student code on this machine: "
                             + "; ".join(missing) + ". Fix that, or pass "
                             "--weak-sandbox to grade with the layers there are")
    except BaseException:
        for server in servers:
            server.close()
        raise
    return servers


def _grade_all(run: _Run, servers: Sequence[ServerHandles], todo: Sequence[_Task]) -> None:
    """Grade `todo` on one thread per job, each taking the next task when it is free."""
    work: queue.Queue[_Task] = queue.Queue()
    for task in todo:
        work.put(task)

    def serve(server: ServerHandles) -> None:
        while True:
            try:
                task = work.get_nowait()
            except queue.Empty:
                return
            _grade_one(run, server, task)

    threads = [threading.Thread(target=serve, args=(s,), daemon=True) for s in servers]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()


def _grade_one(run: _Run, server: ServerHandles, task: _Task) -> None:
    """Grade one submission and write its folder; a failure is its own row, never raised."""
    try:
        result = grade_submission(run.bundle, server, task.path, name=task.name,
                                  limits=run.limits, copied=run.copied)
    except Exception as exc:  # a grader bug must not stop the class being graded
        result = SubmissionResult(task.name, clean_text(task.path), None, error=clean_text(
            f"the grader failed on this file ({type(exc).__name__}: {exc}); it is "
            "graded again at the next run"), max_points=run.bundle.max_points())
        print(f"labkit grade: warning: {task.name!a}: {result.error}", file=sys.stderr)
    folder = run.results / task.folder
    try:
        write_submission(folder, result, task.fingerprint)
        rows = rows_of(result)
    except Exception as exc:  # a full disk, a folder made read-only, a bug
        message = (f"cannot write the results in {folder} "
                   f"({getattr(exc, 'strerror', None) or exc})")
        run.write_errors.append(clean_text(message))
        result = SubmissionResult(task.name, clean_text(task.path), None, error=clean_text(
            message), max_points=result.max_points)
        rows = rows_of(result)
    for row in rows:
        row["student"] = run.term.students[task.path][0]
    with run.lock:
        run.records[task.folder] = {"submission": clean_text(task.name), "rows": rows}
        run.stats.graded += result.error is None
        if result.error:
            run.stats.failed.append(task.name)
        run.bar.advance()
        if time.monotonic() - run.last_csv > _CSV_EVERY:
            try:
                write_grades_csv(run.results, list(run.records.values()))
            except OSError:
                pass  # written again at the end, and reported then
            run.last_csv = time.monotonic()


def _finish(run: _Run, servers: Sequence[ServerHandles],
            plan: Sequence[tuple[Path, str, str]]) -> None:
    """Close the servers, keep their figures, settle students and write grades.csv."""
    stats = run.stats
    for server in servers:
        server.close()
        stats.peak_child_kb = max(stats.peak_child_kb, server.peak_child_kb)
        stats.restarts += server.restarts
        stats.server_rss_kb = max(stats.server_rss_kb, server.rss_kb)
    try:
        stats.replaced = run.term.settle(run.results, plan, run.records)
        write_grades_csv(run.results, list(run.records.values()))
    except OSError as exc:
        run.write_errors.append(f"cannot write {run.results / 'grades.csv'} "
                                f"({exc.strerror or exc})")


def _summarise(run: _Run, servers: Sequence[ServerHandles],
               plan: Sequence[tuple[Path, str, str]]) -> None:
    """Fill the run's records, failures, invalid files, layers and warnings."""
    stats, records = run.stats, run.records
    stats.records = [records[folder] for _, _, folder in plan if folder in records]
    stats.failed += [name for _, name, folder in plan
                     if not (records.get(folder) or {}).get("rows")]
    stats.workers = len(servers)
    stats.sandbox = _sandbox_layers(servers)
    stats.warnings = _warnings(run.bundle.folder, stats.sandbox) + run.term.warnings
    stats.invalid = [name for _, name, folder in plan if any(
        row.get("status") == "invalid" for row in (records.get(folder) or {}).get("rows", ()))]
    if stats.failed:
        stats.warnings.append(f"{len(stats.failed)} submission(s) could not be graded (their "
                              "rows say why); a rerun grades exactly those again")
    if stats.invalid:
        stats.warnings.append(
            f"{len(stats.invalid)} file(s) are no notebook this assignment can grade "
            f"({', '.join(stats.invalid[:5])}{', ...' if len(stats.invalid) > 5 else ''}): "
            "their rows say why and what to ask the student for")


def _one_assignment(results: Path, bundle: Bundle, records: dict[str, dict[str, Any]]
                    ) -> None:
    """Refuse a RESULTS folder that holds another assignment's grades.

    A student's folder there would be taken over, and the report and gradebook would mix
    two labs.
    """
    names = {str(n.get("name")) for n in bundle.notebooks}
    others = sorted({str(r["notebook"]) for r in records.values()
                     if r.get("notebook") and str(r["notebook"]) not in names})
    if others:
        raise UsageError(f"{results} already holds the grades of {', '.join(others)}, not of "
                         f"this bundle ({', '.join(sorted(names))}): give each assignment a "
                         f"results folder of its own (e.g. results/{sorted(names)[0]}/)")


def _term(bundle: Bundle, located: Sequence[tuple[Path, str]], **options: Any) -> Any:
    """Build the run's :class:`~.term.Term`; a roster or deadline it cannot read is misuse."""
    from labkit.grading.autograde.term import Term

    try:
        return Term(bundle, located, **options)
    except ValueError as exc:  # a roster, deadline or policy that cannot be read
        raise UsageError(str(exc)) from None


def _class_report(results: Path, bundle: Bundle, stats: RunStats, limits: Limits
                  ) -> Path | None:
    """Record the run and write RESULTS/report.html; the grades are safe whatever happens."""
    from labkit.grading.autograde.report import record_run, write_report

    started = time.monotonic()
    try:
        record_run(results, bundle, stats, {"timeout": limits.timeout,
                                            "memory_mb": limits.memory_mb,
                                            "disk_mb": limits.disk_mb})
        write_report(results)
    except Exception as exc:  # a report bug must not turn a finished grading into an error
        stats.warnings.append(f"the class report was not written ({type(exc).__name__}: "
                              f"{exc}); the grades are; try 'labkit report {results}'")
        return None
    finally:
        stats.report_seconds = time.monotonic() - started
    return results / "report.html"


def _warnings(autograder: Path, layers: Sequence[str]) -> list[str]:
    """List the missing layers, and a bundle kept where student code may read it."""
    from labkit.grading.autograde._sandbox import readable_roots

    found = [layer for layer in layers if layer.startswith("no-")]
    folder = os.path.realpath(autograder)
    for root in readable_roots():
        if folder == root or folder.startswith(root.rstrip(os.sep) + os.sep):
            found.append(f"the autograder folder lies inside {root}, which student code may "
                         "read; keep it elsewhere")
    return found


def _sandbox_layers(servers: Sequence[ServerHandles]) -> tuple[str, ...]:
    """Collect the layers that held, in order; one a server lacked is listed as missing."""
    seen: dict[str, None] = {}
    for server in servers:
        for layer in server.sandbox_seen:
            seen.setdefault(layer)
    return tuple(seen)
