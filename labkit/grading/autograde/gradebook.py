"""``labkit gradebook RESULTS… --roster roster.csv --format canvas|moodle|csv --out FILE``.

One row per student of the roster (without a roster: per student found), a column per
assignment (each RESULTS folder is one assignment, graded by ``labkit grade --out``) and
a total. A student with no submission gets 0 and the note "missing"; one whose file could
not be graded gets 0 and the reason. Points are after the late penalty (the raw points
and the penalty are their own columns in the ``csv`` format). When a student has several
graded submissions for an assignment, the best counts.

The layouts:

``canvas``
    Canvas's Gradebook import (Grades ▸ Import) takes the layout its export writes:
    the columns ``Student`` ("Last, First"), ``ID`` (Canvas's user id), ``SIS User ID``,
    ``SIS Login ID`` and ``Section`` first (Canvas matches the student by ID, SIS User ID
    or SIS Login ID), then one column per assignment, matched by its name (a name Canvas
    does not know becomes a new assignment), and a second row ``Points Possible`` giving
    each assignment's maximum. The total goes in ``Final Points``, one of the columns the
    export writes and the import ignores as read-only (Canvas computes its own), so it
    can be checked against Canvas's without being imported. Notes are left out: any other
    column would become an assignment. The roster's ``canvas_id`` fills ``ID``, its
    ``id`` ``SIS User ID``, ``sis_login_id`` (else ``email``) ``SIS Login ID``.
``moodle``
    Moodle's CSV grade import (Grades ▸ Import ▸ CSV file) maps one column to a user
    field and each other column to a grade item; its export, whose layout it reads back,
    has ``First name``, ``Last name``, ``ID number``, ``Email address``, then one column
    per grade item named ``<type>: <item> (Real)`` and ``Course total (Real)``. Map
    ``Email address`` (or ``ID number``) to the user, each assignment column to its item;
    the course total is Moodle's to compute and is there to be checked.
``csv``
    labkit's own: ``id``, ``name``, ``email``, per assignment its points, ``raw``,
    ``late penalty`` and ``note`` columns, then ``total`` and ``max total``.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from labkit.grading.autograde.results import atomic_write
from labkit.grading.autograde.roster import Roster, RosterError, Student, read_roster

__all__ = ["FORMATS", "Assignment", "GradebookError", "gradebook_rows", "main",
           "read_assignment", "write_gradebook"]

FORMATS = ("canvas", "moodle", "csv")


class GradebookError(ValueError):
    """A RESULTS folder or option the gradebook cannot use; the message says which."""


@dataclass
class Grade:
    """One student's grade for one assignment."""

    points: float = 0.0
    raw: float = 0.0
    penalty: float = 0.0
    note: str = ""
    folder: str | None = None
    late: dict[str, Any] | None = None


@dataclass
class Assignment:
    """One RESULTS folder: the assignment's name, maximum and grades by student id."""

    name: str
    max_points: float
    folder: Path
    grades: dict[str, Grade] = field(default_factory=dict)


def _number(value: Any) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        return 0.0


def read_assignment(results: str | Path) -> Assignment:
    """Read the grade.json records of one RESULTS folder.

    Raises
    ------
    GradebookError
        When `results` is not a folder ``labkit grade --out`` wrote.
    """
    results = Path(results)
    records = sorted(results.glob("*/grade.json")) if results.is_dir() else []
    if not records:
        what = "holds no <student>/grade.json" if results.is_dir() else "is not a folder"
        raise GradebookError(f"RESULTS must be a folder 'labkit grade --out' wrote; {results} "
                             f"{what}")
    name, top = None, 0.0
    try:
        runs = json.loads((results / "runs.json").read_text(encoding="utf-8"))
        notebooks = runs[-1]["notebooks"]
        name = "+".join(str(n["name"]) for n in notebooks)
        top = sum(_number(n.get("total_points")) for n in notebooks)
    except (OSError, ValueError, LookupError, TypeError):
        pass
    assignment = Assignment(name or "", top, results)
    names: set[str] = set()
    for path in records:
        try:
            record = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        if not isinstance(record, dict):
            continue
        who = str(record.get("student") or record.get("submission") or path.parent.name)
        if record.get("notebook"):
            names.add(str(record["notebook"]))
        assignment.max_points = max(assignment.max_points, _number(record.get("max_points")))
        late = record.get("late") if isinstance(record.get("late"), dict) else None
        reason = record.get("invalid") or record.get("error")
        if reason:
            grade = Grade(note=f"could not be graded: {reason}", folder=path.parent.name)
        else:
            raw = _number(record.get("score"))
            penalty = _number((late or {}).get("penalty_points"))
            grade = Grade(max(0.0, raw - penalty), raw, penalty, folder=path.parent.name,
                          late=late)
            if late and _number(late.get("late_seconds")) > 0:
                from labkit.grading.autograde.deadlines import describe

                grade.note = describe(late)
        best = assignment.grades.get(who)
        if best is None or (grade.points, not grade.note.startswith("could")) > (
                best.points, not best.note.startswith("could")):
            assignment.grades[who] = grade
    if not assignment.name:
        assignment.name = "+".join(sorted(names)) or results.name
    return assignment


def _format(value: float) -> str:
    """Points to the precision they have: 7, 6.5, 11.7 (never 11.700000001)."""
    text = f"{round(value, 4):.4f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def gradebook_rows(assignments: Sequence[Assignment], roster: Roster | None
                   ) -> list[tuple[Student, list[Grade]]]:
    """Per student (the roster's order, else by id) their grade in each assignment."""
    if roster is not None:
        students = list(roster)
    else:
        ids = sorted({who for a in assignments for who in a.grades})
        students = [Student(who) for who in ids]
    rows = []
    for student in students:
        grades = [a.grades.get(student.id) or Grade(note="missing") for a in assignments]
        rows.append((student, grades))
    return rows


