"""The live view: frames, controls, coalescing, errors, memory, its still frame."""

from __future__ import annotations

import base64
import io
import threading
import time

import numpy as np
import pytest
from PIL import Image

import labkit
from labkit.render.basics import LitScene
from labkit.render.controls import TOGGLE, Button, Dropdown, Slider, Toggle
from labkit.render.scene import Scene
from labkit.widgets import LiveView

pytestmark = pytest.mark.render


class Counting(Scene):
    """A quad whose grey level is the slider's value; counts its renders."""

    size = (64, 64)
    lighting = None

    def controls(self):
        return [Slider("level", 0, 255, 0, step=1, description="level"),
                Toggle("red", False, description="red"),
                Dropdown("shape", ("square", "none"), "square"),
                Button("Toggle red", "red", TOGGLE), Button("Black", "level", 0)]

    def build(self, plotter):
        import pyvista as pv

        self.updates = 0
        self.actor = plotter.add_mesh(pv.Plane(i_size=4, j_size=4), color="white",
                                      lighting=False)
        plotter.camera_position = [(0, 0, 5), (0, 0, 0), (0, 1, 0)]

    def update(self, *, level, red, shape, **_):
        self.updates += 1
        grey = level / 255
        self.actor.prop.color = (grey, 0, 0) if red else (grey, grey, grey)
        self.actor.visibility = shape == "square"


def test_frame_follows_the_controls() -> None:
    view = LiveView(Counting(), threaded=False)
    try:
        assert tuple(view.frame()[32, 32]) == (0, 0, 0)
        view.set(level=200)
        assert tuple(view.frame()[32, 32]) == (200, 200, 200)
        view.controls["red"].value = True  # as a click in the browser would
        assert tuple(view.frame()[32, 32]) == (200, 0, 0)
        assert view.image.value[:2] == b"\xff\xd8"  # JPEG
    finally:
        view.close()


def test_buttons_set_or_toggle_their_parameter() -> None:
    view = LiveView(Counting(), threaded=False)
    try:
        view.set(level=100)
        toggle, black = (w for w in view.widget.children[-2].children)
        toggle.click()
        assert view.scene.params["red"] is True and view.controls["red"].value is True
        toggle.click()
        assert view.scene.params["red"] is False
        black.click()
        assert view.scene.params["level"] == 0
        assert tuple(view.frame()[32, 32]) == (0, 0, 0)
    finally:
        view.close()


def test_rapid_changes_coalesce_into_few_renders() -> None:
    scene = Counting()
    view = LiveView(scene, threaded=True)
    try:
        for level in range(1, 201):
            view.set(level=level)
        frame = view.frame()
        assert tuple(frame[32, 32]) == (200, 200, 200)  # the newest value wins
        assert view.renders < 100, f"{view.renders} renders for 200 changes: a backlog"
    finally:
        view.close()


def test_worker_renders_without_being_asked_for_a_frame() -> None:
    view = LiveView(Counting(), threaded=True)
    try:
        before = view.image.value
        view.set(level=255)
        deadline = time.monotonic() + 5
        while view.image.value == before and time.monotonic() < deadline:
            time.sleep(0.01)
        assert view.image.value != before
    finally:
        view.close()


class Broken(Counting):
    def update(self, *, level, **params):
        if level > 100:
            raise labkit.ShaderError("the fragment shader failed to compile: boom")
        super().update(level=level, **params)


def test_a_failing_render_is_shown_and_raised_not_swallowed() -> None:
    view = LiveView(Broken(), threaded=False)
    try:
        view.set(level=150)
        assert "ShaderError" in view.status.value and "boom" in view.status.value
        with pytest.raises(labkit.ShaderError, match="boom"):
            view.frame()
        view.set(level=50)
        assert view.status.value == ""
        assert tuple(view.frame()[32, 32]) == (50, 50, 50)
    finally:
        view.close()


def test_unknown_parameters_are_named() -> None:
    with pytest.raises(TypeError, match="Counting has no parameter levle; its parameters are "
                                        "level, red, shape"):
        Counting(levle=3)


def test_close_closes_the_plotter() -> None:
    scene = Counting()
    view = LiveView(scene)
    view.close()
    assert scene.plotter is None


def test_orbit_turns_the_camera() -> None:
    view = LiveView(LitScene(), threaded=False)
    try:
        before = view.frame()
        view.orbit(40, 0)
        assert np.abs(view.frame().astype(int) - before).max() > 50
    finally:
        view.close()


def _rss_mb() -> float:
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    raise RuntimeError("no VmRSS")


@pytest.mark.slow
def test_two_hundred_updates_and_reopening_do_not_leak() -> None:
    view = LiveView(LitScene(), threaded=False)
    for i in range(20):  # warm up caches, JPEG encoder, shader compilation
        view.set(rotation=i)
    start = _rss_mb()
    for i in range(200):
        view.set(rotation=i % 360, light_angle=(3 * i) % 360 - 180)
    view.close()
    for _ in range(5):  # views opened and closed again
        other = LiveView(LitScene(), threaded=False)
        other.set(rotation=10)
        other.close()
    grown = _rss_mb() - start
    assert grown < 50, f"memory grew by {grown:.0f} MB over 200 updates"
    assert threading.active_count() < 10


