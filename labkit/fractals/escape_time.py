"""Escape counts (lecture 5): the Mandelbrot set three ways and Julia sets, in numpy.

The Mandelbrot iteration is ``z ← z² + c`` from ``z = 0``; a point escapes once
``|z|² > 4`` (``|z| > 2``), after which the sequence is known to diverge. Every function
here returns *escape counts*: the number of iterations a point survived before the one
that left the disc of radius 2, or ``max_iter`` for a point that never left it.

The grid is the lecture's: column ``i`` of a ``width``-wide image samples
``x = cx + size·(i/(width−1) − ½)`` and row ``j`` samples
``y = cy + size·(height/width)·(j/(height−1) − ½)``, so rows run along +y (row 0 is
the bottom of the picture; flip it with ``counts[::-1]`` to show it).

``method="glsl"`` runs the same iteration in a VTK fragment shader in float32; it is
imported only when asked for, so ``import labkit.fractals`` needs nothing but numpy.
The colourings live in :mod:`labkit.fractals.colouring`, the gasket's chaos game,
subdivision and box counting in :mod:`labkit.fractals.gasket`; both are re-exported
here.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import as_finite_array, check_choice, check_int, check_positive

__all__ = [
    "METHODS",
    "Escape",
    "complex_square",
    "escape",
    "escape_count",
    "grid",
    "julia",
    "mandelbrot",
    "mandelbrot_numpy",
]

#: The ways :func:`mandelbrot` can compute the counts.
METHODS = ("python", "numpy", "glsl")
_DTYPES = ("float64", "float32")
_TILE = 16384  # points per numpy tile: a tile's arrays stay in the CPU cache


class Escape(NamedTuple):
    """What the iteration leaves at each pixel, both arrays ``(height, width)``.

    ``counts`` are the escape counts; ``magnitude2`` is ``|z|²`` where the iteration
    stopped (the first value above 4 for escaping points, ``|z_max_iter|²`` otherwise),
    which is what the lecture's colourings read.
    """

    counts: NDArray[np.int64]
    magnitude2: NDArray[np.float64]


def complex_square(x: ArrayLike, y: ArrayLike) -> tuple[NDArray, NDArray]:
    """Square the complex number ``x + jy`` with real arithmetic only, as the slides do.

    ``(x + jy)² = x² − y² + j·2xy``.

    Parameters
    ----------
    x, y : array_like
        Real and imaginary parts (broadcast together).

    Returns
    -------
    (real, imag) : tuple of ndarray

    Examples
    --------
    >>> complex_square(0.0, 1.0)          # j² = −1
    (np.float64(-1.0), np.float64(0.0))
    >>> complex_square([1, 2], [1, 0])
    (array([0., 4.]), array([2., 0.]))
    """
    x = as_finite_array("x", x)
    y = as_finite_array("y", y)
    return x * x - y * y, 2.0 * x * y


def escape_count(cx: float, cy: float, max_iter: int = 100) -> int:
    """Escape count of one point ``c = cx + j·cy`` (the lecture's inner loop).

    Examples
    --------
    >>> escape_count(0.0, 0.0)            # the origin never escapes
    100
    >>> escape_count(1.0, 0.0)            # 1, 2, 5: |5|² > 4 on the third iteration
    2
    >>> escape_count(3.0, 0.0, max_iter=10)
    0
    """
    cx = float(as_finite_array("cx", cx, ndim=0))
    cy = float(as_finite_array("cy", cy, ndim=0))
    max_iter = check_int("max_iter", max_iter, minimum=1)
    return _escape_python_point(cx, cy, max_iter)[0]


def _escape_python_point(cx: float, cy: float, max_iter: int,
                         zx: float = 0.0, zy: float = 0.0) -> tuple[int, float]:
    v = zx * zx + zy * zy
    for k in range(max_iter):
        zx, zy = zx * zx - zy * zy + cx, 2.0 * zx * zy + cy
        v = zx * zx + zy * zy
        if v > 4.0:  # |z| > 2: the sequence diverges
            return k, v
    return max_iter, v


def grid(width: int, height: int, *, center: ArrayLike = (-0.5, 0.0), size: float = 3.0,
         dtype: str = "float64") -> tuple[NDArray, NDArray]:
    """Return the sample points of a ``width × height`` image: 1-D x (columns), y (rows).

    Examples
    --------
    >>> x, y = grid(3, 3, center=(0, 0), size=2)
    >>> x, y
    (array([-1.,  0.,  1.]), array([-1.,  0.,  1.]))
    >>> grid(4, 2, center=(0, 0), size=4)[1]          # y spans size·height/width = 2
    array([-1.,  1.])
    """
    width, height, (cx, cy), size = _check_view(width, height, center, size)
    check_choice("dtype", dtype, _DTYPES)
    x = cx + size * (np.arange(width) / (width - 1) - 0.5)
    y = cy + size * (height / width) * (np.arange(height) / (height - 1) - 0.5)
    return x.astype(dtype), y.astype(dtype)


def _check_view(width: int, height: int, center: ArrayLike, size: float
                ) -> tuple[int, int, tuple[float, float], float]:
    width = check_int("width", width, minimum=2)
    height = check_int("height", height, minimum=2)
    c = as_finite_array("center", center)
    if c.shape != (2,):
        raise ValueError(f"center must be a pair (cx, cy); got shape {c.shape}")
    size = check_positive("size", size)
    return width, height, (float(c[0]), float(c[1])), size


def escape(width: int, height: int, *, center: ArrayLike = (-0.5, 0.0), size: float = 3.0,
           max_iter: int = 100, dtype: str = "float64", julia_c: ArrayLike | None = None,
           rows: slice = slice(None), columns: slice = slice(None)) -> Escape:
    """Return the escape counts and final ``|z|²`` over the grid, vectorised with numpy.

    Points are iterated in cache-sized tiles, and a tile drops the points that have
    escaped, so the work follows the points still alive.

    Parameters
    ----------
    width, height : int
        Image size in pixels, each at least 2.
    center : (cx, cy), default: (-0.5, 0.0)
    size : float, default: 3.0
        Width of the view in the complex plane.
    max_iter : int, default: 100
    dtype : {"float64", "float32"}, default: "float64"
        ``"float32"`` mimics the shader's precision on the CPU.
    julia_c : (re, im), optional
        Iterate the Julia set of this ``c`` instead: ``z₀`` is the pixel, ``c`` fixed.
    rows, columns : slice, default: all
        Only these rows and columns of the grid (a band, every 4th point, …): each
        point's result is the one the whole grid gives it, so a picture can be computed
        a part at a time.

    Returns
    -------
    Escape
        ``counts`` (int64) and ``magnitude2`` (float64), both ``(height, width)``.

    Examples
    --------
    >>> e = escape(3, 3, center=(0, 0), size=4, max_iter=20)
    >>> e.counts                          # x = -2, 0, 2 (columns) on y = -2, 0, 2 (rows)
    array([[ 0,  1,  0],
           [20, 20,  1],
           [ 0,  1,  0]])
    >>> float(e.magnitude2[1, 2])         # c = 2: z = 2, 6, so |z|² = 36 at the stop
    36.0
    >>> escape(3, 3, center=(0, 0), size=4, max_iter=20, rows=slice(1, 2)).counts
    array([[20, 20,  1]])
    """
    max_iter = check_int("max_iter", max_iter, minimum=1)
    x, y = grid(width, height, center=center, size=size, dtype=dtype)
    for name, part in (("rows", rows), ("columns", columns)):
        if not isinstance(part, slice):
            raise TypeError(f"{name} must be a slice; got {type(part).__name__}")
    x, y = x[columns], y[rows]
    real = np.broadcast_to(x, (y.size, x.size)).ravel()
    imag = np.broadcast_to(y[:, None], (y.size, x.size)).ravel()
    if julia_c is None:
        zr0 = zi0 = None
        cr, ci = real, imag
    else:
        jc = as_finite_array("julia_c", julia_c)
        if jc.shape != (2,):
            raise ValueError(f"julia_c must be a pair (re, im); got shape {jc.shape}")
        zr0, zi0 = real, imag
        cr = np.full_like(real, jc[0])
        ci = np.full_like(real, jc[1])
    counts = np.empty(real.size, dtype=np.int64)
    magnitude2 = np.empty(real.size, dtype=np.float64)
    for start in range(0, real.size, _TILE):
        tile = slice(start, start + _TILE)
        counts[tile], magnitude2[tile] = _escape_tile(
            cr[tile], ci[tile], max_iter,
            None if zr0 is None else zr0[tile], None if zi0 is None else zi0[tile])
    shape = (y.size, x.size)
    return Escape(counts.reshape(shape), magnitude2.reshape(shape))


def _step(zr: NDArray, zi: NDArray, cr: NDArray, ci: NDArray, zr2: NDArray, zi2: NDArray,
          m: NDArray) -> NDArray[np.bool_]:
    """Iterate z ← z² + c once in place, `m` ← |z|², and return where |z|² > 4.

    `zr2` and `zi2` are scratch space.
    """
    np.multiply(zr, zr, out=zr2)
    np.multiply(zi, zi, out=zi2)
    zi *= zr
    zi *= 2.0
    zi += ci
    np.subtract(zr2, zi2, out=zr)
    zr += cr
    np.multiply(zr, zr, out=zr2)
    np.multiply(zi, zi, out=zi2)
    np.add(zr2, zi2, out=m)
    return m > 4.0


def _escape_tile(cr: NDArray, ci: NDArray, max_iter: int, zr0: NDArray | None,
                 zi0: NDArray | None) -> tuple[NDArray, NDArray]:
    n = cr.size
    counts = np.full(n, max_iter, dtype=np.int64)
    magnitude2 = np.zeros(n, dtype=np.float64)
    index = np.arange(n)                # where each live point goes in the output
    cr, ci = cr.copy(), ci.copy()
    zr = np.zeros_like(cr) if zr0 is None else zr0.copy()
    zi = np.zeros_like(ci) if zi0 is None else zi0.copy()
    live = np.ones(n, dtype=bool)
    zr2, zi2, m = np.empty_like(zr), np.empty_like(zr), np.empty_like(zr)
    m[:] = zr * zr + zi * zi
    dead = 0
    for k in range(max_iter):
        out = _step(zr, zi, cr, ci, zr2, zi2, m)
        if out.any():
            counts[index[out]] = k
            magnitude2[index[out]] = m[out]
            # Park escaped points at z = c = 0, a fixed point, so they cannot overflow.
            zr[out] = zi[out] = cr[out] = ci[out] = 0.0
            live &= ~out
            dead += int(np.count_nonzero(out))
            if not live.any():
                return counts, magnitude2
            if 4 * dead > live.size:   # drop the parked points once they are many
                keep = live
                index, zr, zi, cr, ci = index[keep], zr[keep], zi[keep], cr[keep], ci[keep]
                live = np.ones(index.size, dtype=bool)
                zr2, zi2, m = np.empty_like(zr), np.empty_like(zr), np.empty_like(zr)
                dead = 0
    if max_iter:
        np.add(zr * zr, zi * zi, out=m)
    magnitude2[index[live]] = m[live]
    return counts, magnitude2


def _escape_python(width: int, height: int, center: ArrayLike, size: float,
                   max_iter: int) -> Escape:
    """Run the lecture's loop: one pixel at a time, plain Python floats."""
    width, height, (cx, cy), size = _check_view(width, height, center, size)
    counts = np.empty((height, width), dtype=np.int64)
    magnitude2 = np.empty((height, width), dtype=np.float64)
    size_y = size * height / width
    for j in range(height):
        y = cy + size_y * (j / (height - 1) - 0.5)
        for i in range(width):
            x = cx + size * (i / (width - 1) - 0.5)
            counts[j, i], magnitude2[j, i] = _escape_python_point(x, y, max_iter)
    return Escape(counts, magnitude2)


def mandelbrot(width: int, height: int, *, center: ArrayLike = (-0.5, 0.0), size: float = 3.0,
               max_iter: int = 100, method: str = "numpy") -> NDArray[np.int64]:
    """Escape counts of the Mandelbrot set over a ``width × height`` grid.

    Parameters
    ----------
    width, height : int
        Image size in pixels, each at least 2.
    center : (cx, cy), default: (-0.5, 0.0)
        Centre of the view in the complex plane.
    size : float, default: 3.0
        Width of the view; its height is ``size·height/width``.
    max_iter : int, default: 100
        Iterations before a point is taken to be in the set.
    method : {"python", "numpy", "glsl"}, default: "numpy"
        ``"python"``: the lecture's per-pixel loop (slow by design). ``"numpy"``:
        vectorised in float64 — the path for deep zooms. ``"glsl"``: a VTK fragment
        shader in float32, rendered off screen in a window reused between calls.

    Returns
    -------
    (height, width) ndarray of int64
        Counts in ``[0, max_iter]``; ``max_iter`` for points that never escaped.
        Row ``j`` is the ``j``-th y from the bottom.

    Examples
    --------
    >>> mandelbrot(5, 3, max_iter=50)     # x = -2 … 1, y = -0.9, 0, 0.9
    array([[ 0,  2,  3,  3,  1],
           [50, 50, 50, 50,  2],
           [ 0,  2,  3,  3,  1]])
    >>> bool(np.array_equal(mandelbrot(5, 3, method="python"), mandelbrot(5, 3)))
    True
    >>> mandelbrot(5, 3, method="cuda")
    Traceback (most recent call last):
    ...
    ValueError: method must be one of 'python', 'numpy', 'glsl'; got 'cuda'
    """
    check_choice("method", method, METHODS)
    max_iter = check_int("max_iter", max_iter, minimum=1)
    width, height, center, size = _check_view(width, height, center, size)
    if method == "python":
        return _escape_python(width, height, center, size, max_iter).counts
    if method == "numpy":
        return escape(width, height, center=center, size=size, max_iter=max_iter).counts
    # The one call from a lecture package into the render layer: the contract's
    # method="glsl". VTK loads only now, and labkit.render.fractals.gpu imports nothing
    # from this package (it gets the view checked), so no import goes back.
    from labkit.render.fractals.gpu import gpu_escape_counts

    return gpu_escape_counts(width, height, center=center, size=size, max_iter=max_iter)


def mandelbrot_numpy(width: int, height: int, center: ArrayLike = (-0.5, 0.0),
                     size: float = 3.0, max_iter: int = 100) -> NDArray[np.int64]:
    """Return the vectorised counts (the ``fractals.mandelbrot_numpy`` exercise's reference).

    Examples
    --------
    >>> mandelbrot_numpy(3, 3, (0, 0), 4, 20)
    array([[ 0,  1,  0],
           [20, 20,  1],
           [ 0,  1,  0]])
    """
    return mandelbrot(width, height, center=center, size=size, max_iter=max_iter,
                      method="numpy")


def julia(width: int, height: int, c: ArrayLike, *, center: ArrayLike = (0.0, 0.0),
          size: float = 3.0, max_iter: int = 100) -> NDArray[np.int64]:
    """Escape counts of the Julia set of `c`: ``z₀`` is the pixel, ``z ← z² + c``.

    Examples
    --------
    >>> julia(3, 3, (0, 0), size=2, max_iter=10)[1]   # c = 0: the unit disc stays
    array([10, 10, 10])
    """
    return escape(width, height, center=center, size=size, max_iter=max_iter,
                  julia_c=c).counts
