"""The course as an app: a notebook served by Voilà, its live view driven in Chromium.

Voilà runs the whole notebook when the page is asked for and shows only the outputs,
widgets live. The test drags the live view's slider and checks that the picture's
pixels change (the latency goes to the timings; bench_browser.py judges its 2 s
target). The first test serves a small notebook made here (so the
harness is proven whatever the lecture notebooks hold); the second serves the student
copy of lecture 1. Screenshots and timings go to ``tests/_artifacts/<test>/``.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "browser"))
import e2e_servers as servers
from e2e_views import live_view, slider_changes_picture

from labkit.lectures import NOTEBOOKS as LECTURE_NOTEBOOKS

pytestmark = [pytest.mark.browser, pytest.mark.slow]

NOTEBOOKS = servers.REPO / "notebooks"
SLIDER_LATENCY_S = 2.0


@pytest.fixture(scope="module")
def chromium_path() -> str:
    return servers.require_chromium()


@pytest.fixture(scope="module")
def browser(chromium_path: str):
    with servers.chromium(chromium_path, servers.ARTIFACTS / "voila") as context:
        yield context


def _small_app(folder: Path) -> Path:
    """A two-cell notebook: labkit's getting-started scene in a live view."""
    import nbformat

    nb = nbformat.v4.new_notebook()
    nb.metadata.kernelspec = {"name": "python3", "display_name": "Python 3",
                              "language": "python"}
    nb.cells = [
        nbformat.v4.new_markdown_cell("# A live view as an app"),
        nbformat.v4.new_code_cell("from labkit.render.basics import LitScene\n"
                                  "from labkit.widgets import LiveView"),
        nbformat.v4.new_code_cell("view = LiveView(LitScene())\nview"),
    ]
    path = folder / "small_app.ipynb"
    nbformat.write(nb, path)
    return path


def drive_app(notebook: Path, browser, home: Path, *, slider: str | None, to: float,
              artifacts: Path) -> dict:
    """Serve `notebook` with Voilà, open it, move the slider; returns the timings."""
    artifacts.mkdir(parents=True, exist_ok=True)
    timings: dict[str, object] = {}
    with servers.voila(notebook, home) as server:
        timings["server_start_s"] = server.started_s
        page = browser.new_page()
        try:
            start = time.perf_counter()
            page.goto(server.url("/"), timeout=240_000)
            view = live_view(page, slider, timeout=240)
            timings["page_to_live_view_s"] = time.perf_counter() - start
            figures = slider_changes_picture(view, slider, to, artifacts,
                                                     wait=SLIDER_LATENCY_S + 3)
            timings.update(figures)
            page.screenshot(path=str(artifacts / "page.png"), full_page=True)
            assert figures["pixels_changed"] > 0, (
                f"{notebook.name}: moving {figures['slider']!r} to {figures['readout']} "
                f"changed no pixel within {SLIDER_LATENCY_S + 3:.0f} s")
            # the latency is in the timings; benchmarks/bench_browser.py judges its 2 s
            # target against a baseline of its own run (a test would fail for the load)
            return timings
        except Exception:
            page.screenshot(path=str(artifacts / "failure.png"), full_page=True)
            (artifacts / "server.log").write_text(server.log_tail(200))
            raise
        finally:
            (artifacts / "timings.json").write_text(json.dumps(timings, indent=2))
            page.close()


def test_small_live_view_app_in_voila(browser, tmp_path, record_property):
    """The harness itself: a generated notebook's live view re-renders under Voilà."""
    timings = drive_app(_small_app(tmp_path), browser, tmp_path / "voila",
                        slider="rotation (°)", to=0.75,
                        artifacts=servers.ARTIFACTS / "voila_small_app")
    record_property("timings", timings)
    print(json.dumps(timings))


@pytest.fixture(scope="module")
def student(chromium_path: str, tmp_path_factory: pytest.TempPathFactory
            ) -> tuple[Path, str]:
    return servers.student_copies(NOTEBOOKS, tmp_path_factory.mktemp("assign"))


def test_environment_maps_in_voila(browser, student, tmp_path, record_property):
    """01 as an app: the first live view's first slider re-renders the picture."""
    name = f"{LECTURE_NOTEBOOKS['envmap']}.ipynb"
    assert (NOTEBOOKS / name).exists(), f"notebooks/{name} is missing (labkit/lectures.py " \
        "lists it)"
    notebook = student[0] / name
    assert notebook.exists(), f"{student[1]} wrote no student copy of {name}"
    timings = drive_app(notebook, browser, tmp_path / "voila", slider=None, to=0.7,
                        artifacts=servers.ARTIFACTS / "01_voila")
    record_property("timings", timings)
    print(json.dumps(timings))
