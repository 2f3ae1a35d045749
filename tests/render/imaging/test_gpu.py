"""labkit.render.imaging.gpu: fragment passes agree with numpy, exact float read-back,
GPGPU addition, ping-pong, VTK's Sobel."""

from __future__ import annotations

import numpy as np
import pytest

from labkit import imaging
from labkit.render.imaging import gpu

pytestmark = pytest.mark.render


def _grey(frame):
    return frame[..., 0].astype(float) / 255.0


def test_glsl_enhancer_matches_numpy_within_2_of_255(camera):
    frame = gpu.glsl_operator(camera, "enhance", gain=10.0)
    assert frame.shape == (*camera.shape, 3)
    assert np.abs(_grey(frame) - imaging.enhance(camera)).max() <= 2 / 255


@pytest.mark.parametrize("weights", ["standard", "lecture"])
def test_glsl_sobel_matches_numpy_within_2_of_255(camera, weights):
    centre = imaging.SOBEL_WEIGHTS[weights]
    frame = gpu.glsl_operator(camera, "sobel", gain=0.25, centre=centre)
    want = np.clip(0.25 * imaging.sobel(camera, weights=weights), 0, 1)
    assert np.abs(_grey(frame) - want).max() <= 2 / 255


def test_glsl_pseudo_colour_matches_numpy_on_the_sinc_hat():
    hat = imaging.sinc_hat(64)
    frame = gpu.glsl_operator(hat, "pseudo-colour")
    assert np.abs(frame / 255.0 - imaging.pseudo_color(hat)).max() <= 1 / 255


def test_each_fragment_is_one_texel_on_a_non_square_window():
    img = np.zeros((24, 40))
    img[5, 7] = 1.0                                        # a single texel, off centre
    frame = gpu.glsl_operator(img, "original")
    assert frame.shape == (24, 40, 3)
    assert np.argwhere(frame[..., 0] > 0).tolist() == [[5, 7]]


@pytest.mark.parametrize("packed", [False, True])
def test_gpgpu_matrix_addition_is_exact(packed):
    rng = np.random.default_rng(11)
    A = (rng.standard_normal((512, 512)) * 1e3).astype(np.float32)
    B = (rng.standard_normal((512, 512)) * 1e-3).astype(np.float32)
    S = gpu.gpgpu_add(A, B, packed=packed)
    assert S.dtype == np.float32 and np.array_equal(S, A + B)


def test_window_frame_buffer_is_only_8_bit():
    # the same sum read from the window, not the float buffer, is quantised to 1/255
    A = np.full((8, 8), 0.1234, np.float32)
    with gpu.TexturePass(8, 8, "imaging_add.frag", {"matA": A, "matB": A}) as p:
        frame = p.run()
    assert frame[0, 0, 0] == round(0.2468 * 255)
    assert abs(frame[0, 0, 0] / 255 - 0.2468) > 1e-4


def test_gpgpu_errors():
    with pytest.raises(ValueError, match="multiple of 4"):
        gpu.gpgpu_add(np.zeros((4, 6)), np.zeros((4, 6)), packed=True)
    with pytest.raises(ValueError, match="B must have shape"):
        gpu.gpgpu_add(np.zeros((4, 4)), np.zeros((4, 5)))


def test_pingpong_matches_numpy_bit_for_bit():
    rng = np.random.default_rng(5)
    start = (rng.random((48, 64)) > 0.9).astype(float)
    with gpu.PingPong(start) as pp:
        pp.run(0)
        assert np.array_equal(pp.result(), start.astype(np.float32))
        for n in (1, 7):
            pp.run(n)
            assert np.array_equal(pp.result(), imaging.neighbour_average(start, n))
        assert np.abs(_grey(pp.frame()) - pp.result()).max() <= 1 / 255


def test_vtk_sobel_is_numpy_sobel_over_8(camera):
    assert np.allclose(8 * gpu.vtk_sobel(camera), imaging.sobel(camera))
