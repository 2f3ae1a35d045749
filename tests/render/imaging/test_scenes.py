"""labkit.render.imaging.scenes: the operator, ping-pong and accumulation scenes."""

from __future__ import annotations

import numpy as np
import pytest

from labkit import imaging

pytestmark = pytest.mark.render


def _grey(frame):
    return frame[..., 0].astype(float) / 255.0


def test_pingpong_scene_slider():
    from labkit.render.imaging import PingPongScene

    with PingPongScene() as scene:
        few, many = scene.render(iterations=2), scene.render(iterations=60)
        assert np.array_equal(scene.result(), imaging.neighbour_average(scene.image, 60))
    assert few.shape == many.shape and (few > 0).mean() < (many > 0).mean()


def test_operator_scene_switches_operators_without_rebuilding(camera):
    from labkit.render.imaging import ImageOperatorScene

    with ImageOperatorScene(camera) as scene:
        original = scene.render(operator="original")
        plotter = scene.plotter
        enhanced = scene.render(operator="enhance", gain=5.0)
        assert scene.plotter is plotter
    assert np.abs(_grey(original) - camera).max() <= 1 / 255
    assert np.abs(_grey(enhanced) - imaging.enhance(camera, gain=5.0)).max() <= 2 / 255


@pytest.mark.parametrize("every", [2, 3])
def test_operator_previews_are_the_exact_frames_texels(camera, every):
    """A preview at 1/k draws every k-th texel of the exact frame, each computed as the
    exact frame computes it: a sub-grid of it, bit for bit, for every operator."""
    from labkit.render.imaging import ImageOperatorScene

    image = camera[:126, :120]  # 126 × 120: a multiple of 2 and of 3
    with ImageOperatorScene(image) as scene:
        scene.preview_scale, scene.preview_over_s, scene._exact_s = every, 0.0, 1.0
        for operator in ("original", "enhance", "sobel", "pseudo-colour"):
            exact = scene.render(operator=operator, gain=3.0, spacing=2)
            preview = scene.preview()
            assert preview.shape == (126 // every, 120 // every, 3)
            sub = exact[::-1][every // 2::every, every // 2::every][::-1]
            assert np.array_equal(preview, sub), operator
            assert np.array_equal(scene.render(), exact), "the camera is back after it"


@pytest.mark.slow
def test_accumulation_effects(image_regression):
    from labkit.render.imaging import AccumulationScene

    with AccumulationScene() as scene:
        one = scene.render(samples=1).astype(float)
        aa = scene.render(samples=8).astype(float)
        # jitter softens edges: more distinct grey levels, same overall picture
        assert len(np.unique(aa[..., 0])) > len(np.unique(one[..., 0]))
        assert np.abs(aa - one).mean() < 6
        blur = scene.render(effect="motion blur", samples=8, shutter=0.5)
        dof = scene.render(effect="depth of field", samples=8, aperture=0.3, focus=9.0)
    # the near floor (bottom rows) is out of focus: depth of field lowers its contrast
    assert dof[-60:].astype(float).std() < one[-60:].std()
    assert not np.array_equal(blur, one.astype(np.uint8))
    image_regression("imaging_dof", dof)
