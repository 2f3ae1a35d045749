"""Run every benchmark of the project and print one table.

Each ``benchmarks/bench_<name>.py`` that exists is run in a fresh process of its own (so
a first frame is really a first frame, and a bench that crashes, hangs or raises becomes
a row saying so instead of ending the run). The table opens with the machine, the GL
renderer and the load on the machine, and each bench's line gives the load average
before and after it; each row gives the median measured, the baseline
measured in the same run, the target, the ratio against the target (≥ 1 is good) and
the verdict: a missed target says MISSED.

Usage::

    python benchmarks/run.py            # everything (minutes: notebooks run 3 times)
    python benchmarks/run.py --quick    # a reduced set, under a minute
    python benchmarks/run.py --only foundation notebooks --json results.json
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import subprocess
import sys
import time
from collections.abc import Sequence
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import Row, machine_line

from labkit.lectures import LECTURES

HERE = Path(__file__).resolve().parent

__all__ = ["BenchResult", "discover", "main", "run_bench"]

# The order of the table; benches not named here follow in alphabetical order.
ORDER = ("foundation", *LECTURES, "live", "grading", "report", "shaders", "notebooks",
         "browser", "site")
_MARK = "LABKIT-BENCH-ROWS "


@dataclasses.dataclass
class BenchResult:
    """What one bench gave: its rows, or the error that stopped it, and its wall time."""

    name: str
    rows: list[Row]
    seconds: float
    error: str = ""
    #: 1-minute load average of the machine before and after the bench ran
    load: tuple[float, float] = (math.nan, math.nan)


def discover(only: Sequence[str] = ()) -> list[str]:
    """Names of the benches present (``bench_<name>.py``), in the table's order."""
    present = sorted(p.stem.removeprefix("bench_") for p in HERE.glob("bench_*.py"))
    ordered = [n for n in ORDER if n in present] + [n for n in present if n not in ORDER]
    if only:
        unknown = sorted(set(only) - set(present))
        if unknown:
            raise SystemExit(f"--only: no benchmarks/bench_<name>.py for {unknown}; "
                             f"present: {', '.join(ordered)}")
        ordered = [n for n in ordered if n in only]
    return ordered


def _child(name: str, quick: bool) -> int:
    """In the child process: import the bench, print its rows as one JSON line."""
    import importlib

    module = importlib.import_module(f"bench_{name}")
    payload = [dataclasses.asdict(row) for row in module.rows(quick=quick)]
    sys.stdout.flush()
    # numpy scalars become floats; anything else unreadable fails here, in the child
    print(_MARK + json.dumps(payload, default=float), flush=True)
    return 0


def run_bench(name: str, *, quick: bool, timeout: float) -> BenchResult:
    """Run ``bench_<name>.rows(quick)`` in a fresh process, within `timeout` seconds."""
    command = [sys.executable, str(Path(__file__).resolve()), "--child", name,
               *(["--quick"] if quick else [])]
    before = _load_1min()
    result = _run_child(name, command, timeout)
    result.load = (before, _load_1min())
    return result


def _load_1min() -> float:
    try:
        return os.getloadavg()[0]
    except OSError:
        return math.nan


def _run_child(name: str, command: list[str], timeout: float) -> BenchResult:
    start = time.perf_counter()
    try:
        done = subprocess.run(command, cwd=HERE.parent, capture_output=True, text=True,
                              timeout=timeout)
    except subprocess.TimeoutExpired:
        return BenchResult(name, [], time.perf_counter() - start,
                           f"did not finish within {timeout:.0f} s")
    seconds = time.perf_counter() - start
    for line in done.stdout.splitlines():
        if line.startswith(_MARK):
            try:
                rows = [Row(**fields) for fields in json.loads(line.removeprefix(_MARK))]
            except (TypeError, ValueError) as exc:
                return BenchResult(name, [], seconds, f"unreadable rows ({exc})")
            return BenchResult(name, rows, seconds)
    lines = (done.stderr.strip() or done.stdout.strip() or "(no output)").splitlines()
    last = lines[-1]
    if done.returncode < 0:
        last = f"killed by signal {-done.returncode}; last words: {last}"
    return BenchResult(name, [], seconds, f"exit {done.returncode}: {last}")


def _fmt(value: float | None, unit: str) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "—"
    if unit == "s":
        if value < 1e-3:
            return f"{value * 1e6:.0f} µs"
        return f"{value * 1000:.1f} ms" if value < 1 else f"{value:.2f} s"
    return f"{value:.3g} {unit}".rstrip()


_COLUMNS = (("figure", 66, "<"), ("measured", 11, ">"), ("baseline", 30, ">"),
            ("× base", 7, ">"), ("target", 11, ">"), ("ratio", 6, ">"), ("verdict", 0, "<"))


