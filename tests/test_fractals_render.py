"""Lecture 5 renders: the GLSL Mandelbrot against numpy, pixel probes, the gallery figures."""

from __future__ import annotations

import numpy as np
import pytest

from labkit import fractals

pytestmark = pytest.mark.render


@pytest.mark.parametrize(("width", "height", "view"), [
    (256, 256, dict()),
    (200, 120, dict(center=(-0.5, 0.0), size=1.0)),
    (128, 96, dict(center=(-2.0, -1.0), size=8.0)),
    (100, 100, dict(center=(-0.5, 0.5), size=0.5)),
])
def test_glsl_counts_agree_with_numpy(width, height, view):
    gpu = fractals.mandelbrot(width, height, method="glsl", **view)
    cpu = fractals.mandelbrot(width, height, **view)
    assert gpu.shape == cpu.shape == (height, width)
    assert gpu.dtype.kind == "i"
    assert (np.abs(gpu - cpu) <= 1).mean() >= 0.99
    assert (gpu == cpu).mean() >= 0.97


@pytest.mark.parametrize(("view", "agree"), [
    (dict(center=(-0.7453, 0.1127), size=0.01, max_iter=300), 0.95),
    (dict(center=(0.28, 0.008), size=0.02, max_iter=500), 0.97),
])
def test_glsl_counts_drift_near_the_boundary_of_deeper_views(view, agree):
    # Long orbits near the boundary amplify float32 rounding: a few per cent of such
    # pixels escape an iteration or more apart. That is the precision lesson, not a bug.
    gpu = fractals.mandelbrot(128, 128, method="glsl", **view)
    cpu = fractals.mandelbrot(128, 128, **view)
    within = (np.abs(gpu - cpu) <= 1).mean()
    assert agree <= within < 1.0


def test_glsl_counts_probe_known_pixels():
    counts = fractals.mandelbrot(5, 3, max_iter=50, method="glsl")
    # x = -2 … 1, y = -0.9, 0, 0.9: the real axis from -2 to 0.25 is in the set.
    assert counts[1].tolist() == [50, 50, 50, 50, 2]
    assert counts[0, 0] == 0
    assert np.array_equal(counts, counts[::-1])


def test_glsl_counts_above_255_survive_the_read_back():
    counts = fractals.mandelbrot(16, 16, center=(0.0, 0.0), size=0.1, max_iter=1000,
                                 method="glsl")
    assert np.all(counts == 1000)
    near = fractals.mandelbrot(32, 32, center=(0.2501, 0.0), size=1e-4, max_iter=3000,
                               method="glsl")
    cpu = fractals.mandelbrot(32, 32, center=(0.2501, 0.0), size=1e-4, max_iter=3000)
    assert near.max() > 255
    assert (np.abs(near - cpu) <= 1).mean() >= 0.9  # float32 drifts on long orbits


def test_glsl_window_is_reused_between_calls_and_sizes():
    from labkit.render.fractals import gpu as fractals_gpu

    fractals.mandelbrot(32, 24, method="glsl")
    plotter = fractals_gpu._scene.plotter
    fractals.mandelbrot(40, 40, method="glsl", size=1.0)
    fractals.mandelbrot(32, 24, method="glsl", max_iter=20)
    assert fractals_gpu._scene.plotter is plotter
    assert tuple(plotter.window_size) == (32, 24)


def test_glsl_rejects_what_the_read_back_cannot_carry():
    with pytest.raises(ValueError, match="max_iter must be <= 65535"):
        fractals.mandelbrot(8, 8, max_iter=70000, method="glsl")


def test_sliders_change_uniforms_without_a_new_shader_program():
    from labkit.render.fractals import MandelbrotScene

    with MandelbrotScene() as scene:
        first = scene.render()
        cache = scene.plotter.ren_win.GetShaderCache()
        program = cache.GetLastShaderBound()
        moved = scene.render(cx=-0.5, cy=0.0, size=3.0, max_iter=200, colouring="smooth")
        assert cache.GetLastShaderBound() is program
        assert not np.array_equal(first, moved)


def test_scene_shader_and_numpy_frames_agree():
    from labkit.render.fractals import MandelbrotScene

    with MandelbrotScene() as scene:
        view = dict(cx=-0.5, cy=0.0, size=3.0, max_iter=100)
        for colouring in fractals.COLOURINGS:
            gpu = scene.render(method="glsl", colouring=colouring, **view).astype(int)
            cpu = scene.render(method="numpy", colouring=colouring, **view).astype(int)
            close = (np.abs(gpu - cpu).max(axis=-1) <= 8).mean()
            assert close >= 0.98, (colouring, close)


