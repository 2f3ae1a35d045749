"""Orbit drags on a live view's picture, in Chromium, checked by pixels and values.

A notebook holds two live views of labkit's getting-started scene (``LitScene``, its
subclasses here noting the drags they are given and the values they draw): ``camera``,
where a drag on the picture turns the camera (:meth:`labkit.render.Scene.orbit`), and
``table``, a ``TurnTable`` whose ``orbit_params`` make a horizontal drag turn its
rotation slider (as the environment-mapping scenes' θ/φ and azimuth sliders). The mouse
is pressed on a picture and moved in real mouse events (ipyevents hears them on the
picture's element), and the test checks what must hold however busy the machine is:

- the camera view's picture changed, it is the kernel's frame within JPEG's error, the
  moves the kernel heard add up to the drag, and the kernel's frame is that of a fresh
  scene given the same moves (not the drag at once: each move turns the camera about
  its view-up as VTK's trackball does, so how a drag is cut into moves matters);
- the turntable's slider followed, half a degree a pixel, in the kernel and in the page,
  the values drawn during the drag only went the drag's way (a stale value sent back
  would turn it back), and the picture is the kernel's frame at the final value.

Both transports in JupyterLab, the fast one in Notebook 7 (with a slider drag there
too), and two browser tabs showing one view of one kernel. Screenshots and figures go
to ``tests/_artifacts/orbit_*/``.
"""

from __future__ import annotations

import json
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "browser"))
import e2e_servers as servers
from e2e_lab import LabPage
from e2e_views import (
    JPEG_MEAN_ERROR,
    browser_picture,
    drag_picture,
    drag_slider,
    live_view,
    wait_picture,
)

pytestmark = [pytest.mark.browser, pytest.mark.slow]

START = 30  # the rotation slider's value at first
DRAG_PX = 120  # the length of a drag on a picture
CHECK_CELL = 4  # the notebook's cell the checks run in
EXACT_ERROR = 0.5  # mean error of two kernel frames that should be the same pixels

_SETUP = '''\
from labkit.render.basics import LitScene
from labkit.widgets import LiveView

drawn = []  # the turntable's rotation at each frame it draws
orbits = {"camera": [], "table": []}  # the drags (dx, dy) each scene was asked to make


class Camera(LitScene):
    """The getting-started scene; a drag on the picture turns its camera."""

    def orbit(self, dx, dy):
        orbits["camera"].append((dx, dy))
        return super().orbit(dx, dy)


class TurnTable(LitScene):
    """The getting-started scene, whose rotation slider a drag on the picture turns."""

    orbit_params = ("rotation", None)

    def orbit(self, dx, dy):
        orbits["table"].append((dx, dy))
        return super().orbit(dx, dy)

    def update(self, **params):
        drawn.append(params["rotation"])
        super().update(**params)
'''


def _notebook(path: Path, transport: str) -> Path:
    import nbformat

    nb = nbformat.v4.new_notebook()
    nb.metadata.kernelspec = {"name": "python3", "display_name": "Python 3",
                              "language": "python"}
    nb.cells = [
        nbformat.v4.new_code_cell(_SETUP),
        nbformat.v4.new_code_cell(f"camera = LiveView(Camera(), transport={transport!r})\n"
                                  "camera"),
        nbformat.v4.new_code_cell(f"table = LiveView(TurnTable(), transport={transport!r})\n"
                                  "table"),
        nbformat.v4.new_code_cell("pass  # a second tab shows the turntable here"),
        nbformat.v4.new_code_cell("pass  # replaced by the checks"),
    ]
    nbformat.write(nb, path)
    return path


