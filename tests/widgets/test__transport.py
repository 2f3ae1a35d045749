"""The live view's transport in the kernel: forwarded slider moves, the fallback picture.

The front end's half (forwarding moves, pacing them by the frames that come back) runs
in a real browser in ``tests/widgets/test__transport_drag.py``; here the kernel's half is driven
with the messages that front end sends.
"""

from __future__ import annotations

import time

import ipywidgets as w
import numpy as np
import pytest

from labkit.render.controls import Play, Slider
from labkit.render.scene import Scene
from labkit.widgets import LiveView
from labkit.widgets._transport import live_image_class

pytestmark = pytest.mark.render



def test_the_live_picture_is_the_anywidget() -> None:
    # anywidget is a dependency of labkit: without it the view falls back to
    # ipywidgets.Image, and the tests below would test the fallback.
    assert live_image_class() is not None


class Grey(Scene):
    """A quad whose grey level is the slider's value; counts its renders."""

    size = (32, 32)
    lighting = None

    def controls(self):
        return [Slider("level", 0, 255, 0, step=1), Slider("gain", 0.5, 2.0, 1.0),
                Slider("scale", 0.1, 10.0, 1.0, log=True), Play("frame", 0, 9, 0)]

    def build(self, plotter):
        import pyvista as pv

        self.actor = plotter.add_mesh(pv.Plane(i_size=4, j_size=4), color="white",
                                      lighting=False)
        plotter.camera_position = [(0, 0, 5), (0, 0, 0), (0, 1, 0)]

    def update(self, *, level, **_):
        self.actor.prop.color = (level / 255,) * 3


def _move(view: LiveView, name: str, value) -> None:
    """What the front end sends for a slider move."""
    view._message(view.image, {"control": name, "value": value}, [])


def test_the_picture_forwards_the_sliders_and_play() -> None:
    view = LiveView(Grey(), threaded=False)
    try:
        assert view.fast and type(view.image).__name__ == "LiveImage"
        assert view.image.controls == {name: view.controls[name].model_id
                                       for name in ("level", "gain", "scale", "frame")}
        assert view.image.value[:2] == b"\xff\xd8"
        bundle = view._repr_mimebundle_()
        assert "image/jpeg" in bundle  # the still, for pages with no kernel
    finally:
        view.close()


def test_a_forwarded_move_renders_and_the_sliders_own_message_does_not_again() -> None:
    view = LiveView(Grey(), threaded=False)
    try:
        _move(view, "level", 200)
        assert view.renders == 2 and view.moves_forwarded == 1
        assert tuple(view.frame()[16, 16]) == (200, 200, 200)
        assert view.controls["level"].value == 0  # the browser's slider says so later
        view.controls["level"].value = 200  # ... and here it does: nothing to draw
        assert view.renders == 2
        _move(view, "level", 200)  # nor for a repeated move
        assert view.renders == 2
    finally:
        view.close()


def test_every_move_is_answered_by_a_frame_or_a_message() -> None:
    view = LiveView(Grey(), threaded=False)
    answers = []
    view.image.send = lambda content, buffers=None: answers.append(content)
    try:
        _move(view, "level", 10)
        assert view.image.moves == 1 and answers == []  # the frame answers it
        _move(view, "level", 10)  # no change, no frame: a message answers it
        _move(view, "level", "x")  # nor a move the kernel cannot read
        _move(view, "nope", 3)
        assert answers == [{"moves": 2}, {"moves": 3}, {"moves": 4}]
        _move(view, "level", 11)
        assert view.image.moves == 5 and view.renders == 3
    finally:
        view.close()


@pytest.mark.parametrize(("name", "sent", "held"), [
    ("level", 300, 255), ("level", -4.6, 0), ("level", 17.6, 18), ("gain", 1, 1.0),
    ("gain", 9.0, 2.0), ("scale", 50.0, 10.0), ("frame", 3.0, 3),
])
def test_a_forwarded_move_is_held_as_its_widget_would(name, sent, held) -> None:
    view = LiveView(Grey(), threaded=False)
    try:
        _move(view, name, sent)
        value = view.scene.params[name]
        assert value == pytest.approx(held) and type(value) is type(held)
    finally:
        view.close()


@pytest.mark.parametrize("content", [
    None, "level", [1, 2], {}, {"control": "nope", "value": 3}, {"control": "level"},
    {"control": "level", "value": "12"}, {"control": "level", "value": True},
    {"control": "level", "value": float("nan")}, {"drawn": 3},
])
def test_other_messages_change_nothing(content) -> None:
    view = LiveView(Grey(), threaded=False)
    view.image.send = lambda content, buffers=None: None
    try:
        view._message(view.image, content, [])
        assert view.renders == 1 and view.moves_forwarded == 0
        assert view.scene.params["level"] == 0
    finally:
        view.close()


def test_a_burst_of_moves_ends_on_the_last_one_without_a_frame_each() -> None:
    view = LiveView(Grey())
    try:
        for level in range(1, 121):
            _move(view, "level", level)
        deadline = time.monotonic() + 30
        while view.scene.params["level"] != 120 or view._shown < view._wanted:
            assert time.monotonic() < deadline, "the view never caught up"
            time.sleep(0.02)
        assert tuple(view.frame()[16, 16]) == (120, 120, 120)
        assert view.moves_forwarded == 120 and view.frames_sent < 120
    finally:
        view.close()


def test_the_ipywidgets_transport_is_a_plain_image() -> None:
    view = LiveView(Grey(), threaded=False, transport="ipywidgets")
    try:
        assert isinstance(view.image, w.Image) and not view.fast
        assert "labkit-live-image" in view.image._dom_classes
        view.set(level=90)
        assert np.all(view.frame()[16, 16] == 90)
    finally:
        view.close()


def test_an_unknown_transport_is_named() -> None:
    with pytest.raises(ValueError, match="transport"):
        LiveView(Grey(), transport="websocket")