def test_lecture_view_shows_the_set_in_the_upper_right():
    from labkit.render.fractals import MandelbrotScene

    with MandelbrotScene() as scene:
        image = scene.render()
    assert image.shape == (512, 512, 3)
    # Escaped points are mandelbrot2's (1, 1, 0.5): every corner of this view.
    for row, col in [(0, 0), (0, 511), (511, 0), (511, 511)]:
        assert image[row, col].tolist() == [255, 255, 128]
    # The view spans x in [-6, 2], y in [-5, 3]: c = -0.25 + 0j sits at column 368,
    # row (3 - 0)/8 · 511 ≈ 192 from the top, deep inside the cardioid.
    assert image[192, 368].tolist() != [255, 255, 128]


def test_precision_scene_blocks_on_the_left_only():
    from labkit.render.fractals import PrecisionScene

    with PrecisionScene() as scene:
        image = scene.render()
    panel = scene.panel
    assert image.shape == (panel, 2 * panel + scene.gap, 3)
    shader, cpu = image[:, :panel].astype(int), image[:, -panel:].astype(int)

    def distinct_columns(picture):
        return len({picture[:, i].tobytes() for i in range(picture.shape[1])})

    assert distinct_columns(shader) < 0.5 * panel
    assert distinct_columns(cpu) > 0.9 * panel


def test_gasket_scene_modes_and_sliders():
    from labkit.render.fractals import GasketScene

    with GasketScene() as scene:
        dots = scene.render(mode="chaos game", points=5000)
        more = scene.render(points=40000)
        none = scene.render(points=0)
        tri0 = scene.render(mode="subdivision", depth=0)
        tri3 = scene.render(depth=3)
    def ink(image):
        return float((image.astype(int).sum(axis=-1) < 700).mean())
    assert ink(none) == 0.0
    assert 0 < ink(dots) < ink(more)
    assert ink(tri3) < ink(tri0)
    # The centre of the triangle, (0, -1/3), is in the hole from depth 1 on.
    row, col = int(256 + (1 / 3) / 1.1 * 256), 256
    assert tri0[row, col].tolist() != [255, 255, 255]
    assert tri3[row, col].tolist() == [255, 255, 255]


# Float32 orbits near the boundary depend on how the driver compiles the shader (fused
# multiply-adds or not), so the GLSL-heavy figures are compared coarsely, and of the
# precision figure only its float64 (numpy) panel pixel by pixel.
@pytest.mark.parametrize(("filename", "shrink", "tolerance"), [
    ("fractal_mandelbrot_lecture.png", 2, 12),
    ("fractal_mandelbrot_zoom.png", 8, 24),
    ("fractal_precision.png", 2, 12),
    ("fractal_gasket.png", 2, 12),
])
def test_gallery_figures(filename, shrink, tolerance, image_regression):
    from PIL import Image

    from labkit.render.gallery import figures

    image = figures()[filename].make()
    assert image.dtype == np.uint8 and image.ndim == 3
    assert image.max() > image.min()
    if filename == "fractal_precision.png":
        image = np.ascontiguousarray(image[:, -image.shape[0]:])
    small = np.asarray(Image.fromarray(image).resize(
        (image.shape[1] // shrink, image.shape[0] // shrink), Image.Resampling.BOX))
    image_regression(f"fractals_{filename[:-4]}", small, tolerance=tolerance, fraction=0.97)


def test_julia_scene_agrees_with_numpy():
    from labkit.render.fractals import JuliaScene

    with JuliaScene() as scene:
        image = scene.render(c_re=-0.8, c_im=0.156, size=3.2, max_iter=100, colouring="grey")
        scene.quad.set_view(center=(0.0, 0.0), size=3.2, max_iter=100, mode="counts",
                            julia_c=(-0.8, 0.156))
        from labkit.render.plotter import grab

        rgb = grab(scene.plotter)[::-1].astype(np.int64)
    gpu = rgb[..., 0] + 256 * rgb[..., 1]
    cpu = fractals.julia(384, 384, (-0.8, 0.156), size=3.2, max_iter=100)
    assert (np.abs(gpu - cpu) <= 1).mean() >= 0.99
    grey = np.round(255 * cpu / 100).astype(int)
    assert (np.abs(image[::-1, :, 0].astype(int) - grey) <= 3).mean() >= 0.98


def test_mandelbrot_as_coded_draws_only_the_top_right_quarter() -> None:
    from labkit.render.fractals import MandelbrotScene

    with MandelbrotScene() as scene:
        full = scene.render()
        coded = scene.render(as_coded=True)
        reference = scene.cpu_render()
        again = scene.render(as_coded=False)
    height, width = full.shape[:2]
    quarter = np.s_[:height // 2, width // 2:]
    np.testing.assert_array_equal(coded[quarter], full[quarter])
    outside = np.ones((height, width), bool)
    outside[quarter] = False
    assert (coded[outside] == 255).all(), "the rest keeps the white clear colour"
    assert (np.abs(coded.astype(int) - reference).max(-1) <= 2).mean() > 0.999
    np.testing.assert_array_equal(again, full)