def _kernel_state(notebook: LabPage, folder: Path, *, camera_rotation: int = START,
                  table_rotation: int | None = None) -> dict:
    """The kernel's side, read in the notebook's own kernel: both views' frames (each
    brought up to date), their sliders and scenes, the drags and values the scenes were
    given, and frames drawn in fresh scenes: one at `camera_rotation` given
    the same drags as the camera view's scene (``camera_fresh``) and one at
    `table_rotation` (``table_fresh``)."""
    path = folder / "kernel_state.npz"
    lines = [
        "import numpy as np",
        "_fresh = {}",
        f"with LitScene(rotation={camera_rotation}) as _scene:",
        "    for _move in orbits['camera']:",
        "        _scene.orbit(*_move)",
        "    _fresh['camera_fresh'] = _scene.render()",
    ]
    if table_rotation is not None:
        lines += ["with LitScene() as _scene:",
                  f"    _fresh['table_fresh'] = _scene.render(rotation={table_rotation})"]
    lines += [
        f"np.savez({str(path)!r}, camera=camera.frame(), table=table.frame(),",
        "         camera_slider=camera.controls['rotation'].value,",
        "         camera_scene=camera.scene.params['rotation'],",
        "         table_slider=table.controls['rotation'].value,",
        "         table_scene=table.scene.params['rotation'],",
        "         drawn=np.array(drawn), camera_orbits=np.array(orbits['camera']),",
        "         table_orbits=np.array(orbits['table']), **_fresh)",
    ]
    notebook.run_code(CHECK_CELL, "\n".join(lines))
    with np.load(path) as data:
        return {name: data[name] for name in data.files}


def _save_frames(artifacts: Path, state: dict) -> None:
    """The kernel's frames as PNGs beside the screenshots."""
    from PIL import Image

    for name, value in state.items():
        if value.ndim == 3:
            Image.fromarray(value).save(artifacts / f"kernel_{name}.png")


def _mean_error(a: np.ndarray, b: np.ndarray) -> float:
    assert a.shape == b.shape, (a.shape, b.shape)
    return float(np.abs(a.astype(float) - b).mean())


def _picture(view) -> tuple:
    """The view's ``<img>`` and its pixels once it has loaded."""
    image = view.locator("img.labkit-live-image").first
    deadline = time.monotonic() + 30
    while (pixels := browser_picture(image)) is None:
        assert time.monotonic() < deadline, "the live picture never loaded"
        time.sleep(0.1)
    return image, pixels


def _readout(view) -> str:
    return view.locator(".widget-slider .widget-readout").first.inner_text()


def _check_camera_orbit(camera, before: np.ndarray, state: dict, figures: dict) -> None:
    """The camera view after a drag of DRAG_PX to the right on its picture."""
    image = camera.locator("img.labkit-live-image").first
    _, error = wait_picture(image, state["camera"])
    figures.update(camera_error=error, camera_from_before=_mean_error(before, state["camera"]),
                   camera_from_fresh=_mean_error(state["camera"], state["camera_fresh"]))
    moves = state["camera_orbits"].reshape(-1, 2)
    figures.update(camera_moves=len(moves), camera_drag=moves.sum(axis=0).tolist())
    assert figures["camera_drag"] == [DRAG_PX, 0], (
        f"the kernel heard {len(moves)} mouse moves adding up to {figures['camera_drag']}, "
        f"not the drag of ({DRAG_PX}, 0) px made on the picture")
    assert int(state["camera_slider"]) == START == int(state["camera_scene"]), (
        "a camera orbit moved the rotation slider", state["camera_slider"])
    assert figures["camera_from_fresh"] <= EXACT_ERROR, (
        f"the kernel's frame after a {DRAG_PX} px drag is {figures['camera_from_fresh']:.2f} "
        "from a fresh scene given the same mouse moves")
    assert figures["camera_from_before"] > 4 * JPEG_MEAN_ERROR + 1, (
        f"the drag hardly turned the camera ({figures['camera_from_before']:.2f})")
    assert error <= JPEG_MEAN_ERROR, (
        f"the page shows a picture {error:.2f} from the kernel's frame after the drag "
        f"(JPEG's error is ≤ {JPEG_MEAN_ERROR})")
    assert _readout(camera) == str(START)


def _check_turntable(tables: list, expected: int, state: dict, figures: dict,
                     since: int | None) -> None:
    """The turntable's views (one per tab) after its slider should have come to
    `expected`; `since`: the number of frames it had drawn before a drag on the
    picture, whose values are checked to go one way (None: no such drag)."""
    figures.update(table_slider=int(state["table_slider"]), expected=expected,
                   table_from_fresh=_mean_error(state["table"], state["table_fresh"]))
    assert int(state["table_slider"]) == int(state["table_scene"]) == expected, (
        f"the slider holds {state['table_slider']} and the scene {state['table_scene']}; "
        f"they should hold {expected}")
    if since is not None:
        drawn = figures["drawn"] = [int(v) for v in state["drawn"][since:]]
        steps = np.diff(drawn)
        assert drawn and (np.all(steps >= 0) or np.all(steps <= 0)), (
            f"the values drawn during the drag went back and forth: {drawn}")
    assert figures["table_from_fresh"] <= EXACT_ERROR, figures["table_from_fresh"]
    for tab, table in enumerate(tables):
        image = table.locator("img.labkit-live-image").first
        _, error = wait_picture(image, state["table"])
        figures[f"table_error_{tab}"] = error
        assert error <= JPEG_MEAN_ERROR, (
            f"tab {tab} shows a picture {error:.2f} from the kernel's frame at rotation "
            f"{expected} (JPEG's error is ≤ {JPEG_MEAN_ERROR})")
        deadline = time.monotonic() + 10
        while _readout(table) != str(expected) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert _readout(table) == str(expected), (
            f"tab {tab}'s slider reads {_readout(table)}, the kernel's holds {expected}")


