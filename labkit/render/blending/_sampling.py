"""The coverage of a convex polygon estimated from n × n points a pixel: the antialias
comparison's first picture of the exact coverage during a drag."""

from __future__ import annotations

import numpy as np

__all__ = ["sampled_coverage"]


def sampled_coverage(corners: np.ndarray, shape: tuple[int, int], n: int) -> np.ndarray:
    """The fraction of `n` × `n` points a pixel inside the convex polygon `corners`
    (pixel coordinates, either winding), ``(H, W)``: within 1/n of the exact coverage
    where an edge crosses a pixel (a row of n points falls one side or the other),
    exact elsewhere. Only the pixels an edge crosses are sampled: a pixel whose four
    corners are inside is inside, one with its corners beyond an edge outside.

    Examples
    --------
    >>> sampled_coverage(np.array([[0, 0], [1.5, 0], [1.5, 1], [0, 1]]), (1, 2), 4)
    array([[1. , 0.5]])
    """
    height, width = shape
    x0, y0 = np.floor(np.clip(corners.min(axis=0), 0, [width, height])).astype(int)
    x1, y1 = np.ceil(np.clip(corners.max(axis=0), 0, [width, height])).astype(int)
    edges = np.roll(corners, -1, axis=0) - corners
    sign = np.sign(edges[0, 0] * edges[1, 1] - edges[0, 1] * edges[1, 0])

    def sides(xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
        """Each edge's side of the points (xs, ys), ``(edges, *shape)``: ≥ 0 inside."""
        return np.stack([sign * (edge[0] * (ys - corner[1]) - edge[1] * (xs - corner[0]))
                         for corner, edge in zip(corners, edges, strict=True)])

    grid = sides(np.arange(x0, x1 + 1.0)[None, :], np.arange(y0, y1 + 1.0)[:, None])
    at_corners = np.stack([grid[:, :-1, :-1], grid[:, 1:, :-1], grid[:, :-1, 1:],
                           grid[:, 1:, 1:]])
    block = np.all(at_corners >= 0, axis=(0, 1)).astype(float)
    i, j = np.nonzero((block == 0) & ~np.any(np.all(at_corners <= 0, axis=0), axis=0))
    offsets = (np.arange(n) + 0.5) / n
    inside = np.all(sides((x0 + j[:, None] + offsets)[:, None, :],
                          (y0 + i[:, None] + offsets)[:, :, None]) >= 0, axis=0)
    block[i, j] = inside.mean(axis=(1, 2))
    covered = np.zeros(shape)
    covered[y0:y1, x0:x1] = block
    return covered
