"""How long each notebook, and the whole course, takes to execute under nbmake.

Each figure is the time pytest reports for ``pytest --nbmake <notebook>`` (its own
start-up excluded), the median of several runs in a fresh process each; the baseline is
an empty notebook under nbmake in the same run, which is what starting a kernel costs.
Targets come from the lecture issues: 30 s a notebook (lectures 3 and 4: 40 s) and
120 s for the five lecture notebooks together, run as one nbmake session.

Run ``python benchmarks/bench_notebooks.py [--quick]``.
"""

from __future__ import annotations

import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from _common import Row, print_rows

__all__ = ["nbmake_seconds", "rows"]

REPO = Path(__file__).resolve().parents[1]
NOTEBOOKS = REPO / "notebooks"
TARGETS = {"00": 30.0, "01": 30.0, "02": 30.0, "03": 40.0, "04": 40.0, "05": 30.0}
COURSE = ("01", "02", "03", "04", "05")
COURSE_TARGET = 120.0
_REPORTED = re.compile(r"\bin (\d+(?:\.\d+)?)s\b")


def nbmake_seconds(notebooks: list[Path], *, timeout: float = 600.0) -> tuple[float, bool, str]:
    """Run nbmake on `notebooks` once; ``(seconds pytest reports, passed, last line)``.

    Falls back to the wall time when pytest prints no duration.
    """
    command = [sys.executable, "-m", "pytest", "--nbmake", "-p", "no:cacheprovider", "-q",
               *map(str, notebooks)]
    start = time.perf_counter()
    try:
        done = subprocess.run(command, cwd=REPO, capture_output=True, text=True,
                              timeout=timeout)
    except subprocess.TimeoutExpired:
        return time.perf_counter() - start, False, f"timed out after {timeout:.0f} s"
    wall = time.perf_counter() - start
    lines = done.stdout.strip().splitlines() or ["(no output)"]
    found = _REPORTED.findall(lines[-1])
    return (float(found[-1]) if found else wall), done.returncode == 0, lines[-1]


def _median_run(notebooks: list[Path], repeat: int, timeout: float) -> tuple[float, bool, str]:
    runs = [nbmake_seconds(notebooks, timeout=timeout) for _ in range(repeat)]
    ok = all(r[1] for r in runs)
    last = next((r[2] for r in runs if not r[1]), runs[-1][2])
    return statistics.median(r[0] for r in runs), ok, last


def _empty_notebook(folder: Path) -> Path:
    import nbformat

    nb = nbformat.v4.new_notebook()
    nb.metadata.kernelspec = {"name": "python3", "display_name": "Python 3",
                              "language": "python"}
    nb.cells = [nbformat.v4.new_code_cell("pass")]
    path = folder / "empty.ipynb"
    nbformat.write(nb, path)
    return path


def _label(name: str, ok: bool, last: str) -> str:
    return name if ok else f"{name} — nbmake FAILED ({last[:60]})"


def rows(quick: bool = False) -> list[Row]:
    """One row per notebook (``--quick``: 00 only, one run) and one for the course."""
    repeat = 1 if quick else 3
    found = sorted(NOTEBOOKS.glob("[0-9][0-9]_*.ipynb"))
    if quick:
        found = found[:1]
    result: list[Row] = []
    with tempfile.TemporaryDirectory() as folder:
        empty = _empty_notebook(Path(folder))
        baseline, _, _ = _median_run([empty], repeat, 120.0)
    result.append(Row("nbmake: empty notebook (kernel start)", baseline))
    for path in found:
        seconds, ok, last = _median_run([path], repeat, 600.0)
        result.append(Row(_label(f"nbmake: {path.name} (median of {repeat})", ok, last),
                          seconds, target=TARGETS.get(path.name[:2], 30.0),
                          baseline=baseline, baseline_name="empty"))
    if not quick:
        lectures = [p for p in found if p.name[:2] in COURSE]
        if lectures:
            seconds, ok, last = nbmake_seconds(lectures, timeout=900.0)
            present = f"{len(lectures)} of {len(COURSE)} notebooks present"
            result.append(Row(_label(f"nbmake: course 01–05, one session ({present})", ok,
                                     last), seconds, target=COURSE_TARGET,
                              baseline=baseline * len(lectures),
                              baseline_name=f"{len(lectures)}× empty"))
    return result


if __name__ == "__main__":
    print_rows(rows(quick="--quick" in sys.argv), title="notebooks under nbmake")