@pytest.fixture(scope="module")
def browser():
    """One Chromium for the module's tests (each opens its own pages)."""
    with servers.chromium(servers.require_chromium(), servers.ARTIFACTS / "orbit") as context:
        yield context


@pytest.fixture(scope="module")
def lab(tmp_path_factory, browser):
    """One JupyterLab for the module's tests, serving a folder of their notebooks."""
    root = tmp_path_factory.mktemp("orbit-lab")
    with servers.jupyter_lab(root, root / "server-home") as server:
        yield server


@contextmanager
def _opened(server, browser, transport: str, name: str):
    """A fresh orbit notebook `name` served by `server`, opened in a new page of
    `browser` and run; yields ``(LabPage, artifacts folder)``. A failure leaves a
    screenshot of every page; the kernel is shut down and the pages closed at the end."""
    artifacts = servers.ARTIFACTS / name
    artifacts.mkdir(parents=True, exist_ok=True)
    app = _notebook(server.extra["root"] / f"{name}.ipynb", transport)
    pages_before = set(browser.pages)
    page = browser.new_page()
    try:
        notebook = LabPage(page, server, app.name)
        notebook.open()
        notebook.run_all()
        yield notebook, artifacts
    except Exception:
        for index, open_page in enumerate(p for p in browser.pages if p not in pages_before):
            open_page.screenshot(path=str(artifacts / f"failure_{index}.png"))
        raise
    finally:
        try:
            page.evaluate("() => window.jupyterapp.shell.currentWidget.sessionContext"
                          ".shutdown()")
        except Exception:  # the server's end shuts it down anyway
            pass
        for open_page in browser.pages:
            if open_page not in pages_before:
                open_page.close()


def _orbit_both(notebook: LabPage, folder: Path, artifacts: Path, transport: str) -> dict:
    """Drag on both pictures and check both views (the figures are returned)."""
    page = notebook.page
    # the picture is the fast transport's widget, or ipywidgets' Image
    fast_pictures = page.locator(".labkit-live-picture img.labkit-live-image").count()
    assert fast_pictures == (2 if transport == "fast" else 0), fast_pictures
    camera = live_view(page, "rotation (°)", nth=0)
    table = live_view(page, "rotation (°)", nth=1)
    camera_image, before = _picture(camera)
    table_image, _ = _picture(table)
    since = len(_kernel_state(notebook, folder)["drawn"])
    drag_picture(camera_image, DRAG_PX, 0)
    drag_picture(table_image, -DRAG_PX, 0)  # to the left: the rotation grows
    expected = START + DRAG_PX // 2
    state = _kernel_state(notebook, folder, table_rotation=expected)
    figures: dict = {}
    _save_frames(artifacts, state)
    try:
        _check_camera_orbit(camera, before, state, figures)
        _check_turntable([table], expected, state, figures, since)
    finally:
        camera.screenshot(path=str(artifacts / "camera_after.png"))
        table.screenshot(path=str(artifacts / "table_after.png"))
        (artifacts / "orbit.json").write_text(json.dumps(figures, indent=2, default=float))
    return figures


@pytest.mark.parametrize("transport", ["fast", "ipywidgets"])
def test_orbit_drag_on_the_picture_in_jupyterlab(transport, lab, browser, tmp_path):
    with _opened(lab, browser, transport, f"orbit_{transport}") as (
            notebook, artifacts):
        _orbit_both(notebook, tmp_path, artifacts, transport)


