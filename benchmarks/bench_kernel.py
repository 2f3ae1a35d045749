"""What a fresh kernel costs: its first live view, and its memory with every view open.

* First live view, in a real kernel: a fresh ipykernel (jupyter_client) runs the first
  two code cells of ``notebooks/00_getting_started.ipynb`` as they are (the imports,
  then ``view = LiveView(LitScene())``); the figure is the wall time from sending the
  first cell to the second's reply, the JPEG on the widget by then. Its baseline is a
  bare ipykernel's start (launch to ready), measured in the same round. The kernel's CPU
  seconds for the two cells are a row of their own: on a shared machine they move less
  with the load than the wall time does. Target: ≤ 2 s.
* Where the time goes, in a fresh Python process (baseline ``python -c pass``): labkit's
  imports, VTK and PyVista's plotting (imported without matplotlib's pyplot, see
  ``labkit/render/_pyvista.py``), and the view's first frame (window, shaders, JPEG);
  and, for comparison in the same run, the same cell in a process that imports
  ``matplotlib.pyplot`` first, as PyVista's own import does.
* Memory: each lecture notebook runs in a kernel of its own (nbclient), every cell,
  leaving its live views open; the kernel's resident memory after the last cell and at
  its peak. Target: under 1 GB. Skipped in ``--quick``.

Each round runs everything turn about (kernel, process, the pyplot process), so that a
busy moment weighs on each alike; the load average is printed with the table and as the
last row.

Run ``python benchmarks/bench_kernel.py [--quick]``.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from _common import Row, print_rows

__all__ = ["first_view", "kernel_first_view", "notebook_memory", "rows"]

REPO = Path(__file__).resolve().parents[1]
NOTEBOOK = REPO / "notebooks" / "00_getting_started.ipynb"
FIRST_VIEW_TARGET_S = 2.0
MEMORY_TARGET_MB = 1024.0

_CELL = """
import json, time
start = time.perf_counter()
from labkit.render.basics import LitScene
from labkit.widgets import LiveView
imported = time.perf_counter()
from labkit.render._backend import configure
configure()
vtk = time.perf_counter()
view = LiveView(LitScene())
assert view.still()[:2] == b"\\xff\\xd8"
done = time.perf_counter()
print(json.dumps({"total": done - start, "imports": imported - start,
                  "vtk": vtk - imported, "view": done - vtk}))
"""


def first_view(*, pyplot: bool = False) -> dict[str, float]:
    """One fresh process's figures for the getting-started cell (seconds); with `pyplot`,
    the cell imports ``matplotlib.pyplot`` first (counted in its imports)."""
    cell = _CELL.replace("start = time.perf_counter()\n",
                         "start = time.perf_counter()\nimport matplotlib.pyplot\n")
    done = subprocess.run([sys.executable, "-c", cell if pyplot else _CELL], capture_output=True,
                          text=True, cwd=REPO, check=True, timeout=300)
    return json.loads(done.stdout.strip().splitlines()[-1])


def _python_start() -> float:
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", "pass"], check=True, timeout=60)
    return time.perf_counter() - start


def _first_cells() -> list[str]:
    """The notebook's first two code cells: the imports and the first live view."""
    import nbformat

    notebook = nbformat.read(NOTEBOOK, as_version=4)
    cells = [c.source for c in notebook.cells if c.cell_type == "code"][:2]
    if len(cells) < 2 or "LiveView(" not in cells[1]:
        raise RuntimeError(f"{NOTEBOOK.name}'s second code cell no longer makes a LiveView")
    return cells


def _execute(client, code: str, timeout: float = 300) -> None:
    reply = client.execute_interactive(code, timeout=timeout, output_hook=lambda _m: None)
    if reply["content"]["status"] != "ok":
        raise RuntimeError(f"the kernel failed: {reply['content'].get('ename')}: "
                           f"{reply['content'].get('evalue')}")


def kernel_first_view() -> dict[str, float]:
    """A fresh ipykernel: its start (launch to ready), the first two cells' wall time
    from the first's request to the second's reply, and their CPU seconds in the kernel."""
    from jupyter_client.manager import start_new_kernel

    start = time.perf_counter()
    manager, client = start_new_kernel(kernel_name="python3", cwd=str(NOTEBOOK.parent))
    started = time.perf_counter() - start
    try:
        usage = "import resource as _r; _u = _r.getrusage(_r.RUSAGE_SELF); " \
                "_cpu = _u.ru_utime + _u.ru_stime"
        _execute(client, usage)
        first = time.perf_counter()
        for cell in _first_cells():
            _execute(client, cell)
        cells = time.perf_counter() - first
        _execute(client, usage.replace("_cpu =", "_cpu = -_cpu +")
                 + "; assert view.still()[:2] == b'\\xff\\xd8'")
        reply = client.execute_interactive("", user_expressions={"cpu": "_cpu"},
                                           timeout=60, output_hook=lambda _m: None)
        cpu = float(reply["content"]["user_expressions"]["cpu"]["data"]["text/plain"])
    finally:
        client.stop_channels()
        manager.shutdown_kernel(now=True)
    return {"start": started, "cells": cells, "cpu": cpu}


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
    kernels, views, eager, starts = [], [], [], []
    for _ in range(runs):  # turn about
        kernels.append(kernel_first_view())
        starts.append(_python_start())
        views.append(first_view())
        eager.append(first_view(pyplot=True))

    def median(runs: list[dict[str, float]], key: str) -> float:
        return statistics.median(run[key] for run in runs)

    base = statistics.median(starts)
    out = [Row("fresh kernel: 00's first live view, from its first cell", median(kernels, "cells"),
               target=FIRST_VIEW_TARGET_S, baseline=median(kernels, "start"),
               baseline_name="ipykernel start"),
           Row("  the kernel's CPU time for those two cells", median(kernels, "cpu")),
           Row("fresh process: the same cell, from its first line", median(views, "total"),
               target=FIRST_VIEW_TARGET_S, baseline=base, baseline_name="python start-up"),
           Row("  of which imports (labkit scene, LiveView, ipywidgets)",
               median(views, "imports")),
           Row("  of which VTK and PyVista's plotting (no pyplot)", median(views, "vtk")),
           Row("  of which the view: window, shaders, first JPEG", median(views, "view")),
           Row("  the same cell importing matplotlib.pyplot first", median(eager, "total"),
               baseline=base, baseline_name="python start-up")]
    if quick:
        out.append(Row("load average (1 min) at the end", os.getloadavg()[0], unit=""))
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
    out.append(Row("load average (1 min) at the end", os.getloadavg()[0], unit=""))
    return out


if __name__ == "__main__":
    print_rows(rows(quick="--quick" in sys.argv), title="a fresh kernel")
