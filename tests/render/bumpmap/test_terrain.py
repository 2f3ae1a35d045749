"""labkit.render.bumpmap.terrain: bumpMap2 matches numpy at the lecture's eye, and each
texel keeps its grey as the eye moves."""

from __future__ import annotations

import numpy as np
import pytest

pytestmark = pytest.mark.render


def _agreement(image: np.ndarray, expected: np.ndarray, tolerance: int = 8) -> float:
    off = np.abs(image.astype(int) - expected.astype(int)).max(axis=-1)
    return float((off <= tolerance).mean())


def test_bumpmap2_terrain_matches_numpy_at_the_lectures_eye_and_keeps_texels_as_it_moves(
        ) -> None:
    from labkit.render.bumpmap import TerrainBumpScene

    with TerrainBumpScene() as scene:
        lecture = scene.render(theta=60.0)
        assert _agreement(lecture, scene.cpu_render(), 8) > 0.995
        assert {c.description for c in scene.controls()} >= {"θ +5°", "θ −5°", "φ +5°",
                                                              "φ −5°"}
        theta, phi = scene.params["eye_theta"], scene.params["eye_phi"]
        moved = scene.render(eye_theta=theta + 30.0, eye_phi=phi + 25.0)
        assert np.abs(moved.astype(int) - lecture).max(-1).mean() > 10   # another view
        # diffuse light ignores the eye: the focal point's pixel keeps its texel's grey
        nearby = {scene.texel_grey(0.5 + ds, 0.5 + dt) for ds in (-0.002, 0.002)
                  for dt in (-0.002, 0.002)}
        assert min(abs(int(moved[256, 256, 0]) - g) for g in nearby) <= 2
        scene.set(eye_theta=theta, eye_phi=phi)