def _drag_slider_and_check(notebook: LabPage, folder: Path, camera, to_fraction: float,
                           artifacts: Path) -> dict:
    """Drag the camera view's rotation slider (after its orbit): the kernel's slider
    and scene take the page's value and the page shows the kernel's frame, which is a
    fresh scene's at that rotation given the same drags."""
    image, before = _picture(camera)
    _, readout, _ = drag_slider(camera, "rotation (°)", to_fraction)
    value = int(readout)
    state = _kernel_state(notebook, folder, camera_rotation=value)
    _, error = wait_picture(image, state["camera"])
    figures = {"slider_value": value, "slider_error": error,
               "slider_from_before": _mean_error(before, state["camera"]),
               "slider_from_fresh": _mean_error(state["camera"], state["camera_fresh"])}
    camera.screenshot(path=str(artifacts / "camera_after_slider.png"))
    (artifacts / "slider.json").write_text(json.dumps(figures, indent=2))
    assert value != START
    assert int(state["camera_slider"]) == value == int(state["camera_scene"]), (
        f"the page's slider reads {value}, the kernel's holds {state['camera_slider']} "
        f"and its scene {state['camera_scene']}")
    assert figures["slider_from_fresh"] <= EXACT_ERROR, figures
    # (the cube looks the same every 90°: the drag ends about 45° off)
    assert figures["slider_from_before"] > 4 * error + 1, (
        "the frames before and after the slider's move are too alike to tell apart", figures)
    assert error <= JPEG_MEAN_ERROR, (
        f"after the slider's move the page shows a picture {error:.2f} from the kernel's "
        f"frame (JPEG's error is ≤ {JPEG_MEAN_ERROR})")
    return figures


def test_live_view_in_notebook_7_follows_a_slider_and_an_orbit(browser, tmp_path):
    root = tmp_path / "root"
    root.mkdir()
    with servers.jupyter_notebook(root, tmp_path / "server-home") as server, \
            _opened(server, browser, "fast", "orbit_notebook7") as (notebook, artifacts):
        page = notebook.page
        assert page.evaluate("() => window.jupyterapp.name") == "Jupyter Notebook"
        _orbit_both(notebook, tmp_path, artifacts, "fast")
        _drag_slider_and_check(notebook, tmp_path, live_view(page, "rotation (°)", nth=0),
                               0.45, artifacts)


def test_two_tabs_on_one_kernel_show_one_view(lab, browser, tmp_path):
    """The turntable shown in a second tab of the same notebook (same kernel): a drag
    on the picture in either tab, and a slider moved in the second, move the kernel's
    view once, and both tabs show its frame and value."""
    with _opened(lab, browser, "fast", "orbit_two_tabs") as (
            notebook, artifacts):
        other = LabPage(browser.new_page(), notebook.server, notebook.path)
        other.open()
        assert other.page.evaluate(
            "() => window.jupyterapp.shell.currentWidget.sessionContext.session.kernel.id"
        ) == notebook.page.evaluate(
            "() => window.jupyterapp.shell.currentWidget.sessionContext.session.kernel.id")
        other.run_code(3, "table")
        first = live_view(notebook.page, "rotation (°)", nth=1)
        second = other.cell_locator(3).locator(".labkit-live-view").first
        second.wait_for(state="visible", timeout=60_000)
        figures: dict = {}
        try:
            # a drag on the picture in the first tab
            since = len(_kernel_state(notebook, tmp_path)["drawn"])
            notebook.page.bring_to_front()  # a tab in the background draws no slider
            drag_picture(_picture(first)[0], -DRAG_PX, 0)
            expected = START + DRAG_PX // 2
            state = _kernel_state(notebook, tmp_path, table_rotation=expected)
            _check_turntable([first, second], expected, state, figures, since)
            # the slider moved in the second tab
            other.page.bring_to_front()
            _, readout, _ = drag_slider(second, "rotation (°)", 0.6)
            moved = int(readout)
            assert moved != expected
            state = _kernel_state(notebook, tmp_path, table_rotation=moved)
            _check_turntable([first, second], moved, state, figures, None)
            # a drag on the picture in the second tab (ipyevents heard it there too)
            since = len(state["drawn"])
            drag_picture(_picture(second)[0], DRAG_PX, 0)
            expected = max(moved - DRAG_PX // 2, 0)
            state = _kernel_state(notebook, tmp_path, table_rotation=expected)
            _check_turntable([first, second], expected, state, figures, since)
        finally:
            for tab, page in enumerate((notebook.page, other.page)):
                page.screenshot(path=str(artifacts / f"tab_{tab}.png"))
            (artifacts / "tabs.json").write_text(json.dumps(figures, indent=2))
