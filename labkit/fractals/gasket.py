"""The Sierpinski gasket: the chaos game, recursive subdivision and box counting (numpy only).

Public names are re-exported by :mod:`labkit.fractals`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import as_finite_array, check_int

__all__ = [
    "GASKET_START",
    "GASKET_TRIANGLE",
    "box_counting_dimension",
    "box_counts",
    "chaos_game",
    "chaos_game_path",
    "chaos_game_step",
    "gasket_triangles",
]

#: The lecture's triangle, corners (−1, −1), (0, 1), (1, −1).
GASKET_TRIANGLE = np.array([[-1.0, -1.0], [0.0, 1.0], [1.0, -1.0]])
#: The lecture's start point of the chaos game.
GASKET_START = np.array([-0.25, -0.5])


def _triangle(vertices: ArrayLike) -> NDArray[np.float64]:
    v = as_finite_array("vertices", vertices)
    if v.shape != (3, 2):
        raise ValueError(f"vertices must have shape (3, 2); got {v.shape}")
    return v


def chaos_game_step(points: ArrayLike, vertices: ArrayLike, choices: ArrayLike
                    ) -> NDArray[np.float64]:
    """One move of the chaos game: each point goes halfway to its chosen corner.

    Parameters
    ----------
    points : (..., 2) array_like
    vertices : (3, 2) array_like
        The triangle's corners.
    choices : (...) array_like of int
        Which corner (0, 1 or 2) each point moves toward.

    Returns
    -------
    (..., 2) ndarray
        ``(p + vertices[choice]) / 2``.

    Examples
    --------
    >>> chaos_game_step([-0.25, -0.5], GASKET_TRIANGLE, 1)
    array([-0.125,  0.25 ])
    >>> chaos_game_step([[0, 0], [0, 0]], GASKET_TRIANGLE, [0, 2])
    array([[-0.5, -0.5],
           [ 0.5, -0.5]])
    """
    p = as_finite_array("points", points)
    if p.ndim == 0 or p.shape[-1] != 2:
        raise ValueError(f"points must have shape (..., 2); got {p.shape}")
    v = _triangle(vertices)
    c = np.asarray(choices)
    if c.dtype.kind not in "iu":
        raise TypeError(f"choices must be integers 0, 1 or 2; got dtype {c.dtype}")
    if c.size and (c.min() < 0 or c.max() > 2):
        raise ValueError(f"choices must be 0, 1 or 2; got values from {c.min()} to {c.max()}")
    return 0.5 * (p + v[c])


def chaos_game(n: int = 5000, *, vertices: ArrayLike = GASKET_TRIANGLE,
               start: ArrayLike = GASKET_START, seed: int | None = 0) -> NDArray[np.float64]:
    """Draw the lecture's gasket by the chaos game: `n` points, each halfway to a corner.

    Each point lies halfway from the last one to a randomly chosen corner.

    Parameters
    ----------
    n : int, default: 5000
    vertices : (3, 2) array_like, default: GASKET_TRIANGLE
    start : (2,) array_like, default: GASKET_START
    seed : int or None, default: 0
        Seed of the random corners (``None``: fresh randomness).

    Returns
    -------
    (n, 2) ndarray
        The visited points, the first one being a move away from `start`.

    Examples
    --------
    >>> pts = chaos_game(1000)
    >>> pts.shape, bool(np.all(np.abs(pts) <= 1))
    ((1000, 2), True)
    """
    n = check_int("n", n, minimum=0)
    v = _triangle(vertices)
    p = as_finite_array("start", start)
    if p.shape != (2,):
        raise ValueError(f"start must be a point (x, y); got shape {p.shape}")
    choices = np.random.default_rng(seed).integers(0, 3, size=n)
    return chaos_game_path(p, v, choices)


def chaos_game_path(start: ArrayLike, vertices: ArrayLike, choices: ArrayLike
                    ) -> NDArray[np.float64]:
    """Play the chaos game with given corners.

    Point k is halfway from point k − 1 (the first from `start`) to corner ``choices[k]``.

    Parameters
    ----------
    start : (2,) array_like
    vertices : (3, 2) array_like
    choices : (n,) array_like of int in {0, 1, 2}

    Returns
    -------
    (n, 2) ndarray

    Examples
    --------
    >>> chaos_game_path([0.0, 0.0], GASKET_TRIANGLE, [1, 1, 0]).tolist()
    [[0.0, 0.5], [0.0, 0.75], [-0.5, -0.125]]
    """
    v = _triangle(vertices)
    p = as_finite_array("start", start)
    if p.shape != (2,):
        raise ValueError(f"start must be a point (x, y); got shape {p.shape}")
    picks = np.asarray(choices)
    if picks.ndim != 1 or picks.dtype.kind not in "iu" or np.any((picks < 0) | (picks > 2)):
        raise ValueError(f"choices must be a 1-D array of corner indices 0, 1, 2; got "
                         f"{picks.dtype} of shape {picks.shape}")
    n = len(picks)
    # Move k is the affine map p -> a p + b with a = 1/2, b = v/2. The points are the
    # running compositions of these maps, computed for all k at once by doubling:
    # after the step with shift s, (a_k, b_k) composes the moves k-2s+1 .. k.
    a = np.full(n, 0.5)
    b = 0.5 * v[picks]
    shift = 1
    while shift < n:
        a_prev, b_prev = a[:-shift].copy(), b[:-shift].copy()
        b[shift:] += a[shift:, None] * b_prev
        a[shift:] *= a_prev
        shift *= 2
    return a[:, None] * p + b


def gasket_triangles(depth: int, vertices: ArrayLike = GASKET_TRIANGLE
                     ) -> NDArray[np.float64]:
    """Return the triangles left after `depth` rounds of subdivision.

    Each round keeps a triangle's three corner triangles and drops the middle one.

    Returns
    -------
    (3**depth, 3, 2) ndarray

    Examples
    --------
    >>> gasket_triangles(0).shape, gasket_triangles(2).shape
    ((1, 3, 2), (9, 3, 2))
    >>> gasket_triangles(1)[1]                      # the top corner's triangle
    array([[-0.5,  0. ],
           [ 0. ,  1. ],
           [ 0.5,  0. ]])
    """
    depth = check_int("depth", depth, minimum=0, maximum=10)
    triangles = _triangle(vertices)[None]
    for _ in range(depth):
        a, b, c = triangles[:, 0], triangles[:, 1], triangles[:, 2]
        ab, bc, ca = 0.5 * (a + b), 0.5 * (b + c), 0.5 * (c + a)
        triangles = np.stack([np.stack([a, ab, ca], axis=1),
                              np.stack([ab, b, bc], axis=1),
                              np.stack([ca, bc, c], axis=1)], axis=1).reshape(-1, 3, 2)
    return triangles


def box_counts(points: ArrayLike, box_sizes: ArrayLike) -> NDArray[np.int64]:
    """How many boxes of each side length hold at least one of `points`.

    Boxes are aligned to the points' lower-left corner.

    Examples
    --------
    >>> box_counts([[0, 0], [0.1, 0.1], [0.9, 0.9]], [0.5, 2.0])
    array([2, 1])
    """
    p = as_finite_array("points", points, ndim=2)
    if p.shape[1] != 2 or p.shape[0] == 0:
        raise ValueError(f"points must have shape (N, 2) with N >= 1; got {p.shape}")
    sizes = as_finite_array("box_sizes", box_sizes, ndim=1)
    if np.any(sizes <= 0):
        raise ValueError(f"box_sizes must all be > 0; got {sizes.min()}")
    origin = p.min(axis=0)
    counts = []
    for s in sizes:
        cells = np.floor((p - origin) / s).astype(np.int64)
        key = cells[:, 0] * (int(cells[:, 1].max()) + 1) + cells[:, 1]  # one int per box
        counts.append(np.unique(key).size)
    return np.array(counts, dtype=np.int64)


def box_counting_dimension(points: ArrayLike, box_sizes: ArrayLike | None = None) -> float:
    """Estimate the fractal dimension as the slope of log N(s) against log(1/s).

    The gasket's exact value is log 3 / log 2 ≈ 1.585: halving the box size triples
    the number of boxes it needs.

    Parameters
    ----------
    points : (N, 2) array_like
    box_sizes : (K,) array_like, optional
        Default: 2⁻² … 2⁻⁷ of the points' extent.

    Examples
    --------
    >>> d = box_counting_dimension(chaos_game(100_000))
    >>> bool(abs(d - np.log(3) / np.log(2)) < 0.05)
    True
    """
    p = as_finite_array("points", points, ndim=2)
    if box_sizes is None:
        extent = float(np.max(p.max(axis=0) - p.min(axis=0))) if p.size else 1.0
        # A hair wider, so a point on the far edge does not open a box of its own.
        box_sizes = extent * (1 + 1e-9) * 2.0 ** -np.arange(2, 8)
    sizes = as_finite_array("box_sizes", box_sizes, ndim=1)
    if sizes.size < 2:
        raise ValueError(f"box_sizes must hold at least 2 sizes; got {sizes.size}")
    counts = box_counts(p, sizes)
    slope, _ = np.polyfit(np.log(1.0 / sizes), np.log(counts), 1)
    return float(slope)
