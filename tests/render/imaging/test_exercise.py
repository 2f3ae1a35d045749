"""labkit.render.imaging.exercise: the Sobel exercise's scene previews exact texels."""

from __future__ import annotations

import numpy as np
import pytest

pytestmark = pytest.mark.render


def test_the_sobel_exercises_preview_is_the_exact_frames_texels():
    from labkit.grading import get_exercise

    glsl = get_exercise("imaging.sobel_glsl").glsl
    with glsl.scene_type(glsl.solution, size=(96, 96)) as scene:
        scene.preview_scale, scene.preview_over_s, scene._exact_s = 2, 0.0, 1.0
        for image in ("terrain", "squares"):
            exact = scene.render(image=image, gain=2.0)
            assert np.array_equal(scene.preview(), exact[::-1][1::2, 1::2][::-1]), image
