"""The slide's "add n images divided by n" in a fixed-point frame buffer, and its error.

:func:`accumulate` rounds every write to a `bits`-bit buffer as the GPU does;
:func:`accumulation_error` measures what that rounding costs against floats.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import as_finite_array, check_int

__all__ = ["accumulate", "accumulation_error", "quantize"]

def quantize(x: ArrayLike, bits: int = 8) -> NDArray[np.float64]:
    """Round values in [0, 1] to the nearest of the ``2**bits`` levels a buffer stores.

    Examples
    --------
    >>> quantize([0.0, 0.3, 1.0]) * 255
    array([  0.,  77., 255.])
    """
    levels = 2 ** check_int("bits", bits, minimum=1, maximum=24) - 1
    return np.round(np.clip(as_finite_array("x", x), 0.0, 1.0) * levels) / levels


def accumulate(images: ArrayLike, *, bits: int | None = 8) -> NDArray[np.float64]:
    """Average n images the slide's way: divide each by n, add with ``blendFunc(ONE, ONE)``.

    Every write to a `bits`-bit frame buffer rounds: each image divided by n is stored
    rounded, and so is each sum. ``bits=None`` adds in floating point (the exact mean).

    Parameters
    ----------
    images : (n, ...) array_like
        n images of any shape, values in [0, 1].

    Returns
    -------
    (...) ndarray
        The accumulated average.

    Examples
    --------
    Four images of value 1/255 average to 1/255, but each divided by 4 rounds to 0:

    >>> float(accumulate(np.full((4, 1), 1 / 255))[0] * 255)
    0.0
    >>> round(float(accumulate(np.full((4, 1), 1 / 255), bits=None)[0] * 255), 6)
    1.0
    """
    stack = as_finite_array("images", images)
    if stack.ndim < 1 or stack.shape[0] < 1:
        raise ValueError(f"images must have shape (n, ...) with n >= 1; got {stack.shape}")
    if stack.size and (stack.min() < 0 or stack.max() > 1):
        raise ValueError("images must lie in [0, 1]; got values from "
                         f"{stack.min():g} to {stack.max():g}")
    n = stack.shape[0]
    store = (lambda v: np.clip(v, 0.0, 1.0)) if bits is None else (lambda v: quantize(v, bits))
    total = np.zeros(stack.shape[1:])
    for image in stack:
        total = store(total + store(image / n))
    return total


def accumulation_error(n: int, *, size: int = 64, seed: int = 0) -> float:
    """Mean error, in 8-bit levels, of :func:`accumulate` in 8 bits against floats.

    The inputs are `n` random 8-bit images of ``size × size`` pixels.

    Examples
    --------
    >>> accumulation_error(1)
    0.0
    >>> accumulation_error(64) > accumulation_error(4)
    True
    """
    n = check_int("n", n, minimum=1)
    size = check_int("size", size, minimum=1)
    rng = np.random.default_rng(seed)
    images = rng.integers(0, 256, size=(n, size, size)) / 255.0
    exact = images.mean(axis=0)
    return float(np.mean(np.abs(accumulate(images, bits=8) - exact)) * 255.0)
