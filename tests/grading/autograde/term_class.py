"""The instructor's term as data: a class of 20 with a roster, graded, regraded, exported.

Support module of the term tests (test_term.py, test_gradebook.py, test_handout.py); the
``term`` fixture in tests/conftest.py grades it once for all of them.
"""

from __future__ import annotations

import csv
import json
import os
from datetime import datetime, timedelta, timezone
from pathlib import Path

from samples import submission

from labkit.cli import main as cli_main

MASTERS = Path(__file__).parents[2] / "golden" / "masters"
HIDDEN_INPUT_TEXTS = ("np.tile", "-0.6", "0.6, 0.0, 0.8", "BEGIN HIDDEN")
_HEAD = "def lambert(N, L):\n    N = np.asarray(N, float)\n    L = np.asarray(L, float)\n"
CORRECT = _HEAD + "    return np.maximum((N * L).sum(-1), 0.0)\n"
UNCLAMPED = _HEAD + "    return (N * L).sum(-1)\n"
DEADLINE = datetime(2025, 3, 1, 23, 59, tzinfo=timezone.utc)
POLICY = "10%/day,max=3d"
#: id -> (answer, submitted this long after the deadline); None: the stub; s20 submits
#: nothing; s05 has a two-day extension; s06 is 1.5 days late (two started days: 20 %),
#: s07 five days (counted as three: 30 %); s03 hands in the stub, then a fixed notebook.
CLASS = {f"s{n:02d}": ((CORRECT if n % 3 else UNCLAMPED) if n not in (3, 11) else None,
                       timedelta(hours=-2)) for n in range(1, 20)}
CLASS["s05"] = (CORRECT, timedelta(days=1))
CLASS["s06"] = (CORRECT, timedelta(days=1, hours=12))
CLASS["s07"] = (UNCLAMPED, timedelta(days=5))


def write_roster(path: Path) -> Path:
    """Write the roster of 20 students (s05 with a two-day extension); return its path."""
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f)
        writer.writerow(["id", "name", "email", "extension", "section", "canvas_id"])
        for n in range(1, 21):
            writer.writerow([f"s{n:02d}", f"Ada{n} Student{n}", f"s{n:02d}@uni.example",
                             "2d" if n == 5 else "", "A" if n % 2 else "B", str(1000 + n)])
    return path


def write_notebook(subs: Path, who: str, student: dict, answer: str | None,
                   delay: timedelta) -> None:
    """Write `who`'s notebook with `answer` (None: the stub), dated `delay` past the deadline."""
    folder = subs / who
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "fixture.ipynb"
    sources = {"basics.lambert": answer} if answer else {}
    path.write_text(json.dumps(submission(student, sources)), encoding="utf-8")
    stamp = (DEADLINE + delay).timestamp()
    os.utime(path, (stamp, stamp))


def grade_cli(*args: str) -> int:
    """Run ``labkit grade`` with the term's deadline and late-penalty policy."""
    return cli_main(["grade", *args, "--quiet", "--jobs", "2", "--timeout", "5",
                     "--deadline", DEADLINE.isoformat(), "--late-penalty", POLICY])


def read_csv(path: Path) -> list[list[str]]:
    """Read a CSV file the grader wrote (a BOM allowed)."""
    with open(path, newline="", encoding="utf-8-sig") as f:
        return list(csv.reader(f))


def grade_term(root: Path) -> dict:
    """Assign the fixture master, grade a class of 20 with a roster, regrade one, export.

    In `root`: the bundle, the roster, the submissions (one stub, late and extended ones),
    the results after the regrade of s03, the three gradebook layouts and the feedback
    pages. Returns what the tests read.
    """
    assert cli_main(["assign", "--quiet", str(MASTERS), str(root / "dist")]) == 0
    bundle = root / "dist" / "fixture"
    student = json.loads((bundle / "student" / "fixture.ipynb").read_text("utf-8"))
    roster = write_roster(root / "roster.csv")
    subs = root / "submissions"
    for who, (answer, delay) in CLASS.items():
        write_notebook(subs, who, student, answer, delay)
    results = root / "results"
    first = grade_cli(str(bundle / "autograder"), str(subs), "--out", str(results),
                   "--roster", str(roster))
    before = json.loads((results / "s03" / "grade.json").read_text("utf-8"))
    write_notebook(subs, "s03", student, CORRECT, timedelta(hours=-1))  # the regrade
    again = grade_cli(str(bundle / "autograder"), str(subs / "s03"), "--out", str(results),
                   "--roster", str(roster), "--student", "s03")
    books = {}
    for layout in ("canvas", "moodle", "csv"):
        out = root / f"gradebook-{layout}.csv"
        assert cli_main(["gradebook", str(results), "--roster", str(roster), "--format",
                         layout, "--out", str(out)]) == 0
        books[layout] = read_csv(out)
    assert cli_main(["feedback", str(results), str(root / "feedback"), "--roster",
                     str(roster)]) == 0
    return {"root": root, "results": results, "first": first, "again": again, "books": books,
            "before": before, "bundle": bundle, "roster": roster, "subs": subs,
            "student": student}


def read_record(term: dict, who: str) -> dict:
    """Read `who`'s grade.json."""
    return json.loads((term["results"] / who / "grade.json").read_text("utf-8"))


def expected_points(term: dict) -> dict[str, float]:
    """Each student's points after the late penalty, as every gradebook layout must show."""
    points = {}
    for who in CLASS:
        record = read_record(term, who)
        points[who] = round(record["score"] - record["late"]["penalty_points"], 4)
    points["s20"] = 0.0
    return points
