"""labkit.fractals.gasket: the chaos game, subdivision and the box-counting dimension."""

from __future__ import annotations

import numpy as np
import pytest

from labkit import fractals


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
