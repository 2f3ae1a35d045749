"""Colouring escape counts: the lecture's two formulas, a smooth escape time, grey (numpy only).

Re-exported by :mod:`labkit.fractals`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import as_finite_array, check_choice, check_int

__all__ = ["COLOURINGS", "colourize"]

#: The colourings :func:`colourize` knows: the lecture's two, a smooth one, plain grey.
COLOURINGS = ("mandelbrot2", "mandelbrot1", "smooth", "grey")


def colourize(counts: ArrayLike, magnitude2: ArrayLike | None = None, *,
              colouring: str = "mandelbrot2", max_iter: int | None = None
              ) -> NDArray[np.uint8]:
    """Colour counts (and final ``|z|²``) as an RGB image, element by element.

    ``"mandelbrot2"`` (the lecture's shader): ``v = min(|z|², 1)``, ``r = v``,
    ``g = ½ sin(3πv) + 1``, ``b = ½ cos(19πv) + 1``, clamped to [0, 1] as the GPU does.
    ``"mandelbrot1"`` (the lecture's JS loop): ``(v, ½(sin(vπ/180) + 1), 1 − v)``.
    Both colour by magnitude, so every escaped point gets the same colour.
    ``"smooth"``: the continuous escape time ``n + 1 − log₂ log₂ |z|`` on a palette,
    black inside. ``"grey"``: ``counts / max_iter``.

    Parameters
    ----------
    counts : (H, W) array_like of int
    magnitude2 : (H, W) array_like, optional
        Needed by the lecture and smooth colourings.
    colouring : {"mandelbrot2", "mandelbrot1", "smooth", "grey"}
    max_iter : int, optional
        Needed by "smooth" and "grey" (what count means "inside").

    Returns
    -------
    (H, W, 3) ndarray of uint8
        In the same row order as `counts` (flip rows to show y up).

    Examples
    --------
    >>> colourize([[0]], [[9.0]])             # escaped: v = 1 → (1, 1, 0.5)
    array([[[255, 255, 128]]], dtype=uint8)
    >>> colourize([[3]], [[5.0]], colouring="grey", max_iter=6)
    array([[[128, 128, 128]]], dtype=uint8)
    """
    check_choice("colouring", colouring, COLOURINGS)
    counts = as_finite_array("counts", counts)
    steps = 0  # the count that means "inside", which "smooth" and "grey" read
    if colouring in ("smooth", "grey"):
        if max_iter is None:
            raise ValueError(f"max_iter must be given for colouring {colouring!r}; got None")
        steps = check_int("max_iter", max_iter, minimum=1)
    if colouring == "grey":
        grey = np.clip(counts / steps, 0.0, 1.0)
        return _to_uint8(np.stack([grey] * 3, axis=-1))
    if magnitude2 is None:
        raise ValueError(f"magnitude2 must be given for colouring {colouring!r}; got None")
    m = as_finite_array("magnitude2", magnitude2)
    if m.shape != counts.shape:
        raise ValueError(f"magnitude2 must have the shape of counts {counts.shape}; got "
                         f"{m.shape}")
    if colouring == "smooth":
        return _to_uint8(_smooth_palette(counts, m, steps))
    v = np.minimum(m, 1.0)
    if colouring == "mandelbrot2":
        rgb = [v, 0.5 * np.sin(3.0 * np.pi * v) + 1.0, 0.5 * np.cos(19.0 * np.pi * v) + 1.0]
    else:
        rgb = [v, 0.5 * (np.sin(v * np.pi / 180.0) + 1.0), 1.0 - v]
    return _to_uint8(np.stack(rgb, axis=-1))


def _smooth_palette(counts: NDArray, magnitude2: NDArray, max_iter: int) -> NDArray:
    inside = counts >= max_iter
    # The escaping iterate is number count+1 and |z| > 2, so log2(log2 |z|) > 0.
    modulus = np.sqrt(np.maximum(magnitude2, 4.0 + 1e-12))
    nu = counts + 1.0 - np.log2(np.log2(modulus))
    t = np.sqrt(np.clip(nu / max_iter, 0.0, 1.0))
    # A cosine palette: dark blue → white → orange, repeating gently with t.
    phase = 2.0 * np.pi * (3.0 * t[..., None] + np.array([0.60, 0.45, 0.25]))
    rgb = (0.5 + 0.5 * np.cos(phase)) * np.clip(8.0 * t, 0.0, 1.0)[..., None]
    rgb[inside] = 0.0
    return rgb


def _to_uint8(rgb: NDArray) -> NDArray[np.uint8]:
    return np.round(np.clip(rgb, 0.0, 1.0) * 255.0).astype(np.uint8)
