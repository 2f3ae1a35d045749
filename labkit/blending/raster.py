"""Coverage antialiasing and a CPU ground truth for translucent polygons (lecture 3).

Public through :mod:`labkit.blending`. Pixel ``(row i, column j)`` covers the square
``[j, j+1] × [i, i+1]`` of pixel coordinates (x to the right, y down); the polygons of
:func:`composite_polygons` are in OpenGL normalised device coordinates instead (x, y in
[−1, 1] with y up, smaller z nearer), the space the lecture's ``cubet`` draws in.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import as_finite_array, check_choice, check_int, check_positive

__all__ = ["COMPOSITE_MODES", "back_to_front", "composite_polygons", "coverage_union",
           "line_coverage", "polygon_coverage"]

#: How :func:`composite_polygons` treats depth: the correct per-pixel sort, or what a
#: GPU does with the polygons in draw order.
COMPOSITE_MODES = ("sorted", "depth test", "depth read-only", "no depth test")


def _shape(shape: Sequence[int]) -> tuple[int, int]:
    if len(tuple(shape)) != 2:
        raise ValueError(f"shape must be (height, width); got {shape!r}")
    return (check_int("shape[0]", shape[0], minimum=1), check_int("shape[1]", shape[1], minimum=1))


def _convex_ccw(name: str, vertices: ArrayLike) -> NDArray[np.float64]:
    """Check a convex polygon ``(K, 2)`` and return it counter-clockwise in a y-up sense."""
    v = as_finite_array(name, vertices, ndim=2)
    if v.shape[0] < 3 or v.shape[1] != 2:
        raise ValueError(f"{name} must have shape (K, 2) with K >= 3; got {v.shape}")
    edges = np.roll(v, -1, axis=0) - v
    cross = edges[:, 0] * np.roll(edges, -1, axis=0)[:, 1] - edges[:, 1] * np.roll(
        edges, -1, axis=0)[:, 0]
    if np.any(cross > 1e-12) and np.any(cross < -1e-12):
        raise ValueError(f"{name} must be a convex polygon; its turns change direction")
    return v[::-1].copy() if cross.sum() < 0 else v


def _next_vertices(points: NDArray, count: NDArray) -> tuple[NDArray, NDArray]:
    """Mark each polygon's rows of `points` and give each row's next vertex.

    Polygon n holds the first ``count[n]`` rows of ``points[n]``; the next vertex of its
    last row is its first.
    """
    slots = np.arange(points.shape[1])
    after = np.where(slots + 1 < count[:, None], slots + 1, 0)
    return slots < count[:, None], np.take_along_axis(points, after[..., None], axis=1)


def _clip_areas(poly: NDArray, x0: NDArray, y0: NDArray) -> NDArray[np.float64]:
    """Return the area of convex `poly` inside each unit square at ``(x0[n], y0[n])``.

    `poly` is counter-clockwise. Sutherland–Hodgman clips it against the squares' four
    sides, every square at once (square n's clipped polygon is the first ``count[n]`` rows
    of ``points[n]``).
    """
    if len(x0) == 0:
        return np.zeros(0)
    n = len(x0)
    points = np.repeat(poly[None], n, axis=0)
    count = np.full(n, len(poly))
    empty = np.zeros(n, bool)  # fewer than three corners left after a side
    for axis, bound, keep_less in ((0, x0, False), (0, x0 + 1, True),
                                   (1, y0, False), (1, y0 + 1, True)):
        valid, after = _next_vertices(points, count)
        side = bound[:, None]
        p, q = points[..., axis], after[..., axis]
        p_in, q_in = (p <= side, q <= side) if keep_less else (p >= side, q >= side)
        crosses = valid & (p_in != q_in)
        with np.errstate(divide="ignore", invalid="ignore"):  # used where it crosses only
            t = np.where(crosses, (side - p) / (q - p), 0.0)[..., None]
        crossing = points + t * (after - points)
        # each edge gives its start if inside, then where it crosses the side
        out = np.stack([points, crossing], axis=2).reshape(n, -1, 2)
        kept = np.stack([valid & p_in, crosses], axis=2).reshape(n, -1)
        order = np.argsort(~kept, axis=1, kind="stable")
        count = kept.sum(axis=1)
        points = np.take_along_axis(out, order[..., None], axis=1)[:, :max(count.max(), 1)]
        empty |= count < 3
    valid, after = _next_vertices(points, count)
    x, y, x_next, y_next = (np.where(valid, v, 0.0) for v in (
        points[..., 0], points[..., 1], after[..., 0], after[..., 1]))
    area = 0.5 * np.abs((x * y_next).sum(axis=1) - (y * x_next).sum(axis=1))
    return np.where(empty, 0.0, area)


def polygon_coverage(vertices: ArrayLike, shape: Sequence[int]) -> NDArray[np.float64]:
    """Return the exact fraction of each pixel covered by a convex polygon.

    This is the α of coverage antialiasing: a pixel gets that fraction of the polygon's
    colour.

    Parameters
    ----------
    vertices : (K, 2) array_like
        The polygon's corners ``(x, y)`` in pixel coordinates, in either winding.
    shape : (int, int)
        ``(height, width)`` of the image.

    Returns
    -------
    (height, width) ndarray
        Coverage in [0, 1].

    Examples
    --------
    Half of each of the two pixels the triangle's hypotenuse crosses:

    >>> polygon_coverage([[0, 0], [2, 0], [0, 2]], (2, 2))
    array([[1. , 0.5],
           [0.5, 0. ]])
    """
    height, width = _shape(shape)
    poly = _convex_ccw("vertices", vertices)
    cover = np.zeros((height, width))
    j0, i0 = np.floor(poly.min(axis=0)).astype(int)
    j1, i1 = np.ceil(poly.max(axis=0)).astype(int)
    j0, i0, j1, i1 = max(j0, 0), max(i0, 0), min(j1, width), min(i1, height)
    if j0 >= j1 or i0 >= i1:
        return cover
    # Signed distance of each pixel corner to each edge's line (> 0: inside), on the grid
    # of corners; a pixel's four corners are four shifted views of it.
    a, b = poly, np.roll(poly, -1, axis=0)
    normal = np.stack([-(b - a)[:, 1], (b - a)[:, 0]], -1)
    x = np.arange(j0, j1 + 1.0)[None, None, :]
    y = np.arange(i0, i1 + 1.0)[None, :, None]
    grid = (x * normal[:, 0, None, None] + y * normal[:, 1, None, None]
            - np.einsum("ed,ed->e", a, normal)[:, None, None])
    side = np.stack([grid[:, :-1, :-1], grid[:, 1:, :-1], grid[:, :-1, 1:], grid[:, 1:, 1:]])
    inside = np.all(side >= 0, axis=(0, 1))
    outside = np.any(np.all(side <= 0, axis=0), axis=0)
    block = np.where(inside, 1.0, 0.0)
    i, j = np.nonzero(~inside & ~outside)
    block[i, j] = _clip_areas(poly, (j + j0).astype(float), (i + i0).astype(float))
    cover[i0:i1, j0:j1] = block
    return cover


def line_coverage(p0: ArrayLike, p1: ArrayLike, shape: Sequence[int], *, width: float = 1.0
                  ) -> NDArray[np.float64]:
    """Coverage of a line segment drawn `width` pixels wide (a thin rectangle).

    Examples
    --------
    A horizontal line one pixel wide along a pixel centre row covers that row:

    >>> line_coverage([0, 1.5], [3, 1.5], (3, 3))
    array([[0., 0., 0.],
           [1., 1., 1.],
           [0., 0., 0.]])
    """
    a, b = as_finite_array("p0", p0), as_finite_array("p1", p1)
    if a.shape != (2,) or b.shape != (2,):
        raise ValueError(f"p0 and p1 must be points (x, y); got shapes {a.shape}, {b.shape}")
    half = check_positive("width", width) / 2
    direction = b - a
    length = float(np.hypot(*direction))
    if length == 0:
        raise ValueError("p0 and p1 must differ; a line needs a direction")
    n = np.array([-direction[1], direction[0]]) / length * half
    return polygon_coverage(np.array([a + n, b + n, b - n, a - n]), shape)


def coverage_union(alpha1: ArrayLike, alpha2: ArrayLike) -> NDArray[np.float64]:
    """Area averaging: the coverage of two fragments overlapping at random, α₁ + α₂ − α₁α₂.

    Examples
    --------
    >>> coverage_union(0.5, 0.5)
    array(0.75)
    """
    a1, a2 = as_finite_array("alpha1", alpha1), as_finite_array("alpha2", alpha2)
    for name, a in (("alpha1", a1), ("alpha2", a2)):
        if a.size and (a.min() < 0 or a.max() > 1):
            raise ValueError(f"{name} must lie in [0, 1]; got values from {a.min():g} to "
                             f"{a.max():g}")
    return np.asarray(a1 + a2 - a1 * a2)


def _polygons3(polygons: Sequence[ArrayLike] | np.ndarray) -> list[NDArray[np.float64]]:
    if isinstance(polygons, np.ndarray) and polygons.ndim == 3:
        polygons = list(polygons)
    out = []
    for k, poly in enumerate(polygons):
        p = as_finite_array(f"polygons[{k}]", poly, ndim=2)
        if p.shape[0] < 3 or p.shape[1] != 3:
            raise ValueError(f"polygons[{k}] must have shape (K, 3) with K >= 3; got {p.shape}")
        out.append(p)
    return out


def back_to_front(polygons: Sequence[ArrayLike] | np.ndarray) -> NDArray[np.int64]:
    """Return the drawing order that paints far polygons first: by decreasing mean z.

    In OpenGL's normalised device coordinates the eye looks along +z, so a larger z is
    farther. Polygons at equal depth keep their order (a stable sort).

    Parameters
    ----------
    polygons : sequence of (K, 3) array_like
        Each polygon's vertices (polygons may have different K).

    Examples
    --------
    >>> back_to_front([[[0, 0, 0.1], [1, 0, 0.1], [0, 1, 0.1]],
    ...                [[0, 0, 0.9], [1, 0, 0.9], [0, 1, 0.9]]])
    array([1, 0])
    """
    depth = np.array([p[:, 2].mean() for p in _polygons3(polygons)])
    return np.argsort(-depth, kind="stable").astype(np.int64)


def _fragments(poly: NDArray, height: int, width: int) -> tuple[NDArray, NDArray]:
    """Coverage of pixel centres (bool) and the plane's depth there, for one polygon."""
    inside = np.zeros((height, width), bool)
    depth = np.full((height, width), np.inf)
    # Newell's normal: robust for any planar polygon.
    nxt = np.roll(poly, -1, axis=0)
    normal = np.array([np.sum((poly[:, 1] - nxt[:, 1]) * (poly[:, 2] + nxt[:, 2])),
                       np.sum((poly[:, 2] - nxt[:, 2]) * (poly[:, 0] + nxt[:, 0])),
                       np.sum((poly[:, 0] - nxt[:, 0]) * (poly[:, 1] + nxt[:, 1]))])
    if abs(normal[2]) < 1e-12 * max(1.0, float(np.abs(normal).max())):
        return inside, depth  # seen edge-on: covers no pixel centre
    # Only the pixels of the bounding box can be inside.
    j0 = max(int(np.floor((poly[:, 0].min() + 1) / 2 * width)) - 1, 0)
    j1 = min(int(np.ceil((poly[:, 0].max() + 1) / 2 * width)) + 1, width)
    i0 = max(int(np.floor((1 - poly[:, 1].max()) / 2 * height)) - 1, 0)
    i1 = min(int(np.ceil((1 - poly[:, 1].min()) / 2 * height)) + 1, height)
    if j0 >= j1 or i0 >= i1:
        return inside, depth
    x = (np.arange(j0, j1) + 0.5) / width * 2 - 1
    y = 1 - (np.arange(i0, i1) + 0.5) / height * 2
    xx, yy = np.meshgrid(x, y)
    p2 = poly[:, :2] if normal[2] > 0 else poly[::-1, :2]
    box = np.ones(xx.shape, bool)
    for a, b in zip(p2, np.roll(p2, -1, axis=0), strict=True):
        box &= (b[0] - a[0]) * (yy - a[1]) - (b[1] - a[1]) * (xx - a[0]) >= 0
    centre = poly.mean(axis=0)
    inside[i0:i1, j0:j1] = box
    depth[i0:i1, j0:j1] = centre[2] - (normal[0] * (xx - centre[0])
                                       + normal[1] * (yy - centre[1])) / normal[2]
    return inside, depth


