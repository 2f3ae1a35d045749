"""An instructor's term at class size: grading 200 students, the gradebook, the feedback.

200 students of lecture 1 (the submissions of ``bench_grading.make_class``, each in a
folder named by the student's id, with a roster of 200 and file times around a deadline:
a fifth late) are graded with ``labkit grade --roster --deadline --late-penalty --jobs 2``
(the command, start-up included). The baseline, in the same run, grades the same files
without roster or deadline, the plain run: the ratio is what students, lateness and
regrades add. Then ``labkit gradebook`` (each layout) and ``labkit feedback`` for the
class, against the grading run's time.

Memory: the grading job (its fork server, resident at its peak, and the largest exercise
process) from ``labkit grade``'s own report; and a student's kernel: one finished
submission run top to bottom in a fresh kernel (nbclient), resident after the last cell
and at its peak, against a kernel that ran one empty cell (the baseline).

The machine is shared and loaded: the load average is printed with the table.

Run ``python benchmarks/bench_term.py [--quick]`` (quick: 50 students, no kernel).
"""

from __future__ import annotations

import csv
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from _common import Row, print_rows
from bench_grading import _lecture, make_class

__all__ = ["rows"]

STUDENTS = 200
DEADLINE = 1_740_873_540  # 2025-03-01T23:59:00Z
_PEAK = re.compile(r"fork server (\d+) MB resident, largest exercise process (\d+) MB")


def _layout(subs: Path, folder: Path) -> tuple[Path, Path]:
    """Move each submission to ``<id>/<lecture>.ipynb``; write the roster."""
    lecture = _lecture().name
    students = folder / "students"
    roster = folder / "roster.csv"
    with open(roster, "w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f)
        writer.writerow(["id", "name", "email", "extension"])
        for number, path in enumerate(sorted(subs.glob("*.ipynb"))):
            who = path.stem
            (students / who).mkdir(parents=True)
            target = students / who / lecture
            path.rename(target)
            stamp = DEADLINE + (3600 * (number % 7) if number % 5 == 0 else -3600)
            os.utime(target, (stamp, stamp))
            writer.writerow([who, f"Student {number}", f"{who}@uni.example",
                             "1d" if number % 25 == 0 else ""])
    return students, roster


def _grade(autograder: Path, subs: Path, out: Path, *extra: str) -> tuple[float, str]:
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "labkit", "grade", str(autograder), str(subs),
                           "--out", str(out), "--jobs", "2", *extra],
                          capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if done.returncode not in (0, 1):
        raise RuntimeError(f"labkit grade failed ({done.returncode}): {done.stderr[-2000:]}")
    return seconds, done.stdout


def _timed(*argv: str) -> float:
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "labkit", *argv], capture_output=True,
                          text=True)
    if done.returncode != 0:
        raise RuntimeError(f"labkit {argv[0]} failed: {done.stderr[-2000:]}")
    return time.perf_counter() - start


def _kernel_memory(folder: Path, submission: Path) -> tuple[float, float, float]:
    """(resident MB after the last cell, peak MB, an empty kernel's resident MB)."""
    import nbformat
    from bench_kernel import notebook_memory

    empty = folder / "empty.ipynb"
    notebook = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("pass")])
    nbformat.write(notebook, empty)
    copy = folder / "kernel" / submission.name
    copy.parent.mkdir()
    copy.write_bytes(submission.read_bytes())
    after, peak = notebook_memory(copy)
    bare, _ = notebook_memory(empty)
    return after, peak, bare


def rows(quick: bool = False) -> list[Row]:
    count = 50 if quick else STUDENTS
    with tempfile.TemporaryDirectory(prefix="bench-term-") as tmp:
        folder = Path(tmp)
        autograder, flat = make_class(folder, count)
        students, roster = _layout(flat, folder)
        plain, _ = _grade(autograder, students, folder / "plain")
        term, report = _grade(autograder, students, folder / "term", "--roster", str(roster),
                              "--deadline", "2025-03-01T23:59:00+00:00", "--late-penalty",
                              "10%/day,max=3d")
        books = [_timed("gradebook", str(folder / "term"), "--roster", str(roster),
                        "--format", layout, "--out", str(folder / f"{layout}.csv"))
                 for layout in ("canvas", "moodle", "csv")]
        feedback = _timed("feedback", str(folder / "term"), str(folder / "feedback"),
                          "--roster", str(roster))
        kernel = None if quick else _kernel_memory(folder, next(students.glob(
            "*/*.ipynb")))
        graded = len(list((folder / "term").glob("*/grade.json")))
    peak = _PEAK.search(report)
    server_mb, child_mb = (float(peak.group(1)), float(peak.group(2))) if peak else (0.0, 0.0)
    if graded != count:
        print(f"warning: {graded} of {count} students have a grade.json")
    out = [
        Row(f"term: grade {count} students (roster, deadline), -j2", term,
            target=plain * 1.1, baseline=plain, baseline_name="plain labkit grade"),
        Row("term: seconds per student", term / count, baseline=plain / count,
            baseline_name="plain, per student"),
        Row(f"term: gradebook of {count} (median of 3 layouts)", sorted(books)[1],
            target=0.05 * term, baseline=term, baseline_name="the grading run"),
        Row(f"term: feedback pages for {count}", feedback, target=0.05 * term,
            baseline=term, baseline_name="the grading run"),
        # as labkit grade reports it: with a shader exercise the job's shader server (VTK,
        # Mesa) counts too, so bench_grading's 60 MB target for the Python one is not this
        Row("term: grading job, fork server resident (peak)", server_mb, unit=" MB"),
        Row("term: grading job, largest exercise process", child_mb, unit=" MB",
            target=512.0),
    ]
    if kernel is not None:
        after, top, bare = kernel
        out += [Row("term: a student's kernel after the last cell", after, unit=" MB",
                    target=1024.0, baseline=bare, baseline_name="empty kernel"),
                Row("term: a student's kernel at its peak", top, unit=" MB", target=1024.0,
                    baseline=bare, baseline_name="empty kernel")]
    return out


if __name__ == "__main__":
    print_rows(rows("--quick" in sys.argv), title="the instructor's term")
    print(json.dumps({"load_average": os.getloadavg()[0]}))
