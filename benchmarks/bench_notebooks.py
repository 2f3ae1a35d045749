"""How long each notebook, and the whole course, takes to execute under nbmake.

All notebooks run in one ``pytest --nbmake`` session (one pytest start-up); each
figure is a notebook's ``call`` time as pytest's ``--durations`` reports it (its kernel
start and every cell), the median over several sessions. The baseline is an empty
notebook in the same sessions: what starting a kernel costs. The course figure is the
sum of the five lecture notebooks' times within a session.
Targets come from the lecture issues: 30 s a notebook (lectures 3 and 4: 40 s) and
120 s for the five lecture notebooks together, run as one nbmake session.

Run ``python benchmarks/bench_notebooks.py [--quick]``.
"""

from __future__ import annotations

import json
import re
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from _common import Row, print_rows

__all__ = ["nbmake_session", "rows"]

REPO = Path(__file__).resolve().parents[1]
NOTEBOOKS = REPO / "notebooks"
TARGETS = {"00": 30.0, "01": 30.0, "02": 30.0, "03": 40.0, "04": 40.0, "05": 30.0}
COURSE = ("01", "02", "03", "04", "05")
COURSE_TARGET = 120.0
_CALL = re.compile(r"^\s*(\d+(?:\.\d+)?)s call\s+\S*::(\S+)", re.MULTILINE)
_FAILED = re.compile(r"^(?:FAILED|ERROR) \S*::(\S+)", re.MULTILINE)


@dataclass
class Session:
    """One ``pytest --nbmake`` run: each notebook's time and verdict, and the wall time."""

    seconds: dict[str, float]
    failed: dict[str, str]
    wall: float
    error: str = ""


def nbmake_session(notebooks: list[Path], *, timeout: float = 900.0) -> Session:
    """Run nbmake once over `notebooks` in one pytest process.

    Each notebook's time is its ``call`` duration as pytest reports it (kernel start and
    every cell), read from ``--durations``.
    """
    command = [sys.executable, "-m", "pytest", "--nbmake", "-p", "no:cacheprovider", "-q",
               "--durations=0", "--durations-min=0", *map(str, notebooks)]
    start = time.perf_counter()
    try:
        done = subprocess.run(command, cwd=REPO, capture_output=True, text=True,
                              timeout=timeout)
    except subprocess.TimeoutExpired:
        return Session({}, {}, time.perf_counter() - start,
                       f"nbmake did not finish within {timeout:.0f} s")
    wall = time.perf_counter() - start
    seconds = {name: float(value) for value, name in _CALL.findall(done.stdout)}
    failed = {}
    for line in done.stdout.splitlines():
        found = _FAILED.match(line)
        if found:
            failed[found.group(1)] = line.split(" - ", 1)[-1][:60]
    error = "" if seconds else (done.stdout.strip().splitlines() or ["(no output)"])[-1]
    return Session(seconds, failed, wall, error)


def _empty_notebook(folder: Path) -> Path:
    # Written by hand: importing nbformat here would cost seconds (its jsonschema import).
    nb = {"nbformat": 4, "nbformat_minor": 5,
          "metadata": {"kernelspec": {"name": "python3", "display_name": "Python 3",
                                      "language": "python"}},
          "cells": [{"cell_type": "code", "id": "empty", "metadata": {}, "source": "pass",
                     "execution_count": None, "outputs": []}]}
    path = folder / "empty.ipynb"
    path.write_text(json.dumps(nb))
    return path


def rows(quick: bool = False) -> list[Row]:
    """One row per notebook and one for the course (``quick``: 00 only, one session)."""
    repeat = 1 if quick else 3
    found = sorted(NOTEBOOKS.glob("[0-9][0-9]_*.ipynb"))
    if quick:
        found = found[:1]
    with tempfile.TemporaryDirectory() as folder:
        empty = _empty_notebook(Path(folder))
        sessions = [nbmake_session([empty, *found]) for _ in range(repeat)]
    broken = [s.error for s in sessions if s.error]
    if broken:
        raise RuntimeError(f"nbmake gave no timings: {broken[0]}")

    def median(name: str) -> float:
        return statistics.median(s.seconds.get(name, float("nan")) for s in sessions)

    def failed(name: str) -> str:
        return next((s.failed[name] for s in sessions if name in s.failed), "")

    runs = f"median of {repeat}" if repeat > 1 else "1 run"
    baseline = median(empty.name)
    result = [Row(f"nbmake: empty notebook (kernel start), {runs}", baseline)]
    for path in found:
        why = failed(path.name)
        label = f"nbmake: {path.name}" + (f" — FAILED: {why}" if why else f", {runs}")
        result.append(Row(label, median(path.name), target=TARGETS.get(path.name[:2], 30.0),
                          baseline=baseline, baseline_name="empty"))
    lectures = [p.name for p in found if p.name[:2] in COURSE]
    if lectures:
        course = statistics.median(sum(s.seconds.get(n, float("nan")) for n in lectures)
                                   for s in sessions)
        present = f"{len(lectures)} of {len(COURSE)} present"
        label = f"nbmake: course 01–05 together ({present}), {runs}"
        if any(failed(n) for n in lectures):
            label += " — some FAILED"
        result.append(Row(label, course, target=COURSE_TARGET,
                          baseline=baseline * len(lectures),
                          baseline_name=f"{len(lectures)}× empty"))
    result.append(Row(f"nbmake: whole session, wall, incl. pytest start-up, {runs}",
                      statistics.median(s.wall for s in sessions)))
    return result


if __name__ == "__main__":
    print_rows(rows(quick="--quick" in sys.argv), title="notebooks under nbmake")
