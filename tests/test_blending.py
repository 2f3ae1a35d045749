"""Tests of labkit.blending: the frame buffer's arithmetic, fog, coverage, ground truth."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from labkit import blending
from labkit.blending import FACTORS, blend

SRC = np.array([0.8, 0.4, 0.2, 0.6])
DST = np.array([0.1, 0.5, 0.9, 0.3])
CONST = np.array([0.25, 0.5, 0.75, 0.4])

# The factor each name must give for SRC, DST, CONST (GL spec table 4.2), by hand.
EXPECTED_FACTOR = {
    "ZERO": [0, 0, 0, 0],
    "ONE": [1, 1, 1, 1],
    "SRC_COLOR": SRC,
    "ONE_MINUS_SRC_COLOR": 1 - SRC,
    "DST_COLOR": DST,
    "ONE_MINUS_DST_COLOR": 1 - DST,
    "SRC_ALPHA": [0.6] * 4,
    "ONE_MINUS_SRC_ALPHA": [0.4] * 4,
    "DST_ALPHA": [0.3] * 4,
    "ONE_MINUS_DST_ALPHA": [0.7] * 4,
    "CONSTANT_COLOR": CONST,
    "ONE_MINUS_CONSTANT_COLOR": 1 - CONST,
    "CONSTANT_ALPHA": [0.4] * 4,
    "ONE_MINUS_CONSTANT_ALPHA": [0.6] * 4,
    "SRC_ALPHA_SATURATE": [0.6, 0.6, 0.6, 1.0],   # min(0.6, 1 − 0.3) = 0.6
}


def test_every_factor_is_tested() -> None:
    assert set(EXPECTED_FACTOR) == set(FACTORS)


@pytest.mark.parametrize("name", FACTORS)
def test_source_factor(name: str) -> None:
    got = blend(SRC, DST, name, "ZERO", constant=CONST)
    np.testing.assert_allclose(got, np.clip(np.asarray(EXPECTED_FACTOR[name]) * SRC, 0, 1))


@pytest.mark.parametrize("name", FACTORS)
def test_destination_factor(name: str) -> None:
    got = blend(SRC, DST, "ZERO", name, constant=CONST)
    np.testing.assert_allclose(got, np.clip(np.asarray(EXPECTED_FACTOR[name]) * DST, 0, 1))


def test_saturate_uses_one_minus_destination_alpha_when_smaller() -> None:
    got = blend([1, 1, 1, 0.9], [0, 0, 0, 0.8], "SRC_ALPHA_SATURATE", "ZERO")
    np.testing.assert_allclose(got, [0.2, 0.2, 0.2, 0.9])


@pytest.mark.parametrize(("equation", "expected"), [
    ("ADD", 0.6 * SRC + 0.4 * DST),
    ("SUBTRACT", np.clip(0.6 * SRC - 0.4 * DST, 0, 1)),
    ("REVERSE_SUBTRACT", np.clip(0.4 * DST - 0.6 * SRC, 0, 1)),
    ("MIN", np.minimum(SRC, DST)),
    ("MAX", np.maximum(SRC, DST)),
])
def test_equations(equation: str, expected: np.ndarray) -> None:
    got = blend(SRC, DST, "SRC_ALPHA", "ONE_MINUS_SRC_ALPHA", equation=equation)
    np.testing.assert_allclose(got, expected)


def test_separate_alpha_factors_and_equation() -> None:
    got = blend(SRC, DST, "SRC_ALPHA", "ONE_MINUS_SRC_ALPHA", sfactor_alpha="ONE",
                dfactor_alpha="ONE_MINUS_SRC_ALPHA", equation_alpha="MAX")
    np.testing.assert_allclose(got[:3], 0.6 * SRC[:3] + 0.4 * DST[:3])
    assert got[3] == pytest.approx(0.6)


def test_lecture_over_example_and_clamping() -> None:
    np.testing.assert_allclose(blend([1, 0, 0, 0.5], [0.5, 0.5, 0.5, 1]), [0.75, 0.25, 0.25, 0.75])
    np.testing.assert_allclose(blend([0.9, 0.9, 0.9, 1], [0.9, 0.1, 0.9, 1], "ONE", "ONE"),
                               [1, 1, 1, 1])


def test_broadcasting_shapes() -> None:
    image = np.random.default_rng(1).random((5, 7, 4))
    assert blend(image, [0, 0, 0, 1]).shape == (5, 7, 4)
    assert blend([1, 0, 0, 0.5], image).shape == (5, 7, 4)


@pytest.mark.parametrize("bad", ["SRC_ALPA", "src_alpha", "GL_ONE", ""])
def test_unknown_factor_lists_valid_ones(bad: str) -> None:
    with pytest.raises(ValueError,
                       match=r"sfactor must be one of 'ZERO', 'ONE'.*'SRC_ALPHA_SATURATE'"):
        blend(SRC, DST, bad, "ONE")
    with pytest.raises(ValueError, match="dfactor_alpha must be one of"):
        blend(SRC, DST, "ONE", "ONE", dfactor_alpha=bad)


def test_unknown_equation() -> None:
    with pytest.raises(ValueError, match="equation must be one of 'ADD'"):
        blend(SRC, DST, equation="MULTIPLY")


@pytest.mark.parametrize(("src", "message"), [
    ([1.2, 0, 0, 1], r"src must lie in \[0, 1\].*1.2"),
    ([-0.1, 0, 0, 1], r"src must lie in \[0, 1\]"),
    ([1, 0, 0], r"src must be RGBA colours of shape \(\.\.\., 4\); got shape \(3,\)"),
    (np.zeros((2, 3)), r"shape \(2, 3\)"),
    (0.5, r"got shape \(\)"),
    ([np.nan, 0, 0, 1], "finite"),
])
def test_bad_colours(src: object, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        blend(src, DST)


def test_bad_destination_is_named() -> None:
    with pytest.raises(ValueError, match="dst must lie"):
        blend(SRC, [2, 0, 0, 1])


def test_premultiply_round_trip() -> None:
    rng = np.random.default_rng(2)
    c = rng.random((50, 4)) * 0.98 + 0.01
    np.testing.assert_allclose(blending.unpremultiply(blending.premultiply(c)), c)
    np.testing.assert_array_equal(blending.unpremultiply([0.0, 0, 0, 0]), [0, 0, 0, 0])


def test_over_straight_equals_premultiplied_route() -> None:
    rng = np.random.default_rng(3)
    s, d = rng.random((20, 4)), rng.random((20, 4))
    straight = blending.over(s, d)
    pre = blending.over(blending.premultiply(s), blending.premultiply(d), premultiplied=True)
    np.testing.assert_allclose(blending.premultiply(straight), pre, atol=1e-12)
    # Over an opaque destination it is the slide's formula and the blendFunc result.
    d[:, 3] = 1
    np.testing.assert_allclose(blending.over(s, d)[:, :3],
                               s[:, 3:] * s[:, :3] + (1 - s[:, 3:]) * d[:, :3])
    np.testing.assert_allclose(blending.over(s, d)[:, :3], blend(s, d)[:, :3])


def test_over_premultiplied_is_blend_one_one_minus_src_alpha() -> None:
    rng = np.random.default_rng(4)
    s = blending.premultiply(rng.random((30, 4)))
    d = blending.premultiply(rng.random((30, 4)))
    np.testing.assert_allclose(blending.over_premultiplied(s, d),
                               blend(s, d, "ONE", "ONE_MINUS_SRC_ALPHA"))


def test_canvas_on_page() -> None:
    canvas = blend([1, 0, 0, 0.5], [0.5, 0.5, 0.5, 1])
    np.testing.assert_allclose(blending.canvas_on_page(canvas), [1.0, 0.5, 0.5])
    np.testing.assert_allclose(blending.canvas_on_page(canvas, premultiplied=False),
                               0.75 * canvas[:3] + 0.25)
    np.testing.assert_allclose(blending.canvas_on_page([0.2, 0.3, 0.4, 1.0], (0, 0, 0)),
                               [0.2, 0.3, 0.4])
    with pytest.raises(ValueError, match="page must be RGB"):
        blending.canvas_on_page(canvas, (1, 1))


def test_quantize() -> None:
    np.testing.assert_allclose(blending.quantize([0.4, 0.6], bits=1), [0.0, 1.0])
    assert len(np.unique(blending.quantize(np.linspace(0, 1, 1000)))) == 256
    with pytest.raises(ValueError, match="bits must be >= 1"):
        blending.quantize(0.5, bits=0)


def test_accumulate() -> None:
    images = np.random.default_rng(5).random((10, 8, 8))
    np.testing.assert_allclose(blending.accumulate(images, bits=None), images.mean(0))
    eight = blending.accumulate(images)
    assert np.all(np.abs(eight - images.mean(0)) <= 10 * 0.5 / 255 + 1e-12)
    np.testing.assert_allclose(eight * 255, np.round(eight * 255))
    with pytest.raises(ValueError, match="images must lie in"):
        blending.accumulate(np.full((2, 2), 2.0))


def test_accumulation_error_grows_with_n() -> None:
    errors = [blending.accumulation_error(n, size=32) for n in (1, 2, 8, 32, 128)]
    assert errors[0] == 0.0
    assert errors[-1] > errors[2] > errors[1]
    # n roundings of ±½ level add up like a random walk: about √(n/12)·0.8 levels
    assert 2.0 < errors[-1] < 4.0


@pytest.mark.parametrize(("mode", "formula"), [
    ("linear", lambda z: np.clip((8.0 - z) / (8.0 - 2.0), 0, 1)),
    ("exp", lambda z: np.exp(-0.3 * z)),
    ("exp2", lambda z: np.exp(-((0.3 * z) ** 2))),
])
def test_fog_factor_modes(mode: str, formula: object) -> None:
    z = np.linspace(0, 12, 25)
    got = blending.fog_factor(z, mode, start=2.0, end=8.0, density=0.3)
    np.testing.assert_allclose(got, formula(z))
    assert got.min() >= 0 and got.max() <= 1


def test_fog_factor_clamps_negative_distances_and_reversed_range() -> None:
    assert blending.fog_factor(-1.0, "exp", density=1.0) == 1.0
    np.testing.assert_allclose(blending.fog_factor([0, 5, 10], start=10, end=0), [0, 0.5, 1])


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"mode": "fog"}, "mode must be one of 'linear', 'exp', 'exp2'"),
    ({"start": 1.0, "end": 1.0}, "start and end must be finite and differ"),
    ({"mode": "exp", "density": -1.0}, "density must be >= 0"),
])
def test_fog_factor_bad_input(kwargs: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        blending.fog_factor([1.0], **kwargs)


def test_apply_fog() -> None:
    color = np.array([[[1.0, 0.0, 0.0, 0.5]]])
    out = blending.apply_fog(color, [[0.5]], (0, 0, 1), "linear", start=0, end=1)
    np.testing.assert_allclose(out, [[[0.5, 0.0, 0.5, 0.5]]])
    with pytest.raises(ValueError, match="fog_color must be one RGB"):
        blending.apply_fog([1, 0, 0], 0.5, (1, 1, 1, 1))
    with pytest.raises(ValueError, match=r"color must have shape \(\.\.\., 3\) or"):
        blending.apply_fog([1, 0], 0.5)


@pytest.mark.parametrize("angle", [0.0, 10.0, 33.0, 45.0, 80.0])
def test_polygon_coverage_sums_to_area(angle: float) -> None:
    t = np.radians(angle)
    rot = np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]])
    square = np.array([[-3.3, -2.1], [3.3, -2.1], [3.3, 2.1], [-3.3, 2.1]]) @ rot.T + [10, 10]
    cover = blending.polygon_coverage(square, (20, 20))
    assert cover.sum() == pytest.approx(6.6 * 4.2)
    assert cover.min() >= 0 and cover.max() <= 1 + 1e-12
    np.testing.assert_allclose(cover, blending.polygon_coverage(square[::-1], (20, 20)))


def _pixel_area(poly: np.ndarray, x0: int, y0: int) -> float:
    """The area of convex `poly` inside the pixel [x0, x0 + 1] × [y0, y0 + 1], found
    another way than polygon_coverage's clipping: the convex hull of the polygon's
    corners in the pixel, the pixel's corners in the polygon and where edges cross."""
    pixel = np.array([[x0, y0], [x0 + 1, y0], [x0 + 1, y0 + 1], [x0, y0 + 1]], float)

    def inside(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
        edges = np.roll(polygon, -1, axis=0) - polygon
        cross = (edges[:, 0] * (points[:, None, 1] - polygon[:, 1])
                 - edges[:, 1] * (points[:, None, 0] - polygon[:, 0]))
        return np.all(cross >= -1e-9, axis=1) | np.all(cross <= 1e-9, axis=1)

    found = [poly[inside(poly, pixel)], pixel[inside(pixel, poly)]]
    for a, b in zip(poly, np.roll(poly, -1, axis=0), strict=True):
        for c, d in zip(pixel, np.roll(pixel, -1, axis=0), strict=True):
            denominator = (b[0] - a[0]) * (d[1] - c[1]) - (b[1] - a[1]) * (d[0] - c[0])
            if abs(denominator) < 1e-12:
                continue
            s = ((c[0] - a[0]) * (d[1] - c[1]) - (c[1] - a[1]) * (d[0] - c[0])) / denominator
            t = ((c[0] - a[0]) * (b[1] - a[1]) - (c[1] - a[1]) * (b[0] - a[0])) / denominator
            if 0 <= s <= 1 and 0 <= t <= 1:
                found.append((a + s * (b - a))[None])
    points = np.concatenate(found)
    if len(points) < 3:
        return 0.0
    centre = points.mean(axis=0)
    points = points[np.argsort(np.arctan2(*(points - centre).T[::-1]))]
    x, y = points.T
    return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


ON_THE_GRID = [  # corners on pixel corners and edges, where the sides' tests are equalities
    [[2.0, 1.5], [9.0, 4.0], [3.0, 8.5]], [[2, 2], [7, 2], [7, 6], [2, 6]],
    [[5, 1], [9, 5], [5, 9], [1, 5]], [[1, 10], [11, 6.5], [11, 10]]]


@pytest.mark.parametrize("seed", range(12))
def test_polygon_coverage_is_each_pixels_clipped_area(seed: int) -> None:
    rng = np.random.default_rng(seed)
    turns = np.sort(rng.uniform(0, 2 * np.pi, rng.integers(3, 8)))
    poly = rng.uniform(3, 9, 2) + rng.uniform(0.4, 6) * np.c_[np.cos(turns), np.sin(turns)]
    if seed % 3 == 0:
        poly = np.array(ON_THE_GRID[seed // 3], float)
    if seed % 2:
        poly = poly[::-1]
    cover = blending.polygon_coverage(poly, (12, 13))
    expected = [[_pixel_area(poly, j, i) for j in range(13)] for i in range(12)]
    np.testing.assert_allclose(cover, expected, atol=1e-9)


def test_polygon_coverage_clips_at_the_image_border_and_rejects_concave() -> None:
    cover = blending.polygon_coverage([[-5, -5], [2.5, -5], [2.5, 2.5], [-5, 2.5]], (4, 4))
    assert cover.sum() == pytest.approx(6.25)
    assert blending.polygon_coverage([[10, 10], [12, 10], [11, 12]], (4, 4)).sum() == 0
    with pytest.raises(ValueError, match="convex"):
        blending.polygon_coverage([[0, 0], [4, 0], [1, 1], [0, 4]], (4, 4))
    with pytest.raises(ValueError, match=r"shape \(K, 2\)"):
        blending.polygon_coverage([[0, 0], [1, 1]], (4, 4))


def test_line_coverage() -> None:
    cover = blending.line_coverage([2, 3], [30, 17], (24, 36), width=1.0)
    assert cover.sum() == pytest.approx(np.hypot(28, 14))
    with pytest.raises(ValueError, match="p0 and p1 must differ"):
        blending.line_coverage([1, 1], [1, 1], (4, 4))
    with pytest.raises(ValueError, match="width must be > 0"):
        blending.line_coverage([1, 1], [2, 2], (4, 4), width=0)


def test_coverage_union() -> None:
    np.testing.assert_allclose(blending.coverage_union([0, 1, 0.5], [0.3, 0.3, 0.5]),
                               [0.3, 1.0, 0.75])
    with pytest.raises(ValueError, match=r"alpha2 must lie in \[0, 1\]"):
        blending.coverage_union(0.5, -0.1)


def test_back_to_front() -> None:
    quads = [np.full((4, 3), z) for z in (0.2, -0.5, 0.9, 0.2)]
    np.testing.assert_array_equal(blending.back_to_front(quads), [2, 0, 3, 1])
    np.testing.assert_array_equal(blending.back_to_front(np.stack(quads)), [2, 0, 3, 1])
    with pytest.raises(ValueError, match=r"polygons\[1\] must have shape \(K, 3\)"):
        blending.back_to_front([np.zeros((3, 3)), np.zeros((3, 2))])


def _two_quads(blue_first: bool) -> tuple[list, list]:
    red = [[-0.6, -0.6, 0.2], [0.3, -0.6, 0.2], [0.3, 0.3, 0.2], [-0.6, 0.3, 0.2]]
    blue = [[-0.3, -0.3, -0.2], [0.6, -0.3, -0.2], [0.6, 0.6, -0.2], [-0.3, 0.6, -0.2]]
    polys, colors = [red, blue], [[1, 0, 0, 0.5], [0, 0, 1, 0.5]]
    return (polys[::-1], colors[::-1]) if blue_first else (polys, colors)


@pytest.mark.parametrize("blue_first", [False, True])
def test_ground_truth_two_quads_both_orders(blue_first: bool) -> None:
    polys, colors = _two_quads(blue_first)
    image = blending.composite_polygons(polys, colors, (64, 64))
    np.testing.assert_allclose(image[32, 32] * 255, [127.5, 63.75, 191.25])
    np.testing.assert_allclose(image[50, 15] * 255, [255, 127.5, 127.5])   # red alone
    np.testing.assert_allclose(image[5, 5], [1, 1, 1])


def test_draw_order_modes_show_the_artefacts() -> None:
    polys, colors = _two_quads(blue_first=True)
    shape = (64, 64)
    depth = blending.composite_polygons(polys, colors, shape, mode="depth test")
    np.testing.assert_allclose(depth[32, 32] * 255, [127.5, 127.5, 255])  # red rejected
    unsorted = blending.composite_polygons(polys, colors, shape, mode="depth read-only")
    np.testing.assert_allclose(unsorted[32, 32] * 255, [191.25, 63.75, 127.5])  # red on top
    np.testing.assert_allclose(
        blending.composite_polygons(polys, colors, shape, mode="no depth test"), unsorted)
    polys, colors = _two_quads(blue_first=False)
    for mode in ("depth test", "depth read-only", "no depth test"):
        np.testing.assert_allclose(blending.composite_polygons(polys, colors, shape, mode=mode),
                                   blending.composite_polygons(polys, colors, shape))


@pytest.mark.parametrize("blue_first", [False, True])
def test_weighted_blended_oit_is_order_independent_and_exact_for_one_layer(
        blue_first: bool) -> None:
    polys, colors = _two_quads(blue_first)
    image = blending.weighted_blended_oit(polys, colors, (64, 64))
    other = blending.weighted_blended_oit(*_two_quads(not blue_first), (64, 64))
    np.testing.assert_allclose(image, other)                       # any draw order
    truth = blending.composite_polygons(polys, colors, (64, 64))
    # one layer: exactly over; two layers: an approximation, near but not equal
    np.testing.assert_allclose(image[50, 15], truth[50, 15])
    np.testing.assert_allclose(image[5, 5], [1, 1, 1])
    assert 0 < np.abs(image[32, 32] - truth[32, 32]).max() < 0.15
    # by hand at the overlap: w = 0.5·3000·(1 − d)³ with d = (z + 1)/2
    w_red, w_blue = 0.5 * 3000 * 0.4 ** 3, 0.5 * 3000 * 0.6 ** 3
    average = np.array([w_red * 0.5, 0.0, w_blue * 0.5]) / (0.5 * (w_red + w_blue))
    np.testing.assert_allclose(image[32, 32], 0.75 * average + 0.25)


def test_weighted_blended_oit_keeps_opaque_occlusion() -> None:
    near_opaque = [[-1, -1, -0.5], [1, -1, -0.5], [1, 1, -0.5], [-1, 1, -0.5]]
    far_glass = [[-1, -1, 0.5], [1, -1, 0.5], [1, 1, 0.5], [-1, 1, 0.5]]
    image = blending.weighted_blended_oit([far_glass, near_opaque],
                                          [[1, 0, 0, 0.5], [0, 1, 0, 1]], (4, 4))
    np.testing.assert_allclose(image, np.broadcast_to([0, 1, 0], (4, 4, 3)))
    with pytest.raises(ValueError, match="depth_range"):
        blending.weighted_blended_oit([far_glass], [[1, 0, 0, 0.5]], (4, 4),
                                      depth_range=(1, -1))
    assert blending.oit_weight(0.0, 1.0) == 3000 and blending.oit_weight(1.0, 1.0) == 0.01


def test_depth_read_only_keeps_opaque_occlusion() -> None:
    near_opaque = [[-1, -1, -0.5], [1, -1, -0.5], [1, 1, -0.5], [-1, 1, -0.5]]
    far_glass = [[-1, -1, 0.5], [1, -1, 0.5], [1, 1, 0.5], [-1, 1, 0.5]]
    for mode in ("sorted", "depth read-only", "depth test"):
        image = blending.composite_polygons([far_glass, near_opaque],
                                            [[1, 0, 0, 0.5], [0, 1, 0, 1]], (4, 4), mode=mode)
        np.testing.assert_allclose(image, np.broadcast_to([0, 1, 0], (4, 4, 3)))
    image = blending.composite_polygons([near_opaque, far_glass], [[0, 1, 0, 1], [1, 0, 0, 0.5]],
                                        (4, 4), mode="no depth test")
    np.testing.assert_allclose(image[0, 0], [0.5, 0.5, 0])


def test_composite_polygons_bad_input() -> None:
    polys, colors = _two_quads(False)
    with pytest.raises(ValueError, match=r"colors must have shape \(2, 4\)"):
        blending.composite_polygons(polys, colors[:1], (4, 4))
    with pytest.raises(ValueError, match="mode must be one of 'sorted'"):
        blending.composite_polygons(polys, colors, (4, 4), mode="weighted")
    with pytest.raises(ValueError, match=r"colors must lie in \[0, 1\]"):
        blending.composite_polygons(polys, [[2, 0, 0, 1], [0, 0, 1, 1]], (4, 4))


def test_edge_on_polygon_covers_nothing() -> None:
    edge_on = [[-1, 0, -1], [1, 0, -1], [1, 0, 1], [-1, 0, 1]]
    image = blending.composite_polygons([edge_on], [[0, 0, 0, 1]], (8, 8))
    np.testing.assert_allclose(image, 1.0)


def test_math_module_imports_only_numpy() -> None:
    code = ("import sys, labkit.blending; bad = [m for m in ('vtk', 'vtkmodules', 'pyvista', "
            "'ipywidgets', 'matplotlib') if m in sys.modules]; print(bad); assert not bad")
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)
