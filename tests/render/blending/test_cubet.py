"""labkit.render.blending.cubet: the lecture's cube, its controls, its pixels against numpy."""

from __future__ import annotations

import numpy as np
import pytest

from labkit.render.controls import Button, Play

pytestmark = pytest.mark.render


@pytest.fixture(scope="module")
def cubet():
    from labkit.render.blending import CubetScene

    with CubetScene(size=(256, 256)) as scene:
        yield scene


def test_cubet_controls_are_the_lectures(cubet) -> None:
    buttons = {c.description: (c.name, c.value) for c in cubet.controls()
               if isinstance(c, Button)}
    assert list(buttons) == ["Rotate X", "Rotate Y", "Rotate Z", "Toggle Rotation",
                             "Toggle Hidden Surface Removal"]
    assert buttons["Rotate Y"] == ("axis", "y")
    assert any(isinstance(c, Play) for c in cubet.controls())
    assert cubet.background == (0.5, 0.5, 0.5)


def test_cubet_depth_on_matches_the_draw_order_pipeline(pixels_close, cubet,
                                                        image_regression) -> None:
    image = cubet.render(depth_test=True, rotating=False, theta_x=45, theta_y=45, theta_z=45)
    assert pixels_close(image, cubet.cpu_render(mode="depth test")) > 0.99
    # The order-dependence artefact: far from the correct (sorted) picture.
    assert 1 - pixels_close(image, cubet.cpu_render(mode="sorted"), tol=8) > 0.1
    image_regression("blend_cubet_depth_on", image)


def test_cubet_depth_off_blends_every_face_in_draw_order(pixels_close, cubet) -> None:
    image = cubet.render(depth_test=False, rotating=False)
    assert pixels_close(image, cubet.cpu_render(mode="no depth test")) > 0.99
    cubet.set(depth_test=True)


def test_cubet_rotates_two_degrees_a_frame(pixels_close, cubet) -> None:
    start = cubet.theta()
    cubet.render(rotating=True, axis="y", frame=cubet.params["frame"] + 5)
    assert cubet.theta()[1] == pytest.approx(start[1] + 10)
    assert cubet.theta()[0] == start[0]
    image = cubet.render(rotating=False)
    assert pixels_close(image, cubet.cpu_render(mode="depth test")) > 0.99


def test_cubet_as_the_page_shows_it_turns_the_orange_overlap_pale_yellow(pixels_close,
                                                                         cubet) -> None:
    frame = cubet.render(rotating=False, view="frame buffer")
    page = cubet.render(view="as the page shows it")
    try:
        # red then yellow over grey: frame buffer (0.875, 0.625, 0.125), canvas α 0.625
        orange = np.abs(frame.astype(int) - (223, 159, 32)).max(-1) <= 2
        assert orange.mean() > 0.05
        assert (np.abs(page[orange].astype(int) - (255, 255, 128)).max(-1) <= 1).all()
        alpha = cubet.canvas_alpha()
        clear = alpha == 1.0
        # (a few pixels on the cube's outline are covered in one rasteriser, not the other)
        assert clear.mean() > 0.3 and (page[clear] == 128).all(-1).mean() > 0.99, (
            "the opaque clear colour shows as it is")
        assert pixels_close(page, cubet.cpu_render(mode="depth test")) > 0.99
        assert set(np.round(np.unique(alpha), 4)) <= {1.0, 0.75, 0.625, 0.5625, 0.5312,
                                                       0.5156, 0.5078}
    finally:
        cubet.set(view="frame buffer")


@pytest.mark.parametrize("alpha", [0.2, 0.8, 1.0])
def test_cubet_alpha_slider_sets_every_face(pixels_close, cubet, alpha: float) -> None:
    try:
        for depth_test, mode in ((True, "depth test"), (False, "no depth test")):
            image = cubet.render(rotating=False, alpha=alpha, depth_test=depth_test)
            assert pixels_close(image, cubet.cpu_render(mode=mode)) > 0.99, (alpha, mode)
    finally:
        cubet.set(alpha=0.5, depth_test=True)


def test_cubet_buttons_in_a_live_view(pixels_close) -> None:
    from labkit.render.blending import CubetScene
    from labkit.widgets import LiveView

    view = LiveView(CubetScene(size=(128, 128)), threaded=False, orbit=False)
    try:
        buttons = {b.description: b for b in view.widget.children[-2].children}
        start = view.scene.theta()
        buttons["Rotate Z"].click()
        view.set(frame=3)                      # three frames of play: 6° about z
        assert view.scene.theta()[2] == pytest.approx(start[2] + 6)
        buttons["Toggle Rotation"].click()     # stop
        view.set(frame=10)
        assert view.scene.theta()[2] == pytest.approx(start[2] + 6)
        with_depth = view.frame()
        buttons["Toggle Hidden Surface Removal"].click()
        assert view.scene.params["depth_test"] is False
        without = view.frame()
        assert pixels_close(with_depth, without, tol=8) < 0.95   # the picture changes
        assert pixels_close(without, view.scene.cpu_render(mode="no depth test")) > 0.98
    finally:
        view.close()
