"""``labkit report RESULTS``: one page about the class after grading, and its data.

``labkit grade … --out RESULTS`` ends with :func:`record_run` (an entry in
``RESULTS/runs.json``) and :func:`write_report`; ``labkit report RESULTS`` runs the
latter alone, rebuilding both files from what is in the folder (after a regrade, or when
several runs wrote into it):

* ``RESULTS/report.html`` — one self-contained page (opens from disk, loads nothing):
  per exercise the points histogram, the share of each outcome and the median run time;
  per case the pass rate, public and hidden; the commonest failure messages, each linked
  to one student's feedback; the similarity of the answers (those equal to labkit's
  reference, and the groups of students who gave the same answer, once names, comments,
  layout and literals are normalised; :mod:`labkit.grading.similarity`); the students
  sortable by total, those that could not be graded first; the runs (when, how long,
  workers, sandbox layers, labkit's version);
* ``RESULTS/summary.json`` — the same figures as data
  (:func:`~labkit.grading.autograde.report_stats.summarise`).

What is missing (an unfinished or unreadable record, an exercise absent from some
notebooks, records of an older labkit) is said on the page, never an error.
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Protocol

from labkit.grading.autograde.report_data import RUNS_FILE, ReportError, load_results
from labkit.grading.autograde.report_figures import Histograms
from labkit.grading.autograde.report_page import render_page
from labkit.grading.autograde.report_stats import summarise
from labkit.grading.autograde.results import atomic_write

__all__ = ["ReportError", "RunFigures", "append_run", "catalogue", "main", "record_run",
           "write_report"]

_TOTAL_BINS = 20


class RunFigures(Protocol):
    """What runs.json records of a finished run: the scheduler's ``RunStats`` has these.

    Declared here, not imported, so that the class report does not import the scheduler
    that calls it.
    """

    @property
    def seconds(self) -> float:
        """Wall time of the grading."""

    @property
    def records(self) -> Sequence[Any]:
        """Each planned submission's record."""

    @property
    def graded(self) -> int:
        """Submissions graded by the run."""

    @property
    def skipped(self) -> int:
        """Submissions left as an earlier run graded them."""

    @property
    def workers(self) -> int:
        """Jobs that ran."""

    @property
    def sandbox(self) -> Sequence[str]:
        """The sandbox layers the children reported."""

    @property
    def warnings(self) -> Sequence[str]:
        """What the instructor was warned of."""

    @property
    def restarts(self) -> int:
        """Fork servers started again."""


def catalogue(bundle: Any) -> list[dict[str, Any]]:
    """List a bundle's notebooks, exercises and case labels as runs.json records them.

    A hidden case appears by its label alone ("hidden case 2").
    """
    return [{"name": notebook["name"], "total_points": notebook.get("total_points"),
             "exercises": [{"id": entry["id"], "points": float(entry["points"]),
                            "cases": [{"name": case.label(index), "hidden": case.hidden}
                                      for index, case in
                                      enumerate(bundle.exercises[entry["id"]].cases)]}
                           for entry in notebook["exercises"]]}
            for notebook in bundle.notebooks]


def append_run(results: Path, run: Mapping[str, Any]) -> None:
    """Add `run` to ``RESULTS/runs.json`` (an unreadable old list is kept aside)."""
    path = results / RUNS_FILE
    runs: Any = []
    if path.exists():
        try:
            runs = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            runs = None
        if not isinstance(runs, list):  # keep what could not be read, for whoever looks
            path.replace(path.with_name(f"{RUNS_FILE}.unreadable-{int(time.time())}"))
            runs = []
    runs.append(dict(run))
    atomic_write(path, json.dumps(runs, indent=1, ensure_ascii=False).encode("utf-8",
                                                                            "replace"))


def record_run(results: Path, bundle: Any, stats: RunFigures,
               limits: Mapping[str, float]) -> dict[str, Any]:
    """Record a finished ``labkit grade`` run in runs.json (`stats`: what it returns)."""
    import labkit

    run = {"started_at": time.strftime("%Y-%m-%dT%H:%M:%SZ",
                                       time.gmtime(time.time() - stats.seconds)),
           "seconds": round(stats.seconds, 3), "submissions": len(stats.records),
           "graded": stats.graded, "skipped": stats.skipped,
           "workers": stats.workers, "sandbox": list(stats.sandbox),
           "warnings": list(stats.warnings), "limits": dict(limits),
           "restarts": stats.restarts, "labkit": labkit.__version__,
           "python": platform.python_version(), "bundle": str(bundle.folder),
           "bundle_sha256": bundle.sha256, "notebooks": catalogue(bundle)}
    append_run(results, run)
    return run


