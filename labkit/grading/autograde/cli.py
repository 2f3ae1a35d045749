"""``labkit grade AUTOGRADER_DIR SUBMISSION... --out RESULTS``: the command line."""

from __future__ import annotations

import argparse
import glob
import hashlib
import json
import os
import queue
import sys
import threading
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from labkit.grading.autograde.grader import (
    Bundle,
    BundleError,
    SubmissionResult,
    grade_submission,
)
from labkit.grading.autograde.options import add_run_options, limits_from
from labkit.grading.autograde.pool import Limits, Workers
from labkit.grading.autograde.progress import Progress, summary_table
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
from labkit.grading.similarity import COPIED_POLICIES

__all__ = ["find_submissions", "grade", "main"]


class UsageError(ValueError):
    """Misuse of the command: the message says what to fix."""


def find_submissions(arguments: Sequence[str]) -> list[Path]:
    """Expand files, folders (their ``*.ipynb``, recursively) and glob patterns.

    Raises
    ------
    UsageError
        For a path that does not exist and matches nothing, or when nothing is found.
    """
    return [path for path, _ in locate_submissions(arguments)]


def locate_submissions(arguments: Sequence[str]) -> list[tuple[Path, str]]:
    """Each submission :func:`find_submissions` finds, with its name: its path relative
    to the folder it was found in (``alice/lab01/x.ipynb`` names the student), or its
    file name; names that two files share are made longer by their folders until unique.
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
    """`names` with each name that several paths share lengthened by their folders."""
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
    """`folder`, unless an earlier run put another file's results there (then the folder
    ends in ``%%`` and a hash of the path, which no other name does)."""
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
          late_penalty: str | None = None) -> dict[str, Any]:
    """Grade `submissions` against the bundle; write RESULTS; return run statistics.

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
    paths = [path for path, _ in located]
    term = _term(bundle, located, roster=roster, student=student, deadline=deadline,
                 late_penalty=late_penalty)
    results = Path(out)
    try:
        results.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"cannot use {results} as the results folder ({exc.strerror or exc})"
                         ) from None
    records: dict[str, dict[str, Any]] = {}
    for existing in results.glob("*/grade.json"):  # grades.csv covers earlier runs too
        try:
            record = json.loads(existing.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        if isinstance(record, dict) and isinstance(record.get("rows"), list):
            records[existing.parent.name] = record
    _one_assignment(results, bundle, records)
    todo = []
    skipped = 0
    plan = [(path, name, _own_folder(results, term.folder(path, name), path))
            for path, name in located]
    for path, name, folder in plan:
        print_ = fingerprint(path, bundle.sha256 + ("" if copied == "flag" else copied))
        if not force and done_rows(results / folder, print_) is not None:
            skipped += 1
            continue
        records.pop(folder, None)
        todo.append((path, name, folder, print_))
    remove_temporary_files(results)
    bar = Progress(len(paths), done=skipped, enabled=progress, stream=stream)
    lock = threading.Lock()
    started = time.monotonic()
    workers: list[Workers] = []
    stats: dict[str, Any] = {"graded": 0, "skipped": skipped, "peak_child_kb": 0,
                             "restarts": 0, "sandbox": (), "worker_rss_kb": 0, "failed": []}
    last_csv = [time.monotonic()]
    write_errors: list[str] = []
    work: queue.Queue[tuple[Path, str, str, str]] = queue.Queue()
    for item in todo:
        work.put(item)

    def run(worker: Workers) -> None:
        while True:
            try:
                path, name, folder, print_ = work.get_nowait()
            except queue.Empty:
                return
            try:
                result = grade_submission(bundle, worker, path, name=name, limits=limits,
                                          copied=copied)
            except Exception as exc:  # a grader bug must not stop the class being graded
                result = SubmissionResult(name, clean_text(path), None, error=clean_text(
                    f"the grader failed on this file ({type(exc).__name__}: {exc}); it is "
                    "graded again at the next run"), max_points=bundle.max_points())
                print(f"labkit grade: warning: {name!a}: {result.error}", file=sys.stderr)
            try:
                write_submission(results / folder, result, print_)
                rows = rows_of(result)
            except Exception as exc:  # a full disk, a folder made read-only, a bug
                message = (f"cannot write the results in {results / folder} "
                           f"({getattr(exc, 'strerror', None) or exc})")
                write_errors.append(clean_text(message))
                result = SubmissionResult(name, clean_text(path), None, error=clean_text(
                    message), max_points=result.max_points)
                rows = rows_of(result)
            for row in rows:
                row["student"] = term.students[path][0]
            with lock:
                records[folder] = {"submission": clean_text(name), "rows": rows}
                stats["graded"] += result.error is None
                if result.error:
                    stats["failed"].append(name)
                bar.advance()
                if time.monotonic() - last_csv[0] > 2.0:
                    try:
                        write_grades_csv(results, list(records.values()))
                    except OSError:
                        pass  # written again at the end, and reported then
                    last_csv[0] = time.monotonic()

    with scratch_folder() as scratch:
        try:
            if todo:
                count = max(1, min(jobs, len(todo)))
                shaders = any(g.exercise.glsl is not None for g in bundle.exercises.values())
                workers = [Workers(scratch, shaders=shaders, course=bundle.course)
                           for _ in range(count)]
                failures: list[BaseException] = []

                def start(worker: Workers) -> None:
                    try:
                        worker.start()
                    except BaseException as exc:
                        failures.append(exc)

                starters = [threading.Thread(target=start, args=(w,)) for w in workers]
                for thread in starters:
                    thread.start()
                for thread in starters:
                    thread.join()
                if failures:
                    raise failures[0]
                missing = workers[0].isolation_problems()
                if missing and not weak_sandbox:
                    raise UsageError("the sandbox cannot isolate student code on this machine: "
                                     + "; ".join(missing) + ". Fix that, or pass "
                                     "--weak-sandbox to grade with the layers there are")
                threads = [threading.Thread(target=run, args=(w,), daemon=True)
                           for w in workers]
                for thread in threads:
                    thread.start()
                for thread in threads:
                    thread.join()
        finally:
            for worker in workers:
                worker.close()
                stats["peak_child_kb"] = max(stats["peak_child_kb"], worker.peak_child_kb)
                stats["restarts"] += worker.restarts
                stats["worker_rss_kb"] = max(stats["worker_rss_kb"], worker.rss_kb)
            try:
                stats["replaced"] = term.settle(results, plan, records)
                write_grades_csv(results, list(records.values()))
            except OSError as exc:
                write_errors.append(f"cannot write {results / 'grades.csv'} "
                                    f"({exc.strerror or exc})")
    bar.finish()
    if write_errors:
        raise UsageError(write_errors[0])
    stats["seconds"] = time.monotonic() - started
    stats["records"] = [records[folder] for _, _, folder in plan if folder in records]
    stats["failed"] += [name for _, name, folder in plan if not (records.get(folder) or {}
                                                                 ).get("rows")]
    stats["workers"] = len(workers)
    stats["sandbox"] = _sandbox_layers(workers)
    stats["warnings"] = _warnings(bundle.folder, stats["sandbox"]) + term.warnings
    stats["invalid"] = [name for _, name, folder in plan if any(
        row.get("status") == "invalid" for row in (records.get(folder) or {}).get("rows", ()))]
    stats["warnings"] += [f"{len(stats['failed'])} submission(s) could not be graded (their "
                          "rows say why); a rerun grades exactly those again"] \
        if stats["failed"] else []
    stats["warnings"] += [f"{len(stats['invalid'])} file(s) are no notebook this assignment "
                          f"can grade ({', '.join(stats['invalid'][:5])}"
                          f"{', ...' if len(stats['invalid']) > 5 else ''}): their rows say "
                          "why and what to ask the student for"] if stats["invalid"] else []
    stats["report"], stats["report_seconds"] = None, 0.0
    if report:
        stats["report"] = _class_report(results, bundle, stats, limits)
    return stats


def _one_assignment(results: Path, bundle: Bundle, records: dict[str, dict[str, Any]]
                    ) -> None:
    """Refuse a RESULTS folder that holds another assignment's grades: a student's folder
    there would be taken over, and the report and gradebook would mix two labs."""
    names = {str(n.get("name")) for n in bundle.notebooks}
    others = sorted({str(r["notebook"]) for r in records.values()
                     if r.get("notebook") and str(r["notebook"]) not in names})
    if others:
        raise UsageError(f"{results} already holds the grades of {', '.join(others)}, not of "
                         f"this bundle ({', '.join(sorted(names))}): give each assignment a "
                         f"results folder of its own (e.g. results/{sorted(names)[0]}/)")


def _term(bundle: Bundle, located: Sequence[tuple[Path, str]], **options: Any) -> Any:
    from labkit.grading.autograde.term import Term

    try:
        return Term(bundle, located, **options)
    except ValueError as exc:  # a roster, deadline or policy that cannot be read
        raise UsageError(str(exc)) from None


def _class_report(results: Path, bundle: Bundle, stats: dict[str, Any], limits: Limits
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
        stats["warnings"].append(f"the class report was not written ({type(exc).__name__}: "
                                 f"{exc}); the grades are; try 'labkit report {results}'")
        return None
    finally:
        stats["report_seconds"] = time.monotonic() - started
    return results / "report.html"


def _warnings(autograder: Path, layers: Sequence[str]) -> list[str]:
    from labkit.grading.autograde._sandbox import readable_roots

    found = [layer for layer in layers if layer.startswith("no-")]
    folder = os.path.realpath(autograder)
    for root in readable_roots():
        if folder == root or folder.startswith(root.rstrip(os.sep) + os.sep):
            found.append(f"the autograder folder lies inside {root}, which student code may "
                         "read; keep it elsewhere")
    return found


def _sandbox_layers(workers: Sequence[Workers]) -> tuple[str, ...]:
    """The layers that held, in order; one a worker lacked is reported as missing."""
    seen: dict[str, None] = {}
    for worker in workers:
        for layer in worker.sandbox_seen:
            seen.setdefault(layer)
    return tuple(seen)


def main(argv: Sequence[str] | None = None) -> int:
    """``labkit grade ...``; 0 when every submission was graded, 1 when some could not be
    (their rows say why: a grader failure a rerun retries, or a file that is no notebook
    of the assignment), 2 for misuse."""
    parser = argparse.ArgumentParser(
        prog="labkit grade",
        description="Grade student notebooks against what 'labkit assign' wrote to "
                    "OUT/autograder. Each exercise runs in its own sandboxed process.",
        epilog="Writes RESULTS/grades.csv, the class report RESULTS/report.html (its "
               "figures in summary.json) and, per submission, RESULTS/<name>/results.json "
               "(Gradescope) and feedback.html. A rerun skips what is already graded. Exit "
               "status 0 when every submission was graded, 1 when some could not be (a "
               "rerun retries exactly those; or a file is no notebook it can grade, whose "
               "row says what to ask for), 2 for misuse. An nbgrader course: 'labkit grade "
               "--nbgrader COURSE_DIR ASSIGNMENT' (see its --help).")
    parser.add_argument("autograder", metavar="AUTOGRADER_DIR",
                        help="the folder 'labkit assign' wrote as OUT/autograder")
    parser.add_argument("submissions", nargs="+", metavar="SUBMISSION",
                        help="student .ipynb files, folders of them, or glob patterns")
    parser.add_argument("--out", required=True, metavar="RESULTS", help="results folder")
    add_run_options(parser)
    parser.add_argument("--force", action="store_true",
                        help="regrade submissions already graded")
    parser.add_argument("--copied", choices=COPIED_POLICIES, default="flag",
                        help="an answer equal to labkit's reference after normalising names, "
                             "comments and layout: 'flag' notes it in the feedback and the "
                             "report, 'zero' also scores it 0 (default: %(default)s)")
    parser.add_argument("--roster", metavar="CSV",
                        help="the class roster (columns id, name, email, extension, ...): "
                             "submissions are matched to its ids, results folders named by "
                             "them, extensions applied to --deadline")
    parser.add_argument("--student", metavar="ID",
                        help="the student of the one submission given (a regrade replaces "
                             "that student's earlier results)")
    parser.add_argument("--deadline", metavar="ISO-TIME",
                        help="the deadline, e.g. 2025-03-01T23:59:00+01:00 (no zone: UTC); "
                             "the submission time is nbgrader's timestamp.txt, Gradescope's "
                             "metadata or the file's time")
    parser.add_argument("--late-penalty", metavar="POLICY",
                        help="e.g. '10%%/day,max=3d': 10%% of the raw points per started day "
                             "late, at most 3 days' worth; kept apart from the raw points")
    parser.add_argument("--quiet", action="store_true", help="no progress bar or summary")
    parser.add_argument("--weak-sandbox", action="store_true",
                        help="grade even where no layer isolates student code in some "
                             "respect (the error without it says which); only for code you "
                             "trust")
    parser.add_argument("--no-report", action="store_true",
                        help="skip the class report (report.html, summary.json, runs.json), "
                             "e.g. when each run grades one submission; 'labkit report "
                             "RESULTS' writes it later from what is there")
    args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))
    try:
        stats = grade(args.autograder, args.submissions, args.out, jobs=args.jobs,
                      limits=limits_from(args),
                      force=args.force, progress=not args.quiet, report=not args.no_report,
                      copied=args.copied, weak_sandbox=args.weak_sandbox,
                      roster=args.roster, student=args.student, deadline=args.deadline,
                      late_penalty=args.late_penalty)
    except (BundleError, UsageError, RuntimeError) as exc:
        print(f"labkit grade: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("labkit grade: interrupted; what was graded is saved (rerun to resume)",
              file=sys.stderr)
        return 130
    if not args.quiet:
        records = stats["records"]
        invalid = sum(r["rows"][0]["status"] == "invalid" for r in records if r["rows"])
        print(summary_table(records))
        rate = stats["graded"] / stats["seconds"] if stats["seconds"] else 0.0
        print(f"\n{len(records)} submission(s): {stats['graded']} graded, {stats['skipped']} "
              f"already graded (skipped), {invalid} invalid; {stats['seconds']:.2f} s, "
              f"{rate:.1f}/s with {stats['workers']} worker(s); results in {args.out}")
        if stats["sandbox"]:
            print(f"sandbox: {', '.join(stats['sandbox'])}")
        if stats["report"]:
            print(f"class report: {stats['report']} ({stats['report_seconds']:.1f} s)")
        for warning in stats["warnings"]:
            print(f"labkit grade: warning: {warning}", file=sys.stderr)
        if stats["workers"]:
            print(f"peak memory: fork server {stats['worker_rss_kb'] / 1024:.0f} MB resident, "
                  f"largest exercise process {stats['peak_child_kb'] / 1024:.0f} MB; "
                  f"worker restarts: {stats['restarts']}")
    return 1 if stats["failed"] or stats["invalid"] else 0
