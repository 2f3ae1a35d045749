"""labkit.fractals.escape_time: escape counts against the definition, Julia sets, bad views."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from labkit import fractals


def _independent_counts(width, height, center, size, max_iter):
    """The same grid written from the definition, with Python's complex numbers."""
    cx, cy = center
    counts = np.full((height, width), max_iter)
    for j in range(height):
        for i in range(width):
            c = complex(cx + size * (i / (width - 1) - 0.5),
                        cy + size * height / width * (j / (height - 1) - 0.5))
            z = 0j
            for k in range(max_iter):
                z = z * z + c
                if z.real ** 2 + z.imag ** 2 > 4.0:
                    counts[j, i] = k
                    break
    return counts


@pytest.mark.parametrize(("width", "height", "center", "size", "max_iter"), [
    (40, 30, (-0.5, 0.0), 3.0, 100),
    (33, 17, (-0.75, 0.1), 0.3, 200),
    (25, 25, (-2.0, -1.0), 8.0, 100),
    (20, 40, (0.28, 0.01), 0.05, 300),
])
def test_numpy_counts_agree_with_an_independent_implementation(width, height, center, size,
                                                               max_iter):
    expected = _independent_counts(width, height, center, size, max_iter)
    got = fractals.mandelbrot(width, height, center=center, size=size, max_iter=max_iter)
    assert got.shape == (height, width)
    assert got.dtype.kind == "i"
    assert np.array_equal(got, expected)


@pytest.mark.parametrize("shape", [(2, 2), (7, 3), (3, 7), (150, 120)])
def test_python_loop_and_numpy_agree(shape):
    width, height = shape
    a = fractals.mandelbrot(width, height, center=(-0.6, 0.2), size=1.7, max_iter=60,
                            method="python")
    b = fractals.mandelbrot(width, height, center=(-0.6, 0.2), size=1.7, max_iter=60)
    assert np.array_equal(a, b)


def test_tiles_do_not_change_the_answer():
    # 150·120 = 18000 points cross the 16384-point tile boundary.
    escape = fractals.escape(150, 120, center=(-0.6, 0.2), size=1.7, max_iter=80)
    assert escape.counts.shape == escape.magnitude2.shape == (120, 150)
    inside = escape.counts == 80
    assert np.all(escape.magnitude2[~inside] > 4.0)
    assert np.all(escape.magnitude2[inside] <= 4.0)


@pytest.mark.parametrize(("c", "max_iter", "count"), [
    ((0.0, 0.0), 100, 100),       # the origin is a fixed point
    ((-1.0, 0.0), 100, 100),      # a 2-cycle 0, −1, 0, …
    ((-2.0, 0.0), 100, 100),      # −2, 2, 2, …: |z|² = 4 never exceeds 4
    ((0.0, 1.0), 100, 100),       # j: 0, j, −1+j, −j, −1+j, … bounded
    ((0.25, 0.0), 300, 300),      # the cusp: bounded, creeping toward 1/2
    ((1.0, 0.0), 100, 2),         # 1, 2, 5
    ((2.0, 0.0), 100, 1),         # 2 (|z|² = 4, not > 4), then 6
    ((3.0, 0.0), 5, 0),
    ((0.0, 2.0), 100, 1),         # 2j (|z|² = 4), then −4 + 2j
])
def test_known_points(c, max_iter, count):
    assert fractals.escape_count(*c, max_iter=max_iter) == count
    counts = fractals.mandelbrot(3, 3, center=c, size=1e-9, max_iter=max_iter)
    assert counts[1, 1] == count


def test_grid_follows_the_lectures_formula_and_rows_go_along_plus_y():
    x, y = fractals.grid(5, 3, center=(-0.5, 0.25), size=2.0)
    assert np.allclose(x, -0.5 + 2.0 * (np.arange(5) / 4 - 0.5))
    assert np.allclose(y, 0.25 + 2.0 * 3 / 5 * (np.arange(3) / 2 - 0.5))
    counts = fractals.mandelbrot(11, 11, center=(0.0, 1.0), size=2.0, max_iter=50)
    # The top of this view (y = 2) escapes at once; its bottom (y = 0) reaches the set.
    assert counts[-1].max() <= 1
    assert counts[0].max() == 50