class Aimed(Counting):
    """Its 'level' and 'tilt' are angles a drag turns; a button nudges 'level' by 5."""

    orbit_params = ("level", "tilt")

    def controls(self):
        return [*super().controls(), Slider("tilt", -80, 80, 0, step=1),
                Button("+5", "level", lambda v: v + 5)]


def test_a_button_can_nudge_a_slider_which_moves_with_it() -> None:
    view = LiveView(Aimed(level=100), threaded=False)
    try:
        nudge = view.widget.children[-2].children[-1]
        nudge.click()
        assert view.controls["level"].value == 105 == view.scene.params["level"]
        assert tuple(view.frame()[32, 32]) == (105, 105, 105)
    finally:
        view.close()


def test_a_drag_moves_the_sliders_of_a_scene_that_aims_its_camera_by_them() -> None:
    view = LiveView(Aimed(level=100), threaded=False)
    try:
        view.orbit(-20, 6)  # half a degree a pixel
        assert view.controls["level"].value == 110 and view.controls["tilt"].value == 3
        view.orbit(-10_000, -10_000)  # clipped to the sliders' ranges
        assert view.controls["level"].value == 255 and view.controls["tilt"].value == -80
    finally:
        view.close()


def test_a_drag_in_small_moves_turns_integer_sliders_as_far_as_at_once() -> None:
    # A browser sends a drag as many moves of a few pixels; each half-degree left over
    # is kept for the next move rather than dropped (7 px moves once turned 3°, not 3.5°,
    # and 1 px moves to the left not at all).
    view = LiveView(Aimed(level=100), threaded=False)
    try:
        for _ in range(16):
            view.orbit(-7, 3)
        assert view.controls["level"].value == 156 and view.controls["tilt"].value == 24
        for _ in range(40):
            view.orbit(1, -1)
        assert view.controls["level"].value == 136 and view.controls["tilt"].value == 4
        assert view.scene.params["level"] == 136 and view.scene.params["tilt"] == 4
    finally:
        view.close()


class Slow(Counting):
    """Every frame takes 60 ms, as a heavy scene on a slow machine would."""

    def update(self, **params):
        time.sleep(0.06)
        super().update(**params)


def test_events_during_slow_frames_are_merged_into_the_next() -> None:
    # How long the events take to be taken is a row of benchmarks/bench_live.py.
    view = LiveView(Slow(), threaded=True)
    try:
        for level in range(1, 41):  # a 200 ms drag, 40 events
            view.set(level=level)
            time.sleep(0.005)
        assert tuple(view.frame()[32, 32]) == (40, 40, 40)
        assert view.renders <= 8, f"{view.renders} renders of 60 ms for a 200 ms drag"
    finally:
        view.close()


class Gated(Counting):
    """Each frame after the first waits until the test opens the gate."""

    def __init__(self, **params):
        super().__init__(**params)
        self.gate = threading.Event()
        self.drawing = threading.Event()

    def update(self, **params):
        if getattr(self, "updates", 0):
            self.drawing.set()
            self.gate.wait(30)
        super().update(**params)


def test_events_are_taken_while_a_frame_is_drawn() -> None:
    # A control's event only records the newest value: with a frame being drawn (held
    # in the scene's update), 39 more events are all taken, and the next frame shows
    # the last of them. A bound on the join keeps a regression from hanging the run.
    scene = Gated()
    view = LiveView(scene, threaded=True)
    try:
        view.set(level=1)
        assert scene.drawing.wait(30), "the worker never started the frame"
        sender = threading.Thread(target=lambda: [view.set(level=v) for v in range(2, 41)])
        sender.start()
        sender.join(30)
        taken = not sender.is_alive()
        scene.gate.set()
        sender.join()
        assert taken, "set() waited for the frame being drawn"
        assert tuple(view.frame()[32, 32]) == (40, 40, 40)
    finally:
        scene.gate.set()
        view.close()


def test_a_live_view_carries_its_frame_as_a_still_beside_the_widget() -> None:
    view = LiveView(LitScene(), threaded=False)
    try:
        bundle = view._repr_mimebundle_()
        data = bundle[0] if isinstance(bundle, tuple) else bundle
        assert "application/vnd.jupyter.widget-view+json" in data
        jpeg = io.BytesIO(base64.b64decode(data["image/jpeg"]))
        still = np.asarray(Image.open(jpeg).convert("RGB"))
        assert still.shape == view.frame().shape
        # JPEG at quality 85: close to the frame, not equal
        assert np.abs(still.astype(int) - view.frame()).mean() < 3
        assert not data["text/plain"].startswith("VBox")
    finally:
        view.close()
