"""What a fresh kernel costs: its first live view, and its memory with every view open.

* First live view: a fresh Python process runs the getting-started cell (import labkit's
  scene and ``LiveView``, make the view, encode its first JPEG) and reports the seconds
  from the cell's first line to the JPEG, and where they went (imports, the first
  window, the scene's first frame). The baseline is the same process's own start-up
  (``python -c pass``), measured turn about. Target (issue 17): ≤ 2 s.
* Memory: each lecture notebook runs in a kernel of its own (nbclient), every cell,
  leaving its live views open; the kernel's resident memory after the last cell and at
  its peak. Target: under 1 GB. Skipped in ``--quick``.

Run ``python benchmarks/bench_kernel.py [--quick]``.
"""

from __future__ import annotations

import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from _common import Row, print_rows

__all__ = ["first_view", "notebook_memory", "rows"]

REPO = Path(__file__).resolve().parents[1]
FIRST_VIEW_TARGET_S = 2.0
MEMORY_TARGET_MB = 1024.0

_CELL = """
import json, time
start = time.perf_counter()
from labkit.render.basics import LitScene
from labkit.widgets import LiveView
imported = time.perf_counter()
from labkit.render.plotter import grab, make_plotter
window = make_plotter((64, 64)); grab(window); window.close()
windowed = time.perf_counter()
view = LiveView(LitScene())
assert view.still()[:2] == b"\\xff\\xd8"
done = time.perf_counter()
print(json.dumps({"total": done - start, "imports": imported - start,
                  "window": windowed - imported, "scene": done - windowed}))
"""


def first_view() -> dict[str, float]:
    """One fresh process's figures for the getting-started cell (seconds)."""
    done = subprocess.run([sys.executable, "-c", _CELL], capture_output=True, text=True,
                          cwd=REPO, check=True, timeout=300)
    return json.loads(done.stdout.strip().splitlines()[-1])


def _python_start() -> float:
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", "pass"], check=True, timeout=60)
    return time.perf_counter() - start


def notebook_memory(path: Path) -> tuple[float, float]:
    """(resident MB after the last cell, peak resident MB) of `path`'s kernel."""
    import nbclient
    import nbformat

    notebook = nbformat.read(path, as_version=4)
    client = nbclient.NotebookClient(notebook, timeout=600, kernel_name="python3",
                                     allow_errors=True,
                                     resources={"metadata": {"path": str(path.parent)}})
    with client.setup_kernel():
        for index, cell in enumerate(notebook.cells):
            if cell.cell_type == "code":
                client.execute_cell(cell, index)
        pid = client.km.provisioner.process.pid
        fields = {}
        with open(f"/proc/{pid}/status") as status:
            for line in status:
                key, _, value = line.partition(":")
                fields[key] = value
    return (int(fields["VmRSS"].split()[0]) / 1024, int(fields["VmHWM"].split()[0]) / 1024)


def rows(quick: bool = False) -> list[Row]:
    runs = 1 if quick else 3
    views, starts = [], []
    for _ in range(runs):
        starts.append(_python_start())
        views.append(first_view())
    median = {key: statistics.median(v[key] for v in views) for key in views[0]}
    base = statistics.median(starts)
    out = [Row("fresh kernel: first live view (00 scene) from the cell's start",
               median["total"], target=FIRST_VIEW_TARGET_S, baseline=base,
               baseline_name="python start-up"),
           Row("  of which imports (labkit scene, LiveView, ipywidgets)", median["imports"]),
           Row("  of which VTK's first window", median["window"]),
           Row("  of which the view and its first JPEG", median["scene"])]
    if quick:
        return out
    for path in sorted((REPO / "notebooks").glob("0[0-9]_*.ipynb")):
        try:
            resident, peak = notebook_memory(path)
        except Exception as exc:  # one notebook's trouble is its own row
            out.append(Row(f"{path.stem}: {type(exc).__name__}: {str(exc)[:40]}",
                           float("nan"), unit=" MB"))
            continue
        out.append(Row(f"{path.stem}: kernel resident, every view open", resident,
                       unit=" MB", target=MEMORY_TARGET_MB))
        out.append(Row(f"{path.stem}: kernel peak resident", peak, unit=" MB",
                       target=MEMORY_TARGET_MB))
    return out


if __name__ == "__main__":
    print_rows(rows(quick="--quick" in sys.argv), title="a fresh kernel")
