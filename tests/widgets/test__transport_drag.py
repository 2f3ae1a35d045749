"""A continuous slider drag in JupyterLab, as a student makes it, checked by its pixels.

A two-cell notebook holds labkit's getting-started scene in a live view. Its rotation
slider is dragged for 2 s at 30 mouse moves a second (MouseEvents dispatched from the
page, see ``tests/browser/e2e_views.py``). The test checks what must hold however busy
the machine is: new pictures arrive while the mouse is down (a weak lower bound; the
frame rate itself is a benchmark row, ``benchmarks/bench_browser.py``), and once the
picture has settled it is the kernel's frame for the value the slider shows, within
JPEG's error, while the frame of the drag's first value is far from it (so the
comparison can fail). Screenshots go to ``tests/_artifacts/drag/``.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "browser"))
import e2e_servers as servers
from e2e_lab import LabPage
from e2e_views import JPEG_MEAN_ERROR, browser_picture, drag_frame_rate, live_view

pytestmark = [pytest.mark.browser, pytest.mark.slow]

MIN_FRAMES_DURING = 3  # in 2 s: far below the 20/s target, above "nothing moved"


def _notebook(folder: Path, transport: str) -> Path:
    import nbformat

    nb = nbformat.v4.new_notebook()
    nb.metadata.kernelspec = {"name": "python3", "display_name": "Python 3",
                              "language": "python"}
    nb.cells = [
        nbformat.v4.new_code_cell("from labkit.render.basics import LitScene\n"
                                  "from labkit.widgets import LiveView"),
        nbformat.v4.new_code_cell(f"view = LiveView(LitScene(), transport={transport!r})\n"
                                  "view"),
        nbformat.v4.new_code_cell("pass  # replaced by the test after the drag"),
    ]
    path = folder / f"drag_{transport}.ipynb"
    nbformat.write(nb, path)
    return path


def _kernel_frames(notebook: LabPage, folder: Path, values: list[int]) -> list[np.ndarray]:
    """Frames of a fresh LitScene at each rotation, drawn in the notebook's kernel, and
    the view's own slider and scene checked to hold the last value."""
    path = folder / "kernel_frames.npy"
    notebook.set_source(2, (
        "import numpy as np\n"
        f"assert view.controls['rotation'].value == {values[-1]}, "
        "view.controls['rotation'].value\n"
        f"assert view.scene.params['rotation'] == {values[-1]}, view.scene.params\n"
        f"_frames = [LitScene(rotation=v).render() for v in {values!r}]\n"
        f"np.save({str(path)!r}, np.stack(_frames))\n"))
    ran = notebook.run_cell(2)
    assert not ran["errors"], ran["errors"]
    return list(np.load(path))


@pytest.mark.parametrize("transport", ["fast", "ipywidgets"])
def test_drag_shows_frames_and_settles_on_the_final_value(transport, tmp_path):
    chromium = servers.require_chromium()
    artifacts = servers.ARTIFACTS / f"drag_{transport}"
    artifacts.mkdir(parents=True, exist_ok=True)
    app = _notebook(tmp_path, transport)
    with servers.jupyter_lab(tmp_path, tmp_path / "lab-home") as server, \
            servers.chromium(chromium, artifacts) as context:
        page = context.new_page()
        try:
            notebook = LabPage(page, server, app.name)
            notebook.open()
            notebook.run_all()
            view = live_view(page, "rotation (°)", timeout=60)
            image = view.locator("img.labkit-live-image").first
            time.sleep(1.0)  # the first frame lands
            start = int(view.locator(".widget-slider .widget-readout").first.inner_text())
            drag = drag_frame_rate(view, "rotation (°)", seconds=2.0, rate=30.0,
                                   from_fraction=0.1, to_fraction=0.9)
            (artifacts / "drag.json").write_text(json.dumps(drag, indent=2))
            view.screenshot(path=str(artifacts / "after_release.png"))
            assert drag["frames_during"] >= MIN_FRAMES_DURING, (
                f"only {drag['frames_during']} new pictures during a "
                f"{drag['drag_s']:.1f} s drag of {drag['moves']} moves")

            final = int(drag["readout"])
            shown = browser_picture(image)
            first, last = _kernel_frames(notebook, tmp_path, [start, final])
        except Exception:
            page.screenshot(path=str(artifacts / "failure.png"))
            raise
        finally:
            page.close()

    assert shown.shape == last.shape, (shown.shape, last.shape)
    error = np.abs(shown.astype(float) - last).mean()
    away = np.abs(shown.astype(float) - first).mean()
    (artifacts / "final.json").write_text(json.dumps(
        {"start": start, "final": final, "mean_error": error, "from_start": away}))
    assert error <= JPEG_MEAN_ERROR, (
        f"the settled picture is {error:.1f} from the kernel's frame at rotation {final} "
        f"(JPEG's error is ≤ {JPEG_MEAN_ERROR}); from the first value {start}: {away:.1f}")
    assert away > 4 * error + 1, (
        f"the frames at {start} and {final} are too alike ({away:.1f}) to tell them apart")
