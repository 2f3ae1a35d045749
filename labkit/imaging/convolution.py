"""Filtering by a kernel two ways: as a sum of shifted, scaled copies and directly.

:func:`convolve_by_shifts` is the lecture's "multirendering" view of a filter, one render
of the image a kernel entry summed in an accumulation buffer; :func:`convolve` computes
the same correlation window by window, and the two agree.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import as_finite_array
from labkit.imaging.images import _shifts, as_image

__all__ = ["convolve", "convolve_by_shifts"]


def _check_kernel(kernel: ArrayLike) -> NDArray[np.float64]:
    k = as_finite_array("kernel", kernel, ndim=2)
    if k.shape[0] % 2 == 0 or k.shape[1] % 2 == 0:
        raise ValueError(f"kernel must have odd height and width so it has a centre; got "
                         f"shape {k.shape}")
    return k


def convolve_by_shifts(img: ArrayLike, kernel: ArrayLike) -> NDArray[np.float64]:
    """Filter by adding shifted, scaled copies: ``Σ k[i, j] · shift(img, j − cx, i − cy)``.

    This is the lecture's multirendering view of a filter: each kernel entry is one
    render of the image moved by a texel and weighted, summed in an accumulation
    buffer. `kernel` is applied as a correlation (not flipped), as a fragment shader
    that reads ``texture(x + dx, y + dy)`` with weight ``k`` does.

    Parameters
    ----------
    img : (H, W) or (H, W, C) array_like
    kernel : (KH, KW) array_like with odd KH and KW

    Examples
    --------
    >>> convolve_by_shifts(np.array([[0.0, 1.0, 0.0]]), [[1, 2, 3]])
    array([[3., 2., 1.]])
    """
    image = as_image("img", img)
    k = _check_kernel(kernel)
    cy, cx = k.shape[0] // 2, k.shape[1] // 2
    copies = _shifts(image, max(cx, cy))
    out = np.zeros_like(image)
    for (i, j), weight in np.ndenumerate(k):
        if weight != 0.0:
            out += weight * copies[(j - cx, i - cy)]
    return out


def convolve(img: ArrayLike, kernel: ArrayLike) -> NDArray[np.float64]:
    """Filter directly: each output pixel is the kernel's dot product with its window.

    The edge is repeated, as in :func:`convolve_by_shifts`, which this equals.

    Examples
    --------
    >>> img = np.random.default_rng(0).random((6, 5))
    >>> k = [[0, 1, 0], [1, -4, 1], [0, 1, 0]]
    >>> bool(np.allclose(convolve(img, k), convolve_by_shifts(img, k)))
    True
    """
    image = as_image("img", img)
    k = _check_kernel(kernel)
    cy, cx = k.shape[0] // 2, k.shape[1] // 2
    pad = [(cy, cy), (cx, cx)] + [(0, 0)] * (image.ndim - 2)
    windows = np.lib.stride_tricks.sliding_window_view(np.pad(image, pad, mode="edge"),
                                                       k.shape, axis=(0, 1))
    return np.einsum("...ij,ij->...", windows, k)
