"""Values in texels: four scalars to an RGBA texel, a float in four bytes, 8-bit codes.

:func:`pack_rgba` / :func:`unpack_rgba` put four scalars in each float texel (a quarter of
the fragments); :func:`float_to_rgba8` / :func:`rgba8_to_float` carry a float in [0, 1)
through an 8-bit RGBA frame buffer exactly; :func:`to_unorm8` / :func:`from_unorm8` are
what an 8-bit frame buffer does to a value and what reading it back gives.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import as_finite_array

__all__ = ["float_to_rgba8", "from_unorm8", "pack_rgba", "rgba8_to_float", "to_unorm8",
           "unpack_rgba"]


def pack_rgba(values: ArrayLike) -> NDArray[np.float64]:
    """Pack four scalars into each RGBA texel: columns 4k … 4k+3 become texel k's r, g, b, a.

    Parameters
    ----------
    values : (H, W) array_like with W a multiple of 4

    Returns
    -------
    (H, W // 4, 4) ndarray of float64

    Examples
    --------
    >>> pack_rgba(np.arange(8.0).reshape(1, 8))
    array([[[0., 1., 2., 3.],
            [4., 5., 6., 7.]]])
    """
    array = as_finite_array("values", values, ndim=2)
    if array.shape[1] % 4:
        raise ValueError(f"values must have a width that is a multiple of 4 to fill RGBA "
                         f"texels; got shape {array.shape}")
    return array.reshape(array.shape[0], array.shape[1] // 4, 4)


def unpack_rgba(packed: ArrayLike) -> NDArray[np.float64]:
    """Undo :func:`pack_rgba`: ``(H, K, 4)`` texels back to ``(H, 4K)`` scalars.

    Examples
    --------
    >>> unpack_rgba([[[0, 1, 2, 3], [4, 5, 6, 7]]])
    array([[0., 1., 2., 3., 4., 5., 6., 7.]])
    """
    array = as_finite_array("packed", packed, ndim=3)
    if array.shape[2] != 4:
        raise ValueError(f"packed must have shape (H, K, 4), four scalars a texel; got "
                         f"{array.shape}")
    return array.reshape(array.shape[0], 4 * array.shape[1])


def float_to_rgba8(x: ArrayLike) -> NDArray[np.uint8]:
    """Store floats in [0, 1) in the four 8-bit channels of an RGBA8 texel, losslessly.

    The four bytes are the first four base-256 digits of x: ``r = ⌊256x⌋ mod 256``,
    ``g = ⌊256²x⌋ mod 256``, ``b = ⌊256³x⌋ mod 256``, ``a = ⌊256⁴x⌋ mod 256``, the most
    significant first. That is 32 bits of fixed point: every x that is a multiple of
    2⁻³² (float32 values of [2⁻⁸, 1) all are) comes back exactly from
    :func:`rgba8_to_float`; others lose what lies beyond the 32nd bit. An 8-bit frame
    buffer can then carry a GPGPU result to the CPU without the 1/510 rounding.

    Parameters
    ----------
    x : (...) array_like of floats in [0, 1)

    Returns
    -------
    (..., 4) ndarray of uint8

    Examples
    --------
    >>> float_to_rgba8([0.5, 1 / 3]).tolist()
    [[128, 0, 0, 0], [85, 85, 85, 85]]
    """
    values = as_finite_array("x", x)
    if values.size and (values.min() < 0.0 or values.max() >= 1.0):
        raise ValueError(f"x must lie in [0, 1), the range four base-256 digits hold; got "
                         f"values from {values.min()} to {values.max()}")
    # exact in float64: x·2³² < 2³², an integer part the mantissa holds
    fixed = np.floor(np.ldexp(values, 32)).astype(np.uint64)
    shifts = np.array([24, 16, 8, 0], dtype=np.uint64)
    return ((fixed[..., None] >> shifts) & np.uint64(255)).astype(np.uint8)


def rgba8_to_float(rgba: ArrayLike) -> NDArray[np.float64]:
    """Undo :func:`float_to_rgba8`: ``r/256 + g/256² + b/256³ + a/256⁴``.

    Examples
    --------
    >>> rgba8_to_float([[128, 0, 0, 0], [255, 255, 255, 255]]) == [0.5, 1 - 2.0 ** -32]
    array([ True,  True])
    """
    texels = np.asarray(rgba)
    if texels.ndim == 0 or texels.shape[-1] != 4:
        raise ValueError(f"rgba must have shape (..., 4); got {texels.shape}")
    if texels.dtype.kind not in "iu" or (texels.size and (texels.min() < 0
                                                          or texels.max() > 255)):
        raise ValueError(f"rgba must hold bytes, integers 0…255; got {texels.dtype} values")
    weights = 256.0 ** -np.arange(1, 5)
    return texels.astype(np.float64) @ weights


def to_unorm8(values: ArrayLike, low: float, high: float) -> NDArray[np.uint8]:
    """Store `values` as an 8-bit frame buffer does: map [low, high] to 0…255, rounding.

    The round trip through :func:`from_unorm8` is off by at most ``(high − low)/510``.

    Examples
    --------
    >>> to_unorm8([-1.0, 0.0, 1.0], -1.0, 1.0)
    array([  0, 128, 255], dtype=uint8)
    """
    array = as_finite_array("values", values)
    if not high > low:
        raise ValueError(f"high must be greater than low; got low={low!r}, high={high!r}")
    unit = np.clip((array - low) / (high - low), 0.0, 1.0)
    return np.rint(unit * 255.0).astype(np.uint8)


def from_unorm8(codes: ArrayLike, low: float, high: float) -> NDArray[np.float64]:
    """Read 8-bit codes back into [low, high] (the inverse of :func:`to_unorm8`).

    Examples
    --------
    >>> from_unorm8([0, 255], -1.0, 1.0)
    array([-1.,  1.])
    """
    array = np.asarray(codes, dtype=np.float64)
    return low + (high - low) * array / 255.0
