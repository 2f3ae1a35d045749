"""``labkit grade AUTOGRADER_DIR SUBMISSION... --out RESULTS``: the command line.

This module parses the options, calls :func:`~labkit.grading.autograde.scheduler.grade`
and prints what the run did; the run itself is the scheduler's.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from labkit.grading.autograde.grader import BundleError
from labkit.grading.autograde.options import add_run_options, limits_from
from labkit.grading.autograde.progress import summary_table
from labkit.grading.autograde.scheduler import UsageError, grade
from labkit.grading.similarity import COPIED_POLICIES

__all__ = ["main"]


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``labkit grade ...`` and return its exit status.

    0 when every submission was graded, 1 when some could not be (their rows say why: a
    grader failure a rerun retries, or a file that is no notebook of the assignment), 2 for
    misuse.
    """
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
        records = stats.records
        invalid = sum(r["rows"][0]["status"] == "invalid" for r in records if r["rows"])
        print(summary_table(records))
        rate = stats.graded / stats.seconds if stats.seconds else 0.0
        print(f"\n{len(records)} submission(s): {stats.graded} graded, {stats.skipped} "
              f"already graded (skipped), {invalid} invalid; {stats.seconds:.2f} s, "
              f"{rate:.1f}/s with {stats.workers} worker(s); results in {args.out}")
        if stats.sandbox:
            print(f"sandbox: {', '.join(stats.sandbox)}")
        if stats.report:
            print(f"class report: {stats.report} ({stats.report_seconds:.1f} s)")
        for warning in stats.warnings:
            print(f"labkit grade: warning: {warning}", file=sys.stderr)
        if stats.workers:
            print(f"peak memory: fork server {stats.server_rss_kb / 1024:.0f} MB resident, "
                  f"largest exercise process {stats.peak_child_kb / 1024:.0f} MB; "
                  f"worker restarts: {stats.restarts}")
    return 1 if stats.failed or stats.invalid else 0
