"""Weighted blended order-independent transparency (McGuire & Bavoil 2013), in numpy.

Public through :mod:`labkit.blending`. The GPU version draws every translucent fragment
once, in any order, into two floating-point targets with additive and multiplicative
blending; this is the same arithmetic per pixel, the twin the GPU version is checked
against. Like the GPU version it is an *approximation* of the sorted result: exact for
one layer, close when the weights separate the layers, off by a few levels otherwise.

The paper: M. McGuire and L. Bavoil, "Weighted Blended Order-Independent
Transparency", Journal of Computer Graphics Techniques 2(2), 2013: the accumulation
``Σ w·α·C`` and ``Σ w·α`` (blend ONE, ONE), the revealage ``Π (1 − α)`` (blend ZERO,
ONE_MINUS_SRC_COLOR), the resolve ``C = (Σ w α C / Σ w α)(1 − Π) + background · Π``,
and their weight (10), ``w = α · clamp(3·10³ (1 − d)³, 10⁻², 3·10³)`` of the window
depth d.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import as_finite_array
from labkit.blending.raster import _fragments, _polygons3, _shape

__all__ = ["oit_weight", "weighted_blended_oit"]


def oit_weight(depth: ArrayLike, alpha: ArrayLike) -> NDArray[np.float64]:
    """McGuire and Bavoil's weight (10): ``α · clamp(3000 (1 − d)³, 0.01, 3000)``.

    `depth` is the window depth d in [0, 1] (0 at the near plane): nearer fragments
    weigh more, so they dominate the average colour as they would dominate *over*.

    Examples
    --------
    >>> oit_weight([0.0, 0.5, 1.0], 0.5)
    array([1.5e+03, 1.875e+02, 5.0e-03])
    """
    d = as_finite_array("depth", depth)
    a = as_finite_array("alpha", alpha)
    return a * np.clip(3.0e3 * (1.0 - d) ** 3, 1.0e-2, 3.0e3)


def weighted_blended_oit(polygons: Sequence[ArrayLike] | np.ndarray, colors: ArrayLike,
                         shape: Sequence[int], *, background: ArrayLike = (1.0, 1.0, 1.0),
                         depth_range: tuple[float, float] = (-1.0, 1.0)
                         ) -> NDArray[np.float64]:
    """Render polygons with weighted blended OIT: ``(height, width, 3)`` floats in [0, 1].

    Opaque polygons (α = 1) are drawn first with the depth test, as the GPU does; every
    translucent fragment in front of them then adds to the two sums, in any order.

    Parameters
    ----------
    polygons, colors, shape, background
        As :func:`labkit.blending.composite_polygons`.
    depth_range : (float, float), default: (-1, 1)
        The normalised-device z that maps to window depth 0 and 1 (GL's default is
        (−1, 1)); the weight reads the window depth.

    Examples
    --------
    Blue (nearer) over red over white: the sorted answer is (128, 64, 191). The weights
    favour the nearer blue (324 against 96) but do not let it hide the red as *over*
    does, so red comes out too strong:

    >>> red = [[-1, -1, 0.2], [1, -1, 0.2], [1, 1, 0.2], [-1, 1, 0.2]]
    >>> blue = [[-1, -1, -0.2], [1, -1, -0.2], [1, 1, -0.2], [-1, 1, -0.2]]
    >>> image = weighted_blended_oit([red, blue], [[1, 0, 0, .5], [0, 0, 1, .5]], (1, 1))
    >>> np.round(image[0, 0] * 255)
    array([107.,  64., 211.])
    """
    from labkit.blending.raster import composite_polygons

    polys = _polygons3(polygons)
    rgba = as_finite_array("colors", colors, ndim=2)
    if rgba.shape != (len(polys), 4):
        raise ValueError(f"colors must have shape ({len(polys)}, 4), one RGBA per polygon; got "
                         f"{rgba.shape}")
    height, width = _shape(shape)
    near, far = (float(v) for v in depth_range)
    if not far > near:
        raise ValueError(f"depth_range must be (near, far) with far > near; got {depth_range!r}")
    opaque = rgba[:, 3] >= 1.0
    # the opaque layer and its depth, as the depth test leaves them
    base = composite_polygons([p for p, o in zip(polys, opaque, strict=True) if o],
                              rgba[opaque], (height, width), background=background,
                              mode="depth test")
    zbuf = np.full((height, width), np.inf)
    for k in np.flatnonzero(opaque):
        inside, z = _fragments(polys[k], height, width)
        zbuf = np.where(inside, np.minimum(zbuf, z), zbuf)
    accum = np.zeros((height, width, 4))
    revealage = np.ones((height, width))
    for k in np.flatnonzero(~opaque):
        inside, z = _fragments(polys[k], height, width)
        where = inside & (z < zbuf)
        alpha = rgba[k, 3]
        w = oit_weight(np.clip((z[where] - near) / (far - near), 0.0, 1.0), alpha)
        accum[where, :3] += (w * alpha)[:, None] * rgba[k, :3]
        accum[where, 3] += w * alpha
        revealage[where] *= 1.0 - alpha
    average = accum[..., :3] / np.maximum(accum[..., 3:], 1.0e-5)
    return np.clip(average * (1.0 - revealage[..., None]) + base * revealage[..., None], 0, 1)
