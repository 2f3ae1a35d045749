"""labkit.render.imaging.scenes in passes: ping-pong goes on, accumulation ends exact."""

from __future__ import annotations

import numpy as np
import pytest

from labkit.render.imaging import AccumulationScene, PingPongScene


@pytest.mark.render
def test_pingpong_goes_on_from_its_texture_and_ends_exact(run_passes) -> None:
    with PingPongScene() as scene:
        scene.render(iterations=20)
        run_passes(scene, iterations=45)  # goes on from 20
        on = scene.result()
        assert scene.pingpong.iterations == 45
        frames, _ = run_passes(scene, iterations=12)  # starts over
        down = frames[-1]
        assert np.array_equal(scene.render(iterations=45), scene.render(iterations=45))
        assert np.array_equal(scene.result(), on), "run(20) + 25 passes ≠ run(45)"
        assert np.array_equal(down, scene.render(iterations=12))
        frames, _ = run_passes(scene, iterations=0)
        assert np.array_equal(frames[-1], scene.render(iterations=0))


@pytest.mark.render
@pytest.mark.parametrize("effect", ["antialias", "depth of field", "motion blur"])
def test_accumulation_passes_end_on_the_exact_frame(run_passes, effect) -> None:
    with AccumulationScene(effect=effect, samples=6) as scene:
        scene.preview_scale = 2  # a half-size preview, however long a render took
        frames, steps = run_passes(scene)
        assert len(steps) == 7, "one step a render, then the mean"
        assert np.array_equal(frames[-1], scene.render())
        assert np.array_equal(frames[0], scene.frames()[0]), "the first pass: one render"
        frames, steps = run_passes(scene, samples=5)
        assert len(steps) == 7, "the preview, one step a render, then the mean"
        assert frames[0].shape == (150, 200, 3), "the preview: half the resolution"
        assert np.array_equal(frames[-1], scene.render())
        assert np.array_equal(frames[1], scene.frames()[0])
