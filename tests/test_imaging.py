"""labkit.imaging: the lecture's image operators, filtering by shifts, packing, accumulation."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
import skimage.data
import skimage.filters

from labkit import imaging

RNG = np.random.default_rng(4)


def _random(shape):
    return RNG.random(shape)


# -- input checks ---------------------------------------------------------------------
@pytest.mark.parametrize("func", [imaging.enhance, imaging.sobel, imaging.pseudo_color])
@pytest.mark.parametrize("shape", [(5,), (2, 2, 2, 2), ()])
def test_operators_reject_arrays_that_are_not_images(func, shape):
    with pytest.raises(ValueError, match="img must be 2-D or 3-D"):
        func(np.zeros(shape))


@pytest.mark.parametrize("func", [imaging.enhance, imaging.sobel, imaging.pseudo_color])
@pytest.mark.parametrize("bad", [[[0, 256]], [[-1, 3]]])
def test_integer_images_outside_8_bit_are_rejected(func, bad):
    with pytest.raises(ValueError, match=r"integer image.*\[0, 255\]"):
        func(np.array(bad, dtype=np.int64))


def test_uint16_images_use_their_own_range():
    img = np.array([[0, 65535]], dtype=np.uint16)
    assert imaging.as_image("img", img).tolist() == [[0.0, 1.0]]
    with pytest.raises(ValueError, match="must be 2-D or 3-D"):
        imaging.as_image("img", np.zeros(3, np.uint16))


def test_uint8_and_float_images_agree():
    img8 = (RNG.random((9, 11)) * 255).astype(np.uint8)
    assert np.allclose(imaging.sobel(img8), imaging.sobel(img8 / 255.0))


@pytest.mark.parametrize("bad", [np.array([[np.nan, 0.0]]), np.array([["a", "b"]])])
def test_non_finite_or_non_numeric_images_are_rejected(bad):
    with pytest.raises((ValueError, TypeError)):
        imaging.enhance(bad)


def test_too_many_channels_is_an_error():
    with pytest.raises(ValueError, match="1 to 4 channels"):
        imaging.sobel(np.zeros((4, 4, 5)))


@pytest.mark.parametrize("shape", [(2, 2), (3, 4), (4, 1)])
def test_kernel_must_be_odd_sized(shape):
    with pytest.raises(ValueError, match="kernel must have odd height and width"):
        imaging.convolve(np.zeros((5, 5)), np.ones(shape))
    with pytest.raises(ValueError, match="kernel must have odd"):
        imaging.convolve_by_shifts(np.zeros((5, 5)), np.ones(shape))


def test_kernel_must_be_2d():
    with pytest.raises(ValueError, match="kernel must be 2-D"):
        imaging.convolve(np.zeros((5, 5)), np.ones((3, 3, 3)))


# -- enhancer ---------------------------------------------------------------------------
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


# -- Sobel ------------------------------------------------------------------------------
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


# -- pseudo-colour, sinc hat, terrain -----------------------------------------------------
@pytest.mark.parametrize("value, rgb", [(0.0, (0, 0, 1)), (0.25, (0.25, 0.5, 0.75)),
                                        (0.5, (0.5, 1.0, 0.5)), (0.75, (0.75, 0.5, 0.25)),
                                        (1.0, (1.0, 0.0, 0.0))])
def test_pseudo_color_values(value, rgb):
    assert np.allclose(imaging.pseudo_color(np.full((1, 1), value))[0, 0], rgb)


def test_pseudo_color_rejects_two_channels():
    with pytest.raises(ValueError, match="luminance or"):
        imaging.pseudo_color(np.zeros((2, 2, 2)))


def test_sinc_hat_matches_the_lecture_formula():
    hat = imaging.sinc_hat(256)
    i, j = 37, 201
    x, y = np.pi * (8 * i / 256 - 4), np.pi * (8 * j / 256 - 4)
    r = np.hypot(x, y)
    assert hat[i, j] == pytest.approx((1 + np.sin(r) / r) / 2)
    assert hat[128, 128] == 1.0 and 0 <= hat.min() and hat.max() <= 1


def test_terrain_is_deterministic_and_has_land_and_sea():
    a, b = imaging.synthetic_terrain(128), imaging.synthetic_terrain(128)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, imaging.synthetic_terrain(128, seed=8))
    assert 0.2 < np.mean(a > 0.22) < 0.8          # both land and water


# -- filtering by shifted copies -----------------------------------------------------------
@pytest.mark.parametrize("kshape", [(1, 1), (3, 3), (1, 5), (5, 3), (7, 7)])
@pytest.mark.parametrize("ishape", [(8, 9), (6, 5, 3)])
def test_shifts_equal_direct_convolution(kshape, ishape):
    img, kernel = _random(ishape), RNG.standard_normal(kshape)
    assert np.allclose(imaging.convolve_by_shifts(img, kernel), imaging.convolve(img, kernel))


def test_convolution_matches_scipy_correlate():
    from scipy import ndimage

    img, kernel = _random((10, 12)), RNG.standard_normal((3, 5))
    assert np.allclose(imaging.convolve(img, kernel),
                       ndimage.correlate(img, kernel, mode="nearest"))


def test_shift_repeats_edges():
    img = np.arange(6.0).reshape(2, 3)
    assert imaging.shift(img, 0, 1).tolist() == [[3, 4, 5], [3, 4, 5]]
    assert imaging.shift(img, 5, 0)[:, 0].tolist() == [2, 5]


# -- ping-pong reference --------------------------------------------------------------------
def test_neighbour_average_conserves_a_constant_and_spreads_a_spike():
    assert np.all(imaging.neighbour_average(np.full((5, 5), 0.3), 4) == np.float32(0.3))
    spike = np.zeros((5, 5))
    spike[2, 2] = 1.0
    once = imaging.neighbour_average(spike, 1)
    assert once[2, 2] == 0 and once[1, 2] == once[2, 1] == 0.25
    assert imaging.neighbour_average(spike, 0).dtype == np.float32


# -- accumulation ---------------------------------------------------------------------------
def test_accumulate_in_float_avoids_8_bit_wraparound():
    frames = [np.full((2, 2), 200, np.uint8)] * 4
    assert np.allclose(imaging.accumulate(frames), 200 / 255)


def test_accumulate_weights_and_arrays():
    stack = np.stack([np.zeros((2, 3)), np.ones((2, 3))])
    assert np.allclose(imaging.accumulate(stack, weights=[1, 3]), 0.75)


@pytest.mark.parametrize("frames, weights, match", [
    ([], None, "non-empty"),
    ([np.zeros((2, 2)), np.zeros((2, 3))], None, "one shape"),
    ([np.zeros((2, 2))], [1, 2], "one entry per frame"),
    ([np.zeros((2, 2))] * 2, [-1, 2], "non-negative"),
])
def test_accumulate_errors(frames, weights, match):
    with pytest.raises(ValueError, match=match):
        imaging.accumulate(frames, weights)


@pytest.mark.parametrize("n", [1, 2, 5, 9, 16, 32])
def test_jitter_offsets_are_stratified_in_the_pixel(n):
    o = imaging.jitter_offsets(n)
    assert o.shape == (n, 2) and np.all(o >= -0.5) and np.all(o < 0.5)
    if n > 1:
        side = int(np.ceil(np.sqrt(n)))
        cells = {tuple(c) for c in np.floor((o + 0.5) * side).astype(int)}
        assert len(cells) == n                     # one sample a cell


# -- RGBA packing and 8-bit storage ------------------------------------------------------------
@pytest.mark.parametrize("shape", [(1, 4), (3, 8), (5, 16)])
def test_pack_then_unpack_is_identity(shape):
    values = RNG.standard_normal(shape)
    packed = imaging.pack_rgba(values)
    assert packed.shape == (shape[0], shape[1] // 4, 4)
    assert np.array_equal(imaging.unpack_rgba(packed), values)
    assert packed[0, 0, 1] == values[0, 1]


@pytest.mark.parametrize("shape", [(2, 3), (1, 5), (4,)])
def test_pack_rejects_widths_that_are_not_multiples_of_4(shape):
    with pytest.raises(ValueError, match="values must"):
        imaging.pack_rgba(np.zeros(shape))


def test_unorm8_round_trip_error_is_at_most_half_a_step():
    values = np.linspace(-3.0, 5.0, 10001)
    back = imaging.from_unorm8(imaging.to_unorm8(values, -3.0, 5.0), -3.0, 5.0)
    assert np.abs(back - values).max() <= 8.0 / 510 + 1e-12
    with pytest.raises(ValueError, match="high must be greater"):
        imaging.to_unorm8(values, 1.0, 1.0)


def test_import_needs_no_vtk():
    code = ("import sys, labkit.imaging; bad = [m for m in ('vtk', 'pyvista', 'ipywidgets') "
            "if any(k == m or k.startswith(m + '.') for k in sys.modules)]; print(bad)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]"
