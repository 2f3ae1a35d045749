"""The small amount of shading math that ``00_getting_started`` uses (numpy only)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import as_vectors

__all__ = ["lambert"]


def lambert(N: ArrayLike, L: ArrayLike) -> NDArray[np.float64]:
    """Lambert's diffuse term ``max(N·L, 0)`` for unit normals and light directions.

    Parameters
    ----------
    N : (..., 3) array_like
        Unit surface normals.
    L : (..., 3) array_like
        Unit vectors from the surface toward the light.

    Returns
    -------
    (...) ndarray
        The diffuse factor in [0, 1].

    Examples
    --------
    >>> float(lambert([0, 0, 1], [0, 0, 1]))
    1.0
    >>> lambert([[0, 0, 1], [0, 1, 0]], [0, 0, -1])
    array([0., 0.])
    """
    N = as_vectors("N", N, unit=True)
    L = as_vectors("L", L, unit=True)
    return np.maximum(np.sum(N * L, axis=-1), 0.0)
