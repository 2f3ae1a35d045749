"""The escape iteration a few iterations at a time, for a picture that refines as it runs.

:class:`EscapeRun` holds every point still inside the disc of radius 2 and advances them
all by as many iterations as asked, so a live view can show the picture so far between
two steps. Run to the end, it gives exactly what :func:`labkit.fractals.escape` gives:
each point meets the same float64 operations in the same order.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import check_int
from labkit.fractals.escape_time import _TILE, Escape, _step, grid

__all__ = ["EscapeRun"]


class EscapeRun:
    """The Mandelbrot iteration over a ``width × height`` grid, advanced in steps.

    Parameters
    ----------
    width, height, center, size, max_iter
        As for :func:`labkit.fractals.escape`.

    Examples
    --------
    >>> from labkit.fractals import escape
    >>> run = EscapeRun(8, 6, center=(-0.5, 0), size=3, max_iter=50)
    >>> while not run.done:
    ...     run.advance(7)
    >>> whole = escape(8, 6, center=(-0.5, 0), size=3, max_iter=50)
    >>> bool((run.result().counts == whole.counts).all())
    True
    """

    def __init__(self, width: int, height: int, *, center: ArrayLike = (-0.5, 0.0),
                 size: float = 3.0, max_iter: int = 100) -> None:
        self.max_iter = check_int("max_iter", max_iter, minimum=1)
        x, y = grid(width, height, center=center, size=size)
        self.shape = (y.size, x.size)
        cr = np.broadcast_to(x, self.shape).ravel()
        ci = np.broadcast_to(y[:, None], self.shape).ravel()
        self.counts = np.full(cr.size, self.max_iter, dtype=np.int64)
        self.magnitude2 = np.zeros(cr.size)
        self._tiles = [_Tile(cr[s:s + _TILE], ci[s:s + _TILE], s)
                       for s in range(0, cr.size, _TILE)]
        #: Iterations done so far.
        self.iterations = 0

    @property
    def done(self) -> bool:
        """Whether every point has escaped or run all `max_iter` iterations."""
        return self.iterations >= self.max_iter or not self._tiles

    def advance(self, iterations: int) -> None:
        """Run up to `iterations` more iterations of every live point."""
        iterations = check_int("iterations", iterations, minimum=0)
        stop = min(self.iterations + iterations, self.max_iter)
        for tile in self._tiles:
            tile.advance(self.iterations, stop, self.counts, self.magnitude2)
        self._tiles = [tile for tile in self._tiles if tile.index.size]
        self.iterations = stop
        if self.iterations >= self.max_iter:
            for tile in self._tiles:
                tile.finish(self.magnitude2)
            self._tiles = []

    def result(self) -> Escape:
        """Return the counts and ``|z|²`` so far, ``(height, width)`` each.

        Points still live count as inside (``max_iter``), with their current ``|z|²``.
        """
        magnitude2 = self.magnitude2.copy()
        for tile in self._tiles:
            tile.finish(magnitude2)
        counts: NDArray[np.int64] = self.counts.reshape(self.shape).copy()
        return Escape(counts, magnitude2.reshape(self.shape))


class _Tile:
    """Hold one cache-sized tile of points, iterated as ``labkit.fractals.escape_time`` does.

    The same in-place operations; escaped points are parked at z = c = 0 until they are
    many.
    """

    def __init__(self, cr: NDArray, ci: NDArray, offset: int) -> None:
        self.cr, self.ci = cr.copy(), ci.copy()
        self.zr, self.zi = np.zeros_like(self.cr), np.zeros_like(self.ci)
        self.index = np.arange(offset, offset + cr.size)
        self.live = np.ones(cr.size, dtype=bool)
        self.dead = 0

    def advance(self, first: int, stop: int, counts: NDArray, magnitude2: NDArray) -> None:
        zr, zi, cr, ci = self.zr, self.zi, self.cr, self.ci
        zr2, zi2, m = np.empty_like(zr), np.empty_like(zr), np.empty_like(zr)
        for k in range(first, stop):
            out = _step(zr, zi, cr, ci, zr2, zi2, m)
            if out.any():
                counts[self.index[out]] = k
                magnitude2[self.index[out]] = m[out]
                zr[out] = zi[out] = cr[out] = ci[out] = 0.0
                self.live &= ~out
                self.dead += int(np.count_nonzero(out))
                if not self.live.any():
                    self.index = self.index[:0]
                    return
                if 4 * self.dead > self.live.size:
                    keep = self.live
                    self.index, zr, zi, cr, ci = (self.index[keep], zr[keep], zi[keep],
                                                  cr[keep], ci[keep])
                    self.zr, self.zi, self.cr, self.ci = zr, zi, cr, ci
                    self.live = np.ones(self.index.size, dtype=bool)
                    zr2, zi2, m = np.empty_like(zr), np.empty_like(zr), np.empty_like(zr)
                    self.dead = 0

    def finish(self, magnitude2: NDArray) -> None:
        """Write ``|z|²`` of the points still live (they count as inside)."""
        live = self.live
        magnitude2[self.index[live]] = self.zr[live] * self.zr[live] + self.zi[live] * self.zi[live]
