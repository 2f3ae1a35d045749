"""bumpMap2's heights: a terrain elevation field (lecture 2), in numpy.

Public through :mod:`labkit.bumpmap`. The lecture's second bump demo replaces the raised
square by terrain elevations. No elevation data ships with the course, so
:func:`terrain_heights` synthesises an island the way terrain generators do: random
phases under a 1/f^β amplitude spectrum (fractal relief), a dome so that it is one
island, and the sea clamped flat at height 0.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from labkit._validation import check_int, check_positive
from labkit.bumpmap.core import encode_normals, height_to_normals

__all__ = ["terrain_heights", "terrain_normal_map"]


def terrain_heights(size: int = 257, *, relief: float = 24.0, seed: int = 3,
                    roughness: float = 2.0) -> NDArray[np.float64]:
    """Return an island's elevations ``(size, size)``, in texel units: 0 at sea, up to `relief`.

    Rows run along +y and columns along +x, as :func:`labkit.bumpmap.height_to_normals`
    reads them; with the default `relief` the steepest slopes are near 60°.

    Parameters
    ----------
    size : int, default: 257
        bumpMap.js's height array is texSize + 1 = 257 a side.
    relief : float, default: 24.0
        The highest peak, in texel widths.
    seed : int, default: 3
    roughness : float, default: 2.0
        The spectral exponent β: larger is smoother.

    Examples
    --------
    >>> d = terrain_heights(65)
    >>> d.shape, float(d.min()), float(d.max())
    ((65, 65), 0.0, 24.0)
    """
    size = check_int("size", size, minimum=8)
    relief = check_positive("relief", relief)
    roughness = check_positive("roughness", roughness)
    rng = np.random.default_rng(check_int("seed", seed, minimum=0))
    frequency = np.hypot(*np.meshgrid(np.fft.fftfreq(size), np.fft.fftfreq(size)))
    frequency[0, 0] = 1.0
    spectrum = frequency ** -roughness * np.exp(2j * np.pi * rng.random((size, size)))
    spectrum[0, 0] = 0.0
    noise = np.fft.ifft2(spectrum).real
    noise = (noise - noise.mean()) / noise.std()
    y, x = np.mgrid[-1:1:size * 1j, -1:1:size * 1j]
    land = 0.6 * noise + 2.2 * (0.65 - np.hypot(x, y))   # one island in the middle
    land = np.maximum(land, 0.0)
    return relief * land / land.max()


@lru_cache(maxsize=2)
def terrain_normal_map(relief: float = 24.0) -> NDArray[np.uint8]:
    """Return the terrain's normal texture, 256×256 RGB8, forward differences as bumpMap.js."""
    heights = terrain_heights(257, relief=relief)
    normals = height_to_normals(heights, difference="forward")
    return encode_normals(normals[:256, :256])
