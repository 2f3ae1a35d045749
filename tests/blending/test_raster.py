"""labkit.blending.raster: coverage of polygons and lines, and the translucent ground truth."""

from __future__ import annotations

import numpy as np
import pytest

from labkit import blending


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


@pytest.mark.parametrize("blue_first", [False, True])
def test_ground_truth_two_quads_both_orders(two_quads, blue_first: bool) -> None:
    polys, colors = two_quads(blue_first)
    image = blending.composite_polygons(polys, colors, (64, 64))
    np.testing.assert_allclose(image[32, 32] * 255, [127.5, 63.75, 191.25])
    np.testing.assert_allclose(image[50, 15] * 255, [255, 127.5, 127.5])   # red alone
    np.testing.assert_allclose(image[5, 5], [1, 1, 1])


def test_draw_order_modes_show_the_artefacts(two_quads) -> None:
    polys, colors = two_quads(blue_first=True)
    shape = (64, 64)
    depth = blending.composite_polygons(polys, colors, shape, mode="depth test")
    np.testing.assert_allclose(depth[32, 32] * 255, [127.5, 127.5, 255])  # red rejected
    unsorted = blending.composite_polygons(polys, colors, shape, mode="depth read-only")
    np.testing.assert_allclose(unsorted[32, 32] * 255, [191.25, 63.75, 127.5])  # red on top
    np.testing.assert_allclose(
        blending.composite_polygons(polys, colors, shape, mode="no depth test"), unsorted)
    polys, colors = two_quads(blue_first=False)
    for mode in ("depth test", "depth read-only", "no depth test"):
        np.testing.assert_allclose(blending.composite_polygons(polys, colors, shape, mode=mode),
                                   blending.composite_polygons(polys, colors, shape))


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


def test_composite_polygons_bad_input(two_quads) -> None:
    polys, colors = two_quads(False)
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
