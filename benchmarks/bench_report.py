"""How fast the class report is written for a large class: 500 submissions.

The results folder is made up by ``synthetic_results`` of tests/grading/autograde/samples.py
(what ``labkit grade`` would leave: one grade.json, results.json and feedback.html per
submission and a runs.json; 3 lectures × 5 exercises × 8 cases, fixed seed), so nothing
is graded. The figure is ``labkit report RESULTS`` as a command, start-up and
matplotlib's import included (median of 3 runs), in wall time and in CPU time (on a
shared machine the first counts the queue too); the baseline, run alongside, is a fresh
process that only reads every grade.json back (what any report must pay).

Run ``python benchmarks/bench_report.py [--quick]`` (quick: one run of each).
"""

from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
#: The grading tests' sample submissions and results (tests/grading/autograde/samples.py).
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "grading" / "autograde"))
from _common import Row, print_rows

__all__ = ["rows"]

SUBMISSIONS = 500
_READ_ONLY = ("import sys\nfrom labkit.grading.autograde.report_data import load_results\n"
              "load_results(sys.argv[1])\n")


def _seconds(command: list[str]) -> tuple[float, float]:
    """Wall and CPU seconds (user + system) of a command run to the end."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(command, capture_output=True, text=True, timeout=300, check=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def rows(quick: bool = False) -> list[Row]:
    from samples import synthetic_results

    from labkit.grading.autograde.report import _pictures, write_report
    from labkit.grading.autograde.report_data import load_results
    from labkit.grading.autograde.report_stats import summarise

    repeat = 1 if quick else 3
    with tempfile.TemporaryDirectory(prefix="bench-report-") as tmp:
        results = synthetic_results(Path(tmp) / "results", SUBMISSIONS, seed=2026)
        report, reading = [], []
        for _ in range(repeat):  # turn about, so a busy moment hurts both alike
            report.append(_seconds([sys.executable, "-m", "labkit", "report", str(results),
                                    "--quiet"]))
            reading.append(_seconds([sys.executable, "-c", _READ_ONLY, str(results)]))
        summary = summarise(load_results(results))
        start = time.perf_counter()
        _pictures(summary)  # matplotlib imported by now: the drawing alone
        drawing = time.perf_counter() - start
        start = time.perf_counter()
        write_report(results)
        warm = time.perf_counter() - start
        size = (results / "report.html").stat().st_size / 1024
    ours, baseline = (statistics.median(w for w, _ in t) for t in (report, reading))
    cpu, baseline_cpu = (statistics.median(c for _, c in t) for t in (report, reading))
    pictures = len(summary["exercises"]) + len(summary["notebooks"])
    load = os.getloadavg()[0]
    return [
        Row(f"report: {SUBMISSIONS} submissions, labkit report (fresh process)", ours,
            target=5.0, baseline=baseline, baseline_name="reading the records"),
        # on a busy machine the wall time measures the queue; the CPU time, the work
        Row(f"report: CPU time of that command (load {load:.1f})", cpu, target=5.0,
            baseline=baseline_cpu, baseline_name="reading the records"),
        Row("report: the same, in a process that wrote one before", warm),
        Row(f"report: drawing its {pictures} histograms (matplotlib)", drawing),
        Row("report: report.html, self-contained", size, unit=" KiB"),
    ]


if __name__ == "__main__":
    print_rows(rows("--quick" in sys.argv), title="labkit report")
