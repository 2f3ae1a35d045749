"""labkit.render.fractals.scenes: the Mandelbrot, Julia, precision and gasket scenes."""

from __future__ import annotations

import numpy as np
import pytest

from labkit import fractals

pytestmark = pytest.mark.render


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
        cpu = scene.cpu_render()
        again = scene.render(as_coded=False)
    height, width = full.shape[:2]
    quarter = np.s_[:height // 2, width // 2:]
    np.testing.assert_array_equal(coded[quarter], full[quarter])
    outside = np.ones((height, width), bool)
    outside[quarter] = False
    assert (coded[outside] == 255).all(), "the rest keeps the white clear colour"
    assert (np.abs(coded.astype(int) - cpu).max(-1) <= 2).mean() > 0.999
    np.testing.assert_array_equal(again, full)