def _pictures(summary: Mapping[str, Any]) -> dict[str, str]:
    histograms = Histograms()
    images = {}
    for exercise in summary["exercises"]:
        counts, top = exercise["points"]["counts"], exercise["max_points"]
        if counts:
            step = top / len(exercise["cases"]) if exercise["cases"] and top > 0 else None
            images[f"exercise:{exercise['id']}"] = histograms.points(counts, top, step=step)
    for notebook in summary["notebooks"]:
        top = notebook["max_points"]
        if top <= 0:
            continue
        width = top / _TOTAL_BINS
        binned: dict[float, int] = {}
        for student in summary["students"]:
            if student["ungradable"] is None and (student["notebook"] or "(unknown)") == \
                    notebook["name"]:
                value = round(round(student["points"] / width) * width, 6)
                binned[value] = binned.get(value, 0) + 1
        images[f"notebook:{notebook['name']}"] = histograms.points(sorted(binned.items()), top,
                                                                   step=width)
    return images


def _shown(value: Any) -> str:
    import numpy as np

    if isinstance(value, np.ndarray):
        return np.array2string(value, precision=4, threshold=12, separator=", ")
    return repr(value)


def hidden_inputs(runs: Sequence[Mapping[str, Any]], limit: int = 240
                  ) -> dict[str, dict[str, str]]:
    """Map exercise id -> hidden case label -> its input, read from the bundle.

    The bundle is that of the latest run whose bundle is still there (empty when none is);
    for the instructor's page only, never for feedback or summary.json.
    """
    from labkit.grading.autograde.grader import Bundle

    for run in reversed(list(runs)):
        try:
            bundle = Bundle(str(run.get("bundle")))
        except Exception:  # moved, deleted or of another labkit: show no inputs
            continue
        found: dict[str, dict[str, str]] = {}
        for exercise_id, graded in bundle.exercises.items():
            for index, case in enumerate(graded.cases):
                if not case.hidden:
                    continue
                text = ", ".join([*map(_shown, case.args),
                                  *(f"{k}={_shown(v)}" for k, v in case.kwargs.items())])
                if case.raises:
                    text += f" → raises {case.raises}"
                if case.name:
                    text = f"{case.name}: {text}"
                found.setdefault(exercise_id, {})[case.label(index)] = (
                    text if len(text) <= limit else text[:limit - 1] + "…")
        return found
    return {}


def write_report(results: str | Path) -> dict[str, Any]:
    """Write ``report.html`` and ``summary.json`` into `results`; return the summary.

    Raises
    ------
    ReportError
        When `results` is not a folder ``labkit grade --out`` wrote to.
    OSError
        When the files cannot be written.
    """
    results = Path(results)
    loaded = load_results(results)
    summary = summarise(loaded)
    page = render_page(summary, _pictures(summary), hidden_inputs(loaded.runs))
    atomic_write(results / "summary.json", json.dumps(
        summary, indent=1, ensure_ascii=False).encode("utf-8", "replace"))
    atomic_write(results / "report.html", page.encode("utf-8", "replace"))
    return summary


def main(argv: Sequence[str] | None = None) -> int:
    """``labkit report RESULTS``; 0 when the report was written, 2 for misuse."""
    parser = argparse.ArgumentParser(
        prog="labkit report",
        description="Rebuild RESULTS/report.html (one page about the class) and "
                    "RESULTS/summary.json (its figures as data) from what 'labkit grade "
                    "--out RESULTS' left there.",
        epilog="'labkit grade' writes both itself; run this after editing or merging "
               "results folders. Exit status 0 when written, 2 for misuse.")
    parser.add_argument("results", metavar="RESULTS", help="the folder 'labkit grade' wrote")
    parser.add_argument("--quiet", action="store_true", help="print nothing but errors")
    args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))
    try:
        summary = write_report(args.results)
    except ReportError as exc:
        print(f"labkit report: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"labkit report: error: cannot write the report into {args.results} "
              f"({exc.strerror or exc})", file=sys.stderr)
        return 2
    if not args.quiet:
        counts = summary["submissions"]
        print(f"wrote {Path(args.results) / 'report.html'} and summary.json: "
              f"{counts['total']} submission(s), {counts['ungradable']} not graded, "
              f"{len(summary['exercises'])} exercise(s)")
        for line in summary["missing"]:
            print(f"  missing: {line}")
    return 0
