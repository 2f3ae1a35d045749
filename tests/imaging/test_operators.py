"""labkit.imaging.operators: enhance, Sobel, pseudo-colour, 4-neighbour mean, by their formulas."""

from __future__ import annotations

import numpy as np
import pytest
import skimage.data
import skimage.filters

from labkit import imaging

RNG = np.random.default_rng(4)


def _random(shape):
    return RNG.random(shape)


def test_enhance_matches_the_formula_pixel_by_pixel():
    img = _random((7, 9))
    out = imaging.enhance(img, clip=False)
    f = np.pad(img, 1, mode="edge")
    for r in range(7):
        for c in range(9):
            want = 10 * abs(f[r + 1, c + 2] - f[r + 1, c]) + 10 * abs(f[r + 2, c + 1] - f[r, c + 1])
            assert out[r, c] == pytest.approx(want)


@pytest.mark.parametrize("d", [1, 2, 3])
def test_enhance_spacing_d(d):
    img = np.zeros((1, 12))
    img[0, 6:] = 0.01
    out = imaging.enhance(img, d=d, clip=False)
    assert np.count_nonzero(out) == 2 * d
    assert out.max() == pytest.approx(0.1)


def test_enhance_clips_like_a_frame_buffer_and_keeps_alpha_opaque():
    img = np.zeros((4, 4, 4))
    img[:, 2:, :3] = 1.0
    out = imaging.enhance(img)
    assert out.max() == 1.0 and np.all(out[..., 3] == 1.0)


def test_sobel_correlates_with_scikit_image():
    img = skimage.data.camera() / 255.0
    ours = imaging.sobel(img)
    theirs = skimage.filters.sobel(img)
    assert np.corrcoef(ours.ravel(), theirs.ravel())[0, 1] >= 0.999
    # the standard kernel is scikit-image's up to its normalisation 1/(4√2)
    assert np.allclose(ours / (4 * np.sqrt(2)), theirs, atol=1e-12)


def test_lecture_sobel_also_correlates_but_weights_the_centre_3():
    img = skimage.data.camera()[::2, ::2] / 255.0
    lecture = imaging.sobel(img, weights="lecture")
    assert np.corrcoef(lecture.ravel(), skimage.filters.sobel(img).ravel())[0, 1] > 0.99
    step = np.array([[0.0, 0.0, 1.0, 1.0]] * 3)
    assert imaging.sobel(step, weights="lecture")[1, 1] == pytest.approx(5.0)


@pytest.mark.parametrize("angle", [0, 30, 45, 90, 135])
def test_sobel_of_a_linear_ramp_is_eight_times_the_slope(angle):
    yy, xx = np.mgrid[0:9, 0:9]
    t = np.radians(angle)
    ramp = 0.01 * (np.cos(t) * xx + np.sin(t) * yy)
    # away from the border, gx = 8·0.01·cos t and gy = 8·0.01·sin t
    assert np.allclose(imaging.sobel(ramp)[1:-1, 1:-1], 0.08)


def test_sobel_bad_weights():
    with pytest.raises(ValueError, match="weights must be one of"):
        imaging.sobel(np.zeros((3, 3)), weights="scharr")


@pytest.mark.parametrize("channels", [1, 3])
def test_sobel_works_per_channel(channels):
    img = _random((6, 6, channels))
    out = imaging.sobel(img)
    assert out.shape == img.shape
    assert np.allclose(out[..., 0], imaging.sobel(img[..., 0]))


@pytest.mark.parametrize("value, rgb", [(0.0, (0, 0, 1)), (0.25, (0.25, 0.5, 0.75)),
                                        (0.5, (0.5, 1.0, 0.5)), (0.75, (0.75, 0.5, 0.25)),
                                        (1.0, (1.0, 0.0, 0.0))])
def test_pseudo_color_values(value, rgb):
    assert np.allclose(imaging.pseudo_color(np.full((1, 1), value))[0, 0], rgb)


def test_pseudo_color_rejects_two_channels():
    with pytest.raises(ValueError, match="luminance or"):
        imaging.pseudo_color(np.zeros((2, 2, 2)))


def test_neighbour_average_conserves_a_constant_and_spreads_a_spike():
    assert np.all(imaging.neighbour_average(np.full((5, 5), 0.3), 4) == np.float32(0.3))
    spike = np.zeros((5, 5))
    spike[2, 2] = 1.0
    once = imaging.neighbour_average(spike, 1)
    assert once[2, 2] == 0 and once[1, 2] == once[2, 1] == 0.25
    assert imaging.neighbour_average(spike, 0).dtype == np.float32