def composite_polygons(polygons: Sequence[ArrayLike] | np.ndarray, colors: ArrayLike,
                       shape: Sequence[int],
                       *, background: ArrayLike = (1.0, 1.0, 1.0), mode: str = "sorted"
                       ) -> NDArray[np.float64]:
    """Render convex polygons with straight-alpha colours onto an opaque background.

    ``mode="sorted"`` is the ground truth: at every pixel centre the fragments are sorted
    by depth and composited far to near with *over*. The other modes replay the GPU's
    draw-order pipeline with ``blendFunc(SRC_ALPHA, ONE_MINUS_SRC_ALPHA)``:
    ``"depth test"`` (test and write depth, the lecture's cubet), ``"depth read-only"``
    (opaque polygons first, writing depth; translucent ones tested but not written, the
    slide's ``gl.depthMask(false)``) and ``"no depth test"``.

    Parameters
    ----------
    polygons : sequence of (K, 3) array_like
        Planar convex polygons in normalised device coordinates, in draw order.
    colors : (P, 4) array_like
        One straight RGBA colour per polygon; α = 1 is opaque.
    shape : (int, int)
        ``(height, width)``.
    background : (3,) or (4,) array_like, default: white
        The clear colour. With four components the canvas α is kept too and blended with
        the same factors, as WebGL's ``gl.blendFunc`` does (α' = αs·αs + (1 − αs)·αd):
        the α a page compositor reads (:func:`canvas_on_page`).
    mode : {"sorted", "depth test", "depth read-only", "no depth test"}

    Returns
    -------
    (height, width, 3) or (height, width, 4) ndarray
        Colours in [0, 1], with the canvas α when `background` has four components.

    Examples
    --------
    Blue (nearer) over red over white, either draw order:

    >>> red = [[-1, -1, 0.2], [1, -1, 0.2], [1, 1, 0.2], [-1, 1, 0.2]]
    >>> blue = [[-1, -1, -0.2], [1, -1, -0.2], [1, 1, -0.2], [-1, 1, -0.2]]
    >>> image = composite_polygons([blue, red], [[0, 0, 1, .5], [1, 0, 0, .5]], (1, 1))
    >>> np.round(image[0, 0] * 255)
    array([128.,  64., 191.])

    cubet's canvas α after one and two faces of α 0.5 over an opaque clear colour:

    >>> faces = [red, blue]
    >>> composite_polygons(faces[:1], [[1, 0, 0, .5]], (1, 1), background=(.5, .5, .5, 1))[0, 0]
    array([0.75, 0.25, 0.25, 0.75])
    >>> two = composite_polygons(faces, [[1, 0, 0, .5], [1, 1, 0, .5]], (1, 1),
    ...                          background=(.5, .5, .5, 1))
    >>> float(two[0, 0, 3])
    0.625
    """
    polys = _polygons3(polygons)
    rgba = as_finite_array("colors", colors, ndim=2)
    if rgba.shape != (len(polys), 4):
        raise ValueError(f"colors must have shape ({len(polys)}, 4), one RGBA per polygon; got "
                         f"{rgba.shape}")
    if rgba.size and (rgba.min() < 0 or rgba.max() > 1):
        raise ValueError("colors must lie in [0, 1]")
    check_choice("mode", mode, COMPOSITE_MODES)
    height, width = _shape(shape)
    bg = as_finite_array("background", background)
    if bg.shape not in ((3,), (4,)):
        raise ValueError(f"background must be one RGB or RGBA colour of shape (3,) or (4,); "
                         f"got {bg.shape}")
    channels = bg.shape[0]
    image = np.broadcast_to(bg, (height, width, channels)).copy()
    frags = [_fragments(p, height, width) for p in polys]
    # the colour each polygon blends in: its RGB, and (for the canvas α) its α
    paints = rgba if channels == 4 else rgba[:, :3]

    def paint(k: int, where: NDArray) -> None:
        alpha = rgba[k, 3]
        image[where] = alpha * paints[k] + (1 - alpha) * image[where]

    if mode == "sorted":
        if not frags:
            return image
        depth = np.stack([np.where(inside, z, -np.inf) for inside, z in frags])
        order = np.argsort(-depth, axis=0, kind="stable")       # far first, empty last
        ranked = np.take_along_axis(depth, order, axis=0)
        for layer, k in zip(ranked, order, strict=True):
            valid = np.isfinite(layer)[..., None]
            if not valid.any():
                break              # empty layers come last: nothing more to composite
            src = rgba[k]                                        # (H, W, 4)
            mixed = src[..., 3:] * src[..., :channels] + (1 - src[..., 3:]) * image
            image = np.where(valid, mixed, image)
        return image
    zbuf = np.full((height, width), np.inf)
    passes: list[Sequence[int]] = [range(len(polys))]
    if mode == "depth read-only":
        opaque = [k for k in range(len(polys)) if rgba[k, 3] >= 1.0]
        passes = [opaque, [k for k in range(len(polys)) if k not in opaque]]
    for number, chosen in enumerate(passes):
        for k in chosen:
            inside, z = frags[k]
            where = inside if mode == "no depth test" else inside & (z < zbuf)
            paint(k, where)
            if mode == "depth test" or (mode == "depth read-only" and number == 0):
                zbuf[where] = z[where]
    return image