def test_conjugate_symmetry():
    counts = fractals.mandelbrot(41, 31, center=(-0.5, 0.0), size=3.0, max_iter=120)
    assert np.array_equal(counts, counts[::-1])


def test_float32_path_is_close_to_float64_at_a_shallow_view():
    a = fractals.escape(64, 64, center=(-0.5, 0.0), size=3.0, dtype="float32").counts
    b = fractals.escape(64, 64, center=(-0.5, 0.0), size=3.0).counts
    assert (np.abs(a - b) <= 1).mean() > 0.99


def test_float32_runs_out_of_digits_at_a_deep_zoom():
    args = dict(center=(-0.743643887037151, 0.131825904205330), size=3e-6, max_iter=800)
    x32 = np.unique(fractals.grid(64, 64, dtype="float32", **{k: args[k] for k in
                                                               ("center", "size")})[0])
    assert x32.size < 64  # neighbouring columns collapse onto the same float32
    single = fractals.escape(64, 64, dtype="float32", **args).counts
    double = fractals.escape(64, 64, **args).counts
    assert not np.array_equal(single, double)


def test_julia_set_of_zero_is_the_unit_disc():
    counts = fractals.julia(41, 41, (0.0, 0.0), size=3.0, max_iter=30)
    x, y = fractals.grid(41, 41, center=(0.0, 0.0), size=3.0)
    radius = np.hypot(x[None, :], y[:, None])
    assert np.all(counts[radius < 0.99] == 30)
    assert np.all(counts[radius > 1.01] < 30)


def test_julia_matches_its_definition():
    c = (-0.8, 0.156)
    counts = fractals.julia(9, 7, c, size=3.0, max_iter=80)
    x, y = fractals.grid(9, 7, center=(0.0, 0.0), size=3.0)
    for j in range(7):
        for i in range(9):
            z = complex(x[i], y[j])
            expected = 80
            for k in range(80):
                z = z * z + complex(*c)
                if z.real ** 2 + z.imag ** 2 > 4:
                    expected = k
                    break
            assert counts[j, i] == expected


@pytest.mark.parametrize(("kwargs", "error", "message"), [
    (dict(width=1, height=10), ValueError, "width must be >= 2; got 1"),
    (dict(width=10, height=0), ValueError, "height must be >= 2; got 0"),
    (dict(width=10.5, height=10), TypeError, "width must be an integer"),
    (dict(width=10, height=10, max_iter=0), ValueError, "max_iter must be >= 1; got 0"),
    (dict(width=10, height=10, size=0.0), ValueError, "size must be > 0; got 0.0"),
    (dict(width=10, height=10, size=-1), ValueError, "size must be > 0; got -1"),
    (dict(width=10, height=10, center=(0, 0, 0)), ValueError, "center must be a pair"),
    (dict(width=10, height=10, center=(np.nan, 0)), ValueError, "center must contain only"),
    (dict(width=10, height=10, method="cuda"), ValueError,
     "method must be one of 'python', 'numpy', 'glsl'; got 'cuda'"),
])
def test_bad_input_gets_a_clear_error(kwargs, error, message):
    with pytest.raises(error, match=message.replace("(", r"\(").replace(")", r"\)")):
        fractals.mandelbrot(**kwargs)


def test_bad_input_to_glsl_fails_before_any_window_is_made():
    with pytest.raises(ValueError, match="size must be > 0"):
        fractals.mandelbrot(10, 10, size=0, method="glsl")


def test_import_stays_numpy_only():
    code = ("import sys, labkit.fractals; "
            "bad = [m for m in ('vtk', 'vtkmodules', 'pyvista', 'ipywidgets') "
            "if m in sys.modules]; print(bad)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"


def test_escape_rows_and_columns_are_the_whole_grids_points() -> None:
    whole = fractals.escape(64, 48, center=(-0.7, 0.1), size=0.5, max_iter=80)
    part = fractals.escape(64, 48, center=(-0.7, 0.1), size=0.5, max_iter=80,
                           rows=slice(10, 30), columns=slice(None, None, 8))
    assert np.array_equal(part.counts, whole.counts[10:30, ::8])
    with pytest.raises(TypeError, match="rows must be a slice; got int"):
        fractals.escape(8, 8, rows=3)
