"""The course in a real browser: student copies in JupyterLab, driven by headless Chromium.

Each test generates the student copies with ``labkit assign``, serves them from a
JupyterLab on 127.0.0.1 (free port, random token), opens one notebook in Debian's
Chromium through playwright, runs every cell, drags a live view's slider and checks
that the picture's pixels change (the latency goes to the timings; its 2 s target is
benchmarks/bench_browser.py's), then writes a wrong answer into an
exercise and checks that the feedback panel shows the failure. Screenshots and timings
go to ``tests/_artifacts/<test>/``.

Outside CI (``CI`` unset) a missing Chromium or playwright skips these tests with the
reason; in CI it fails them. No browser is ever downloaded.
"""

from __future__ import annotations

import json
import re
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "browser"))
import e2e_servers as servers
from e2e_lab import LabPage
from e2e_views import live_view, slider_changes_picture

from labkit.grading.notebook import exercise_grade_id
from labkit.lectures import NOTEBOOKS as LECTURE_NOTEBOOKS

pytestmark = [pytest.mark.browser, pytest.mark.slow]

NOTEBOOKS = servers.REPO / "notebooks"
SLIDER_LATENCY_S = 2.0


@pytest.fixture(scope="module")
def chromium_path() -> str:
    return servers.require_chromium()


@pytest.fixture(scope="module")
def student(chromium_path: str, tmp_path_factory: pytest.TempPathFactory
            ) -> tuple[Path, str]:
    """The student copies of notebooks/ and how they were made (after the browser check)."""
    return servers.student_copies(NOTEBOOKS, tmp_path_factory.mktemp("assign"))


@pytest.fixture(scope="module")
def lab(chromium_path: str, student: tuple[Path, str],
        tmp_path_factory: pytest.TempPathFactory):
    with servers.jupyter_lab(student[0], tmp_path_factory.mktemp("lab")) as server:
        yield server


@pytest.fixture(scope="module")
def browser(chromium_path: str):
    with servers.chromium(chromium_path, servers.ARTIFACTS) as context:
        yield context


def _artifacts(name: str) -> Path:
    folder = servers.ARTIFACTS / name
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def _wrong(source: str, body: str) -> str:
    r"""The solution cell with its stub replaced by a wrong `body` (indented to match).

    >>> _wrong("def f(x):\n    raise NotImplementedError('write this')\n", "return x + 1")
    'def f(x):\n    return x + 1\n'
    """
    stub = re.search(r"^([ \t]*)raise NotImplementedError.*$", source, re.MULTILINE)
    assert stub, f"no 'raise NotImplementedError' stub in the student's cell:\n{source}"
    indent = stub.group(1)
    lines = "\n".join(indent + line for line in body.strip("\n").splitlines())
    return source[: stub.start()] + lines + source[stub.end():]


def drive_notebook(lab: servers.Server, browser, name: str, *, slider: str, to: float,
                   exercise: str, wrong_body: str, artifacts: Path) -> dict:
    """The whole student session on notebook `name`; returns the timings measured."""
    timings: dict[str, float | str] = {}
    page = browser.new_page()
    try:
        nb = LabPage(page, lab, name)
        timings["open_s"] = nb.open()
        start = time.perf_counter()
        cells = nb.run_all()
        timings["run_all_s"] = time.perf_counter() - start
        assert any(c["type"] == "code" for c in cells)

        # The notebooks keep their views open to the end, as a student finds them.
        view = live_view(page, slider, timeout=10)
        figures = slider_changes_picture(view, slider, to, artifacts,
                                                 wait=SLIDER_LATENCY_S + 3)
        timings.update(figures)
        fraction = figures["pixels_changed"]
        readout = figures["readout"]
        # the latency is recorded with the timings; its target (≤ 2 s) is judged in
        # benchmarks/bench_browser.py, against a baseline of the same run: on a loaded
        # machine a test would fail for the load, not the code
        assert fraction > 0, (f"{name}: moving {slider!r} to {readout} changed no pixel "
                              f"within {SLIDER_LATENCY_S + 3:.0f} s")

        # A wrong answer: the check cell must say so.
        solution = nb.find_cell(exercise_grade_id(exercise))
        check = nb.find_cell(exercise_grade_id(exercise, "check"))
        panel = nb.cell_locator(check["index"]).locator(".labkit-feedback")
        assert "not-attempted" in (panel.first.get_attribute("class") or ""), (
            "before any answer the feedback should say 'not attempted'")
        nb.set_source(solution["index"], _wrong(solution["source"], wrong_body))
        start = time.perf_counter()
        ran = nb.run_cell(solution["index"])
        assert not ran["errors"], ran["errors"]
        nb.run_cell(check["index"])
        failed = nb.cell_locator(check["index"]).locator(".labkit-feedback.failed")
        failed.wait_for(state="visible", timeout=20_000)
        timings["wrong_answer_to_feedback_s"] = time.perf_counter() - start
        failed.scroll_into_view_if_needed()
        nb.cell_locator(check["index"]).screenshot(path=str(artifacts / "feedback.png"))
        text = failed.inner_text()
        assert "failed" in text and "expected" in text and "got" in text, text
        page.screenshot(path=str(artifacts / "page.png"), full_page=False)
        return timings
    except Exception:
        page.screenshot(path=str(artifacts / "failure.png"), full_page=False)
        raise
    finally:
        (artifacts / "timings.json").write_text(json.dumps(timings, indent=2))
        page.close()


def _need(name: str, student: tuple[Path, str]) -> None:
    """Fail, naming what is missing, unless the master and its student copy exist."""
    assert (NOTEBOOKS / name).exists(), f"notebooks/{name} is missing (labkit/lectures.py " \
        "lists it)"
    assert (student[0] / name).exists(), f"{student[1]} wrote no student copy of {name}"


def test_getting_started_in_jupyterlab(lab, browser, student, record_property):
    """00: the lit scene's rotation slider re-renders; a halved Lambert term fails."""
    name = f"{LECTURE_NOTEBOOKS['basics']}.ipynb"
    _need(name, student)
    timings = drive_notebook(
        lab, browser, name, slider="rotation (°)", to=0.8, exercise="basics.lambert",
        wrong_body="return 0.5 * np.sum(np.asarray(N, float) * np.asarray(L, float), axis=-1)",
        artifacts=_artifacts("00_lab"))
    timings["student_copies"] = student[1]
    record_property("timings", timings)
    print(json.dumps(timings))


def test_fractals_in_jupyterlab(lab, browser, student, record_property):
    """05: the first Mandelbrot view's Size slider re-renders; an escape count that is
    never a count (-1) fails every case (0 would be right for points that escape at once,
    a partial answer)."""
    name = f"{LECTURE_NOTEBOOKS['fractals']}.ipynb"
    _need(name, student)
    timings = drive_notebook(
        lab, browser, name, slider="Size", to=0.8, exercise="fractals.escape_count",
        wrong_body="return -1",
        artifacts=_artifacts("05_lab"))
    timings["student_copies"] = student[1]
    record_property("timings", timings)
    print(json.dumps(timings))
