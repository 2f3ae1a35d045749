"""What a student waits for in a real browser: frames during a drag, slider move to new
pixels per lecture view.

First, in JupyterLab, the two-cell app's slider is dragged continuously for 2 s at 30
mouse moves a second (MouseEvents dispatched from the page, as a real mouse sends them):
the row counts the distinct pictures that arrived while the mouse was down (target:
20 a second; the median of three drags) and the time from the release to the last
picture, with the readout it settled on. The view's own transport (slider moves
forwarded as they happen, paced by the frames that come back) is measured turn about
with ``transport="ipywidgets"`` (ipywidgets' own slider messages, one in flight at a
time: the transport the fast one replaced) in the same server, and the row gives the load
average over the drags: on this shared 2-core machine the frame rate follows the CPU
left to the kernel and the browser, so judge the ratio to the baseline.

Each master notebook is served by Voilà on 127.0.0.1 and opened in headless Chromium
(Debian's, driven by playwright; never downloaded); the first live view's first slider
is dragged to several positions and each time the wait from the handle's move to the
picture's pixels changing is timed. A row gives the median and, as "4/5", how many
moves changed pixels. That is the kernel's update plus the widget round trip and the
image decode. The baseline is the same measurement on a two-cell notebook holding
labkit's 00 scene. The target: within 2 s. Skipped in ``--quick`` (a
browser session costs tens of seconds a notebook).

Run ``python benchmarks/bench_browser.py`` (``--drag``: the JupyterLab drags only, ~1 min).
"""

from __future__ import annotations

import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "browser"))
from _common import Row, print_rows

__all__ = ["rows", "slider_latencies"]

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"
TARGET_S = 2.0
DRAG_S, DRAG_RATE, DRAG_FPS_TARGET, DRAG_REPEAT = 2.0, 30.0, 20.0, 3
TRANSPORTS = ("fast", "ipywidgets")
POSITIONS = (0.2, 0.8, 0.35, 0.65, 0.5)


def slider_latencies(context, notebook: Path, home: Path) -> tuple[list[float], str]:
    """Serve `notebook` with Voilà; the latency of each slider move and the slider's name."""
    import e2e_servers
    from e2e_views import drag_slider, keep_image, live_view, wait_image_change

    with e2e_servers.voila(notebook, home) as server:
        page = context.new_page()
        try:
            # Voilà sends the page once every cell has run; widgets then render quickly.
            page.goto(server.url("/"), timeout=240_000, wait_until="load")
            try:
                view = live_view(page, None, timeout=30)
            except Exception as exc:
                raise LookupError("no live view with a slider is left open") from exc
            image = view.locator("img.labkit-live-image").first
            latencies, name = [], ""
            for position in POSITIONS:
                keep_image(image)
                name, _, moved = drag_slider(view, None, position)
                latency, fraction = wait_image_change(image, within=TARGET_S + 3,
                                                      since=moved)
                if fraction > 0:
                    latencies.append(latency)
                time.sleep(0.3)  # let the frame land before the next move
            return latencies, name
        finally:
            page.close()


def _small_app(folder: Path, transport: str = "fast") -> Path:
    cells = ["from labkit.render.basics import LitScene\n"
             "from labkit.widgets import LiveView",
             f"view = LiveView(LitScene(), transport={transport!r})\nview"]
    nb = {"nbformat": 4, "nbformat_minor": 5,
          "metadata": {"kernelspec": {"name": "python3", "display_name": "Python 3",
                                      "language": "python"}},
          "cells": [{"cell_type": "code", "id": f"c{i}", "metadata": {}, "source": source,
                     "execution_count": None, "outputs": []}
                    for i, source in enumerate(cells)]}
    path = folder / ("small_app.ipynb" if transport == "fast" else f"small_app_{transport}.ipynb")
    path.write_text(json.dumps(nb))
    return path


