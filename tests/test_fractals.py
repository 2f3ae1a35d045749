"""Tests of labkit.fractals (numpy only) and of the lecture 5 exercises."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import labkit
from labkit import fractals
from labkit.grading._guard import reference_copy
from labkit.grading.registry import get_exercise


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


@pytest.mark.parametrize("colouring", fractals.COLOURINGS)
def test_colourize_shapes_and_range(colouring):
    e = fractals.escape(20, 10, max_iter=50)
    image = fractals.colourize(e.counts, e.magnitude2, colouring=colouring, max_iter=50)
    assert image.shape == (10, 20, 3) and image.dtype == np.uint8
    assert image.max() > image.min()


def test_lecture_colourings_follow_the_slides():
    # Escaped points have v = 1: mandelbrot2 gives (1, 1, 0.5), mandelbrot1 (1, ~0.51, 0).
    assert fractals.colourize([[3]], [[17.0]]).tolist() == [[[255, 255, 128]]]
    assert fractals.colourize([[3]], [[17.0]], colouring="mandelbrot1").tolist() == \
        [[[255, round(255 * 0.5 * (np.sin(np.pi / 180) + 1)), 0]]]
    v = 0.3
    expected = [v, 0.5 * np.sin(3 * np.pi * v) + 1, 0.5 * np.cos(19 * np.pi * v) + 1]
    got = fractals.colourize([[100]], [[v]])[0, 0]
    assert np.allclose(got, np.round(np.clip(expected, 0, 1) * 255))


def test_smooth_colouring_is_black_inside_and_continuous_outside():
    e = fractals.escape(200, 2, center=(-1.5, 0.6), size=1.0, max_iter=100)
    image = fractals.colourize(e.counts, e.magnitude2, colouring="smooth", max_iter=100)
    assert np.all(image[e.counts == 100] == 0)
    steps = np.abs(np.diff(image[0].astype(int), axis=0)).max(axis=1)
    assert np.median(steps) < 12


def test_colourize_needs_what_it_reads():
    with pytest.raises(ValueError, match="magnitude2 must be given"):
        fractals.colourize([[1]])
    with pytest.raises(ValueError, match="max_iter must be given"):
        fractals.colourize([[1]], colouring="grey")
    with pytest.raises(ValueError, match="colouring must be one of"):
        fractals.colourize([[1]], [[1.0]], colouring="rainbow")


# -- the gasket -------------------------------------------------------------------------

def test_chaos_game_is_the_lectures():
    points = fractals.chaos_game(5000)
    assert points.shape == (5000, 2)
    v = fractals.GASKET_TRIANGLE
    first = points[0]
    assert any(np.allclose(first, 0.5 * (fractals.GASKET_START + v[k])) for k in range(3))
    assert np.array_equal(points, fractals.chaos_game(5000))  # seeded


@pytest.mark.parametrize("n", [0, 1, 2, 3, 1000, 4097])
def test_chaos_game_matches_the_step_by_step_definition(n):
    points = fractals.chaos_game(n, seed=7)
    choices = np.random.default_rng(7).integers(0, 3, size=n)
    p = fractals.GASKET_START
    for k in range(n):
        p = fractals.chaos_game_step(p, fractals.GASKET_TRIANGLE, choices[k])
        assert np.allclose(points[k], p, atol=1e-14)
    assert points.shape == (n, 2)


def _inside(points, triangle, margin=0.0):
    a, b, c = triangle
    def side(p, q, r):
        return (q[0] - p[0]) * (r[..., 1] - p[1]) - (q[1] - p[1]) * (r[..., 0] - p[0])
    d1, d2, d3 = side(a, b, points), side(b, c, points), side(c, a, points)
    neg = (d1 < -margin) & (d2 < -margin) & (d3 < -margin)
    pos = (d1 > margin) & (d2 > margin) & (d3 > margin)
    return neg | pos


def test_chaos_game_points_avoid_the_removed_triangles():
    points = fractals.chaos_game(20000)[20:]  # after 20 moves within 2⁻²⁰ of the gasket
    # The middle triangle removed at depth 1, and the three removed at depth 2.
    holes = [np.array([[-0.5, 0.0], [0.0, -1.0], [0.5, 0.0]])]
    for t in fractals.gasket_triangles(1):
        a, b, c = t
        holes.append(np.array([(a + b) / 2, (b + c) / 2, (c + a) / 2]))
    for hole in holes:
        assert not np.any(_inside(points, hole, margin=1e-6))
    kept = fractals.gasket_triangles(3)
    inside_any = np.zeros(len(points), bool)
    for t in kept:
        inside_any |= _inside(points, t, margin=-1e-9)
    assert inside_any.all()


@pytest.mark.parametrize("depth", range(7))
def test_subdivision_area_shrinks_and_perimeter_grows(depth):
    triangles = fractals.gasket_triangles(depth)
    assert triangles.shape == (3 ** depth, 3, 2)
    e1 = triangles[:, 1] - triangles[:, 0]
    e2 = triangles[:, 2] - triangles[:, 0]
    area = 0.5 * np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]).sum()
    assert area == pytest.approx(2.0 * 0.75 ** depth)
    edges = np.linalg.norm(triangles - np.roll(triangles, 1, axis=1), axis=-1).sum()
    assert edges == pytest.approx((2 + 2 * np.sqrt(5)) * 1.5 ** depth)


def test_box_counting_dimension_of_the_gasket():
    estimate = fractals.box_counting_dimension(fractals.chaos_game(200_000))
    assert estimate == pytest.approx(np.log(3) / np.log(2), abs=0.04)
    # A filled square has dimension 2, a line 1.
    rng = np.random.default_rng(1)
    assert fractals.box_counting_dimension(rng.random((200_000, 2))) == pytest.approx(2, abs=0.05)
    line = np.column_stack([np.linspace(0, 1, 100_000), np.zeros(100_000)])
    assert fractals.box_counting_dimension(line) == pytest.approx(1, abs=0.05)


@pytest.mark.parametrize(("call", "message"), [
    (lambda: fractals.chaos_game_step([0, 0], fractals.GASKET_TRIANGLE, 3),
     "choices must be 0, 1 or 2"),
    (lambda: fractals.chaos_game_step([0, 0], fractals.GASKET_TRIANGLE, 0.5),
     "choices must be integers"),
    (lambda: fractals.chaos_game_step([0, 0, 0], fractals.GASKET_TRIANGLE, 0),
     r"points must have shape \(..., 2\)"),
    (lambda: fractals.chaos_game(10, vertices=[[0, 0], [1, 1]]), r"vertices must have shape"),
    (lambda: fractals.gasket_triangles(-1), "depth must be >= 0"),
    (lambda: fractals.box_counts([[0, 0]], [0.0]), "box_sizes must all be > 0"),
])
def test_gasket_bad_input(call, message):
    with pytest.raises((ValueError, TypeError), match=message):
        call()


# -- exercises --------------------------------------------------------------------------

EXERCISE_IDS = ["fractals.escape_count", "fractals.mandelbrot_numpy",
                "fractals.chaos_game_path"]


@pytest.mark.parametrize("exercise_id", EXERCISE_IDS)
def test_reference_passes_its_own_exercise(exercise_id):
    exercise = get_exercise(exercise_id)
    report = labkit.check(exercise_id, reference_copy(exercise_id))  # not refused
    assert report.status == "passed", report
    assert report.points == exercise.points


@pytest.mark.parametrize("exercise_id", EXERCISE_IDS)
def test_stub_is_not_attempted(exercise_id):
    def stub(*args, **kwargs):
        raise NotImplementedError

    assert labkit.check(exercise_id, stub).status == "not attempted"


def _wrong_escape_count(cx, cy, max_iter=100):
    zx = zy = 0.0
    for k in range(max_iter):
        zx, zy = zx * zx - zy * zy + cx, 2 * zx * zy + cy
        if zx * zx + zy * zy > 16:  # |z| > 4 where |z|² > 4 is meant
            return k
    return max_iter


def _wrong_mandelbrot(width, height, center=(-0.5, 0.0), size=3.0, max_iter=100):
    return fractals.mandelbrot(width, height, center=center, size=size, max_iter=max_iter)[::-1]


def _escape_j_squared_plus_one(cx, cy, max_iter=100):   # (x + jy)² taken as x² + y² + j2xy
    zx = zy = 0.0
    for k in range(max_iter):
        zx, zy = zx * zx + zy * zy + cx, 2 * zx * zy + cy
        if zx * zx + zy * zy > 4:
            return k
    return max_iter


def _escape_updated_in_place(cx, cy, max_iter=100):      # y computed from the new x
    zx = zy = 0.0
    for k in range(max_iter):
        zx = zx * zx - zy * zy + cx
        zy = 2 * zx * zy + cy
        if zx * zx + zy * zy > 4:
            return k
    return max_iter


def _path_every_move_from_start(start, vertices, choices):
    return 0.5 * (np.asarray(start, float) + np.asarray(vertices, float)[np.asarray(choices)])


def _path_with_start_first(start, vertices, choices):
    p, rows = np.asarray(start, float), []
    for corner in np.asarray(choices):
        rows.append(p)
        p = 0.5 * (p + np.asarray(vertices, float)[corner])
    return np.array(rows)


@pytest.mark.parametrize(("exercise_id", "wrong"), [
    ("fractals.escape_count", _wrong_escape_count),
    ("fractals.escape_count", _escape_j_squared_plus_one),
    ("fractals.escape_count", _escape_updated_in_place),
    ("fractals.mandelbrot_numpy", _wrong_mandelbrot),
    ("fractals.chaos_game_path", _path_every_move_from_start),
    ("fractals.chaos_game_path", _path_with_start_first),
])
def test_wrong_answers_fail(exercise_id, wrong):
    report = labkit.check(exercise_id, wrong)
    assert report.status != "passed"
    assert report.points < get_exercise(exercise_id).points


def test_import_stays_numpy_only():
    code = ("import sys, labkit.fractals; "
            "bad = [m for m in ('vtk', 'vtkmodules', 'pyvista', 'ipywidgets') "
            "if m in sys.modules]; print(bad)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"
