"""labkit.render.envmap.dynamic_cube_map in passes: the moved balls first, the capture last."""

from __future__ import annotations

import numpy as np
import pytest

from labkit.render.envmap import DynamicCubeMap


@pytest.mark.render
def test_dynamic_cube_map_shows_the_moved_balls_first_then_the_exact_frame(run_passes) -> None:
    from labkit.render.envmap import DynamicCubeMap

    with DynamicCubeMap(map_size=64) as scene:
        scene.preview_scale = 2  # a half-size preview, however long the frame took
        before = scene.render()
        frames, _ = run_passes(scene, orbit=160)
        assert len(frames) == 2 and frames[0].shape == (256, 256, 3)  # a half-size preview
        assert np.abs(frames[0].astype(int) - before[::2, ::2]).max() > 50, "the balls moved"
        assert np.array_equal(frames[-1], scene.render())
        assert not np.array_equal(frames[0], frames[-1][::2, ::2]), "the reflection caught up"


@pytest.mark.render
def test_turning_the_dynamic_map_on_shows_the_static_map_first_then_the_capture() -> None:
    with DynamicCubeMap(map_size=64, dynamic=False) as scene:
        scene.render()
        scene.preview_scale = 2
        static_preview = scene.preview()
        steps = scene.passes(dynamic=True)
        first = next(steps)
        assert scene._captured_for is None, "no capture before the first frame"
        assert np.array_equal(first, static_preview)
        last = list(steps)[-1]
        assert scene._captured_for is not None
        assert np.array_equal(last, scene.render())
        assert not np.array_equal(last[::2, ::2], first)
