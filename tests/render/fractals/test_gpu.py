"""labkit.render.fractals.gpu: the GLSL escape counts against numpy, pixel probes, the read-back."""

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
