"""Lecture 4 on the GPU: fragment passes agree with numpy, exact float read-back, ping-pong,
VTK's Sobel, accumulation scenes and gallery figures."""

from __future__ import annotations

import numpy as np
import pytest
import skimage.data

from labkit import imaging
from labkit.render.imaging import gpu

pytestmark = pytest.mark.render


@pytest.fixture(scope="module")
def camera():
    return skimage.data.camera()[::4, ::4] / 255.0            # 128², shipped sample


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


def test_pingpong_scene_slider():
    from labkit.render.imaging import PingPongScene

    with PingPongScene() as scene:
        few, many = scene.render(iterations=2), scene.render(iterations=60)
        assert np.array_equal(scene.result(), imaging.neighbour_average(scene.image, 60))
    assert few.shape == many.shape and (few > 0).mean() < (many > 0).mean()


def test_vtk_sobel_is_numpy_sobel_over_8(camera):
    assert np.allclose(8 * gpu.vtk_sobel(camera), imaging.sobel(camera))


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


def test_the_sobel_exercises_preview_is_the_exact_frames_texels():
    from labkit.grading import get_exercise

    glsl = get_exercise("imaging.sobel_glsl").glsl
    with glsl.scene_type(glsl.solution, size=(96, 96)) as scene:
        scene.preview_scale, scene.preview_over_s, scene._exact_s = 2, 0.0, 1.0
        for image in ("terrain", "squares"):
            exact = scene.render(image=image, gain=2.0)
            assert np.array_equal(scene.preview(), exact[::-1][1::2, 1::2][::-1]), image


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


def test_gallery_figures_are_registered():
    from labkit.render.gallery import figures

    names = {n for n in figures() if n.startswith("imaging_")}
    assert names == {"imaging_enhance.png", "imaging_sobel.png", "imaging_pseudocolor.png",
                     "imaging_ssaa.png", "imaging_dof.png", "imaging_motion_blur.png"}


def test_enhance_figure(image_regression):
    from labkit.render.gallery import figures

    image_regression("imaging_enhance", figures()["imaging_enhance.png"].make())