def _table(assignments: Sequence[Assignment], roster: Roster | None, layout: str
           ) -> list[list[str]]:
    rows = gradebook_rows(assignments, roster)
    top = sum(a.max_points for a in assignments)
    if layout == "canvas":
        table = [["Student", "ID", "SIS User ID", "SIS Login ID", "Section",
                  *(a.name for a in assignments), "Final Points"],
                 ["Points Possible", "", "", "", "", *(_format(a.max_points)
                                                       for a in assignments), _format(top)]]
        for student, grades in rows:
            first, last = student.names()
            table.append([f"{last}, {first}" if last and first else (first or last or
                                                                     student.id),
                          student.get("canvas_id"), student.id,
                          student.get("sis_login_id") or student.email,
                          student.get("section"), *(_format(g.points) for g in grades),
                          _format(sum(g.points for g in grades))])
        return table
    if layout == "moodle":
        table = [["First name", "Last name", "ID number", "Email address",
                  *(f"Assignment: {a.name} (Real)" for a in assignments),
                  "Course total (Real)"]]
        for student, grades in rows:
            first, last = student.names()
            table.append([first, last, student.id, student.email,
                          *(_format(g.points) for g in grades),
                          _format(sum(g.points for g in grades))])
        return table
    header = ["id", "name", "email"]
    for a in assignments:
        header += [a.name, f"{a.name} raw", f"{a.name} late penalty", f"{a.name} note"]
    table = [[*header, "total", "max total"]]
    for student, grades in rows:
        row = [student.id, student.name, student.email]
        for g in grades:
            row += [_format(g.points), _format(g.raw), _format(g.penalty), g.note]
        table.append([*row, _format(sum(g.points for g in grades)), _format(top)])
    return table


def write_gradebook(results: Sequence[str | Path], out: str | Path, *, layout: str = "csv",
                    roster: Roster | str | Path | None = None) -> dict[str, Any]:
    """Write the gradebook of the RESULTS folders `results` to `out`.

    Returns ``{"rows", "assignments", "strangers"}``: the number of student rows, the
    assignments' names, and the graded students the roster does not list (left out).

    Raises
    ------
    GradebookError, RosterError
        For an unknown `layout`, a RESULTS folder that is none, two folders of the same
        assignment, or a roster that cannot be read.
    """
    if layout not in FORMATS:
        raise GradebookError(f"format must be one of {', '.join(FORMATS)}; got {layout!r}")
    if roster is not None and not isinstance(roster, Roster):
        roster = read_roster(roster)
    assignments = [read_assignment(folder) for folder in results]
    seen: dict[str, Path] = {}
    for a in assignments:
        if a.name in seen:
            raise GradebookError(f"{seen[a.name]} and {a.folder} both grade {a.name!r}; give "
                                 "each assignment's RESULTS folder once")
        seen[a.name] = a.folder
    table = _table(assignments, roster, layout)
    buffer = io.StringIO(newline="")
    csv.writer(buffer, lineterminator="\r\n" if layout != "csv" else "\n").writerows(table)
    out = Path(out)
    # a byte-order mark: Excel, which instructors open these in, then reads UTF-8 names
    atomic_write(out, ("\ufeff" if layout != "csv" else "").encode() +
                 buffer.getvalue().encode("utf-8", "backslashreplace"))
    strangers = sorted({who for a in assignments for who in a.grades}
                       - ({s.id for s in roster} if roster is not None else set()))
    return {"rows": len(table) - (2 if layout == "canvas" else 1),
            "assignments": [a.name for a in assignments],
            "strangers": strangers if roster is not None else []}


def main(argv: Sequence[str] | None = None) -> int:
    """``labkit gradebook ...``; 0 when written, 2 for misuse."""
    parser = argparse.ArgumentParser(
        prog="labkit gradebook",
        description="One row per student, a column per assignment (each RESULTS folder "
                    "'labkit grade --out' wrote) and a total, in the layout an LMS's grade "
                    "import reads.",
        epilog="canvas: Canvas's Gradebook import (Points Possible row; the total in "
               "'Final Points', which Canvas ignores on import). moodle: Moodle's CSV grade "
               "import (map 'Email address' or 'ID number' to the user). csv: labkit's own, "
               "with raw points, late penalty and a note per assignment. A student without "
               "a submission gets 0, noted 'missing' in csv.")
    parser.add_argument("results", nargs="+", metavar="RESULTS",
                        help="one results folder per assignment")
    parser.add_argument("--roster", metavar="CSV", help="the class roster (id, name, email, "
                        "...): one row per student of it, in its order")
    parser.add_argument("--format", choices=FORMATS, default="csv", help="the layout "
                        "(default: %(default)s)")
    parser.add_argument("--out", required=True, metavar="FILE", help="the CSV file to write")
    args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))
    try:
        done = write_gradebook(args.results, args.out, layout=args.format, roster=args.roster)
    except (GradebookError, RosterError) as exc:
        print(f"labkit gradebook: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"labkit gradebook: error: cannot write {args.out} ({exc.strerror or exc})",
              file=sys.stderr)
        return 2
    print(f"labkit gradebook: {done['rows']} student(s) x {len(done['assignments'])} "
          f"assignment(s) ({', '.join(done['assignments'])}) -> {args.out} ({args.format})")
    if done["strangers"]:
        print(f"labkit gradebook: warning: {len(done['strangers'])} graded student(s) are not "
              f"in the roster and were left out: {', '.join(done['strangers'][:10])}",
              file=sys.stderr)
    return 0