def _line(cells: Sequence[str]) -> str:
    parts = []
    for (_, width, align), cell in zip(_COLUMNS, cells, strict=True):
        if width and len(cell) > width:
            cell = cell[: width - 1] + "…"
        parts.append(f"{cell:{align}{width}}" if width else cell)
    return "  ".join(parts).rstrip()


def _row_cells(row: Row) -> list[str]:
    baseline = (f"{_fmt(row.baseline, row.unit)} {row.baseline_name}".strip()
                if row.baseline is not None else "—")
    versus = (f"{row.value / row.baseline:.2f}" if row.baseline and row.value is not None
              else "—")
    target = (("≤ " if row.at_most else "≥ ") + _fmt(row.target, row.unit)
              if row.target is not None else "—")
    ratio = f"{row.ratio:.2f}" if row.ratio is not None else "—"
    verdict = {True: "met", False: "MISSED", None: ""}[row.met]
    return [row.figure, _fmt(row.value, row.unit), baseline, versus, target, ratio, verdict]


def print_table(results: Sequence[BenchResult], header: Sequence[str], *,
                quick: bool = False) -> dict[str, int]:
    """Print the one table; returns the counts of met, MISSED, no-target and error rows."""
    counts = {"met": 0, "MISSED": 0, "no target": 0, "error": 0}
    for line in header:
        print(line)
    title = _line([c[0] for c in _COLUMNS])
    print()
    print(title)
    print("=" * len(title))
    for result in results:
        print(f"[{result.name}]  ({result.seconds:.1f} s; load average "
              f"{result.load[0]:.1f} → {result.load[1]:.1f} on {os.cpu_count()} cores)")
        if result.error:
            counts["error"] += 1
            print(_line([f"bench_{result.name}.py", "ERROR", "—", "—", "—", "—",
                         result.error]))
        for row in result.rows:
            cells = _row_cells(row)
            counts[{True: "met", False: "MISSED", None: "no target"}[row.met]] += 1
            print(_line(cells))
        if not result.error and not result.rows:
            print(_line([f"bench_{result.name}.py", "—", "—", "—", "—", "—",
                         "no rows" + (" (skipped in --quick)" if quick else "")]))
    print("-" * len(title))
    print(f"{counts['met']} met, {counts['MISSED']} MISSED, {counts['no target']} without a "
          f"target, {counts['error']} bench(es) errored")
    return counts


def _renderer() -> str:
    try:
        from labkit.doctor import probe

        info = probe(timeout=120)
    except Exception as exc:  # the table still prints on a machine that cannot render
        return f"renderer: unknown ({type(exc).__name__}: {exc})"
    if not info.get("ok"):
        return f"renderer: cannot render ({info.get('error', 'unknown')})"
    return (f"renderer: {info.get('window_class', '?')} · {info.get('vendor', '?')} · "
            f"{info.get('renderer', '?')} · OpenGL {info.get('version', '?')}")


def _load() -> str:
    try:
        one, five, _ = os.getloadavg()
    except OSError:
        return "load: unknown"
    return f"load average {one:.2f} (1 min), {five:.2f} (5 min) on {os.cpu_count()} cores"


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a reduced set, under a minute")
    parser.add_argument("--only", nargs="+", default=(), metavar="NAME",
                        help="run only these benches (bench_NAME.py)")
    parser.add_argument("--timeout", type=float, default=None,
                        help="seconds allowed to each bench (default 60 quick, 1800 full)")
    parser.add_argument("--json", type=Path, help="also write the rows here as JSON")
    parser.add_argument("--child", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        return _child(args.child, args.quick)

    started = time.perf_counter()
    names = discover(args.only)
    timeout = args.timeout or (60.0 if args.quick else 1800.0)
    header = [f"# labkit benchmarks{' (--quick)' if args.quick else ''} · "
              f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}",
              f"machine: {machine_line()}", _renderer(), f"at start: {_load()}",
              "figures are medians; baselines measured in this run; ratio = target ÷ "
              "measured (at least: measured ÷ target), ≥ 1 meets the target"]
    results = []
    for name in names:
        print(f"running bench_{name} ...", file=sys.stderr, flush=True)
        results.append(run_bench(name, quick=args.quick, timeout=timeout))
    header.append(f"at end: {_load()}")
    counts = print_table(results, header, quick=args.quick)
    total = time.perf_counter() - started
    budget = " (over the 60 s a quick run should take)" if args.quick and total > 60 else ""
    print(f"total {total:.1f} s{budget}")
    if args.json:
        args.json.write_text(json.dumps(
            {"header": header, "total_s": total,
             "benches": [{"name": r.name, "seconds": r.seconds, "error": r.error,
                          "load": list(r.load),
                          "rows": [dataclasses.asdict(row) for row in r.rows]}
                         for r in results]}, indent=2))
    return 1 if counts["error"] else 0


if __name__ == "__main__":
    raise SystemExit(main())
