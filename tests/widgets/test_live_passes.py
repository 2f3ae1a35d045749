"""labkit.widgets.live with passes: a resting view refines, a newer event ends a refinement."""

from __future__ import annotations

import io
import time

import numpy as np

from labkit.widgets import LiveView


def test_a_live_view_refines_while_resting_and_a_new_event_ends_the_refinement(layers) -> None:
    scene = layers()
    view = LiveView(scene, threaded=True)
    try:
        assert view.frame()[0, 0, 0] == 4  # frame() waits for the final pass
        view.set(level=10)
        deadline = time.monotonic() + 5
        while view.image.value and view._shown < 1 and time.monotonic() < deadline:
            time.sleep(0.005)
        started = scene.started
        view.set(level=20)  # arrives while level 10 refines
        assert view.frame()[0, 0, 0] == 24
        assert scene.started <= started + 1, "the stale refinement was not dropped"
        assert view.first_pass_s <= view.last_render_s
    finally:
        view.close()


def _grey(png: bytes) -> int:
    from PIL import Image

    return int(np.asarray(Image.open(io.BytesIO(png)))[0, 0, 0])


def test_during_a_drag_only_first_passes_are_drawn_then_the_resting_view_refines(layers) -> None:
    scene = layers()
    view = LiveView(scene, threaded=True, format="png")
    view.rest_s = 0.5  # far above the 20 ms between events, even on a busy machine
    shown: list[tuple[float, int]] = []
    view.image.observe(lambda change: shown.append((time.perf_counter(), _grey(change["new"]))),
                       "value")
    try:
        for level in range(10, 100, 10):
            view.set(level=level)
            time.sleep(0.02)
        released = time.perf_counter()
        deadline = time.monotonic() + 10
        while not (view._refined and view._shown == view._wanted) \
                and time.monotonic() < deadline:
            time.sleep(0.01)
        during = [grey for when, grey in shown if when < released]
        assert during and all(grey % 10 == 0 for grey in during), during  # first passes only
        after = [(when - released, grey) for when, grey in shown if when >= released]
        assert after[-1][1] == 94, after  # the last value's exact frame, once resting
        refined = [when for when, grey in after if grey % 10]
        assert refined and min(refined) >= 0.4, after  # no refinement before the rest
    finally:
        view.close()


def test_an_unthreaded_view_shows_the_final_frame_of_each_change(layers) -> None:
    view = LiveView(layers(), threaded=False)
    try:
        view.set(level=7)
        assert view.frame()[0, 0, 0] == 11 and view.renders == 2
    finally:
        view.close()