def lab_drags(context, home: Path) -> dict[str, list[dict]]:
    """The two-cell app in JupyterLab, once per transport: continuous 2 s drags of its
    first slider, the transports turn about; each drag's figures and the 1-minute
    load average just after it (``load``), by transport."""
    import os

    import e2e_servers
    from e2e_lab import LabPage
    from e2e_views import drag_frame_rate, live_view

    home.mkdir(parents=True, exist_ok=True)
    apps = {transport: _small_app(home, transport) for transport in TRANSPORTS}
    drags: dict[str, list[dict]] = {transport: [] for transport in TRANSPORTS}
    with e2e_servers.jupyter_lab(home, home / "lab-home") as server:
        pages, views = [], {}
        try:
            for transport, app in apps.items():
                page = context.new_page()
                pages.append(page)
                notebook = LabPage(page, server, app.name)
                notebook.open()
                notebook.run_all()
                views[transport] = live_view(page, None, timeout=60)
            time.sleep(1.0)  # the first frames land
            for _ in range(DRAG_REPEAT):
                for transport, view in views.items():
                    view.page.bring_to_front()
                    drag = drag_frame_rate(view, None, seconds=DRAG_S, rate=DRAG_RATE)
                    drag["load"] = os.getloadavg()[0]
                    drags[transport].append(drag)
        finally:
            for page in pages:
                page.close()
    return drags


def _drag_rows(drags: dict[str, list[dict]]) -> list[Row]:
    def median(transport: str, key: str) -> float:
        values = [d[key] for d in drags[transport] if d[key] is not None]
        return statistics.median(values) if values else float("nan")

    loads = [d["load"] for runs in drags.values() for d in runs]
    moves = median("fast", "moves") / median("fast", "drag_s")
    ipywidgets = median("ipywidgets", "frames_per_s")
    result = [
        Row(f"JupyterLab: distinct frames/s during a {DRAG_S:.0f} s drag of the 00 scene "
            f"(load {min(loads):.1f}–{max(loads):.1f}, {moves:.0f} moves/s)",
            median("fast", "frames_per_s"), unit="/s", target=DRAG_FPS_TARGET,
            at_most=False, baseline=ipywidgets, baseline_name="ipywidgets' own"),
    ]
    def per_move(transport: str) -> float:
        return statistics.median(d["frames_during"] / max(d["moves"], 1)
                                 for d in drags[transport])

    # Under load the page itself dispatches fewer than 30 moves a second, and no drag
    # can show more frames than moves: this row takes the page's pace out.
    result.append(Row("JupyterLab: frames shown per mouse move during the drag",
                      per_move("fast"), unit="", baseline=per_move("ipywidgets"),
                      baseline_name="ipywidgets' own"))
    for transport in TRANSPORTS:
        readouts = sorted({d["readout"] for d in drags[transport]})
        result.append(Row(f"JupyterLab, {transport}: release → last frame (readout "
                          f"{', '.join(readouts)})",
                          median(transport, "last_frame_after_release_s")))
    return result


def rows(quick: bool = False, drag_only: bool = False) -> list[Row]:
    """The drag rows, then one row per lecture notebook's first live view and the
    small-app baseline (not with `drag_only`)."""
    if quick:
        return []
    import e2e_servers

    path, reason = e2e_servers.chromium_path()
    if path is None:
        raise RuntimeError(reason)
    result: list[Row] = []
    with tempfile.TemporaryDirectory() as folder, \
            e2e_servers.chromium(path, Path(folder) / "artifacts") as context:
        home = Path(folder)
        result.extend(_drag_rows(lab_drags(context, home / "lab")))
        if drag_only:
            return result
        times, _ = slider_latencies(context, _small_app(home), home / "small")
        baseline = statistics.median(times) if times else None
        result.append(Row(f"browser: two-cell app, 00 scene, slider → new pixels, "
                          f"{len(times)}/{len(POSITIONS)}", baseline or float("nan"),
                          target=TARGET_S))
        for notebook in sorted(NOTEBOOKS.glob("[0-9][0-9]_*.ipynb")):
            try:
                times, name = slider_latencies(context, notebook, home / notebook.stem)
            except Exception as exc:  # one notebook's trouble is its own row
                result.append(Row(f"browser: {notebook.stem} — {type(exc).__name__}: "
                                  f"{str(exc).splitlines()[0][:50]}", float("nan")))
                continue
            label = (f"browser: {notebook.stem[:2]} '{name}' → new pixels, "
                     f"{len(times)}/{len(POSITIONS)}")
            result.append(Row(label, statistics.median(times) if times else float("nan"),
                              target=TARGET_S, baseline=baseline,
                              baseline_name="two-cell app"))
    return result


if __name__ == "__main__":
    print_rows(rows(quick="--quick" in sys.argv, drag_only="--drag" in sys.argv),
               title="the lecture views in a browser")
