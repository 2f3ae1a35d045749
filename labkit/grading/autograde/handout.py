"""``labkit feedback RESULTS OUT``: each student's feedback page, one file per student id.

For every student graded in RESULTS, ``OUT/<id>.html`` is their feedback page as
``labkit grade`` wrote it (self-contained: its style and pictures inside, nothing
loaded), with a line on lateness when a deadline was set (raw points, penalty and the
points after it). It holds what students may see and nothing else: the hidden cases in
the fixed vocabulary, never another student's name. ``OUT/index.csv`` lists id, name,
email, file and points, for an LMS's bulk upload or a mail merge. A student with several
submissions gets the page of the one the gradebook counts
(:func:`~labkit.grading.autograde.gradebook.read_assignment`). File names are the ids
escaped as results folders are (:func:`~labkit.grading.autograde.results.folder_name`).
"""

from __future__ import annotations

import argparse
import csv
import html
import io
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from labkit.grading.autograde.gradebook import GradebookError, _format, read_assignment
from labkit.grading.autograde.results import atomic_write, folder_name
from labkit.grading.autograde.roster import Roster, RosterError, read_roster

__all__ = ["main", "write_feedback"]


def _late_line(grade: Any) -> str:
    from labkit.grading.autograde.deadlines import describe

    late = grade.late or {}
    if not late:
        return ""
    text = (f"Submitted {late.get('submitted_at') or 'at an unknown time'}; deadline "
            f"{late.get('deadline')}: {describe(late)}.")
    if grade.penalty:
        text += (f" Points: {_format(grade.raw)} before the late penalty, "
                 f"−{_format(grade.penalty)} for lateness, {_format(grade.points)} after it.")
    return f"<p class='status'>{html.escape(text)}</p>"


def write_feedback(results: str | Path, out: str | Path, *,
                   roster: Roster | str | Path | None = None) -> dict[str, Any]:
    """Write ``OUT/<id>.html`` per student and ``OUT/index.csv``.

    Returns ``{"written": [ids], "missing": [roster ids without a page]}``.

    Raises
    ------
    GradebookError, RosterError
        When RESULTS is no results folder, or the roster cannot be read.
    """
    if roster is not None and not isinstance(roster, Roster):
        roster = read_roster(roster)
    assignment = read_assignment(results)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    index = io.StringIO(newline="")
    writer = csv.writer(index, lineterminator="\n")
    writer.writerow(["id", "name", "email", "file", "points", "max_points"])
    written = []
    for who, grade in sorted(assignment.grades.items()):
        if grade.folder is None:
            continue
        page = Path(results) / grade.folder / "feedback.html"
        try:
            text = page.read_text(encoding="utf-8")
        except OSError:
            continue
        line = _late_line(grade)
        if line:
            head, marker, rest = text.partition("</h1>")
            text = head + marker + line + rest if marker else line + text
        name = folder_name(who) + ".html"
        atomic_write(out / name, text.encode("utf-8", "backslashreplace"))
        student = roster.get(who) if roster is not None else None
        writer.writerow([who, student.name if student else "", student.email if student
                         else "", name, _format(grade.points), _format(assignment.max_points)])
        written.append(who)
    atomic_write(out / "index.csv", index.getvalue().encode("utf-8", "backslashreplace"))
    missing = [s.id for s in roster if s.id not in assignment.grades] if roster else []
    return {"written": written, "missing": missing}


def main(argv: Sequence[str] | None = None) -> int:
    """``labkit feedback RESULTS OUT``; 0 when written, 2 for misuse."""
    parser = argparse.ArgumentParser(
        prog="labkit feedback",
        description="Write each student's feedback page as OUT/<student id>.html (one "
                    "self-contained file each) and OUT/index.csv, for the LMS's upload.")
    parser.add_argument("results", metavar="RESULTS", help="the folder 'labkit grade' wrote")
    parser.add_argument("out", metavar="OUT", help="the folder to write the pages into")
    parser.add_argument("--roster", metavar="CSV",
                        help="the class roster: names and emails in index.csv, and who has "
                             "no page")
    args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))
    try:
        done = write_feedback(args.results, args.out, roster=args.roster)
    except (GradebookError, RosterError) as exc:
        print(f"labkit feedback: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"labkit feedback: error: cannot write into {args.out} ({exc.strerror or exc})",
              file=sys.stderr)
        return 2
    print(f"labkit feedback: {len(done['written'])} page(s) -> {args.out}")
    if done["missing"]:
        print(f"labkit feedback: {len(done['missing'])} student(s) of the roster have no "
              f"graded submission: {', '.join(done['missing'][:10])}")
    return 0
