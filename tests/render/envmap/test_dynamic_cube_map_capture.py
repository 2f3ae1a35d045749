"""labkit.render.envmap.dynamic_cube_map's capture: in the scene's own window, leaving
the mirror and viewport as they were, a face a step for a live view."""

from __future__ import annotations

import numpy as np
import pytest

from labkit.render.envmap import DynamicCubeMap

pytestmark = pytest.mark.render


def test_the_cube_captured_in_the_scenes_window_is_a_window_of_its_own():
    with DynamicCubeMap(size=(160, 128), map_size=64, orbit=40) as scene:
        scene.render()
        in_window = scene.faces
        assert in_window.shape == (6, 64, 64, 3)
        positions = scene.ball_positions(40)
        scene.size = (32, 32)  # smaller than a face: captured in a window of its own
        own = np.stack(list(scene._capture_faces(64, "room", positions)))
        assert scene._captures  # that window was made
        assert np.array_equal(own, in_window)


def test_a_capture_leaves_the_mirror_and_the_viewport_as_they_were():
    with DynamicCubeMap(size=(128, 128), map_size=64) as scene:
        first = scene.render()
        assert scene.mirror.actor.GetVisibility()
        assert scene.plotter.renderer.GetViewport() == (0.0, 0.0, 1.0, 1.0)
        scene.render(orbit=200)
        assert not np.array_equal(scene.render(), first)
        assert np.array_equal(scene.render(orbit=100), first)  # the default orbit again


def test_a_live_view_captures_a_face_a_step_and_may_stop_between_them():
    with DynamicCubeMap(size=(128, 128), map_size=64) as scene:
        scene.render()
        steps = list(scene.passes(orbit=150))
        assert steps[0].shape[0] < 128 and steps[1:7] == [None] * 6
        assert np.array_equal(steps[-1], scene.render())
        with DynamicCubeMap(size=(128, 128), map_size=64, orbit=150) as fresh:
            fresh.render()
            assert np.array_equal(scene.faces, fresh.faces)
        passes = scene.passes(orbit=250)
        next(passes), next(passes), next(passes)  # the preview and two faces
        passes.close()  # a newer event: the mirror and the whole window are back
        assert scene.mirror.actor.GetVisibility()
        assert scene.plotter.renderer.GetViewport() == (0.0, 0.0, 1.0, 1.0)
        with DynamicCubeMap(size=(128, 128), map_size=64, orbit=250) as fresh:
            assert np.array_equal(scene.render(), fresh.render())
