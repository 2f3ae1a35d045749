"""The accumulation buffer in floating point, and the jittered offsets it averages over."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import as_finite_array, check_int
from labkit.imaging.images import _check_image_shape, as_image

__all__ = ["accumulate", "jitter_offsets"]


def accumulate(frames: Sequence[ArrayLike] | ArrayLike,
               weights: ArrayLike | None = None) -> NDArray[np.float64]:
    """Average `frames` as a floating-point accumulation buffer does (weighted or not).

    Parameters
    ----------
    frames : sequence of (H, W[, C]) images, or an (N, H, W[, C]) array
        uint8 frames are read as k/255 before adding, so no 8-bit rounding builds up.
    weights : (N,) array_like, optional
        Non-negative weights, normalised to sum to 1; equal weights by default.

    Returns
    -------
    (H, W[, C]) ndarray of float64

    Examples
    --------
    >>> a = np.zeros((1, 2), np.uint8); b = np.full((1, 2), 255, np.uint8)
    >>> accumulate([a, b])
    array([[0.5, 0.5]])
    >>> accumulate([a, b], weights=[3, 1])
    array([[0.25, 0.25]])
    """
    if isinstance(frames, np.ndarray) and frames.ndim in (3, 4):
        frames = list(frames)
    if not isinstance(frames, (list, tuple)) or not frames:
        raise ValueError("frames must be a non-empty sequence of images; got "
                         f"{type(frames).__name__}")
    # The equal mean of 8-bit renders (what a scene accumulates) adds them as integers:
    # converting each to float first would cost more than reading the renders back.
    rendered = weights is None and all(
        isinstance(f, np.ndarray) and f.dtype == np.uint8 and f.ndim in (2, 3) for f in frames)
    if rendered:
        _check_image_shape("frames[0]", frames[0].shape)  # any uint8 value is in range
        images = list(frames)
    else:
        images = [as_image(f"frames[{i}]", f) for i, f in enumerate(frames)]
    for i, image in enumerate(images[1:], start=1):
        if image.shape != images[0].shape:
            raise ValueError(f"frames must all have one shape; frames[0] is {images[0].shape}"
                             f" but frames[{i}] is {image.shape}")
    if rendered:
        return np.asarray(np.sum(images, axis=0, dtype=np.uint32) / (255.0 * len(images)))
    if weights is None:
        w = np.full(len(images), 1.0 / len(images))
    else:
        w = as_finite_array("weights", weights, ndim=1)
        if w.shape[0] != len(images):
            raise ValueError(f"weights must have one entry per frame ({len(images)}); got "
                             f"{w.shape[0]}")
        if np.any(w < 0) or w.sum() <= 0:
            raise ValueError("weights must be non-negative with a positive sum; got "
                             f"{w.tolist()}")
        w = w / w.sum()
    total = np.zeros_like(images[0])
    for weight, image in zip(w, images, strict=True):
        total += weight * image
    return total


def jitter_offsets(samples: int, *, seed: int = 0) -> NDArray[np.float64]:
    """Return sub-pixel offsets for jittered antialiasing, stratified over the pixel.

    One random point in each cell of a ⌈√n⌉ × ⌈√n⌉ grid over the pixel, in pixels, each
    in [−½, ½).

    Returns
    -------
    (samples, 2) ndarray of float64
        ``(dx, dy)``; a single sample is the pixel centre (0, 0).

    Examples
    --------
    >>> jitter_offsets(1)
    array([[0., 0.]])
    >>> o = jitter_offsets(16)
    >>> o.shape, bool(np.all(np.abs(o) <= 0.5))
    ((16, 2), True)
    """
    samples = check_int("samples", samples, minimum=1)
    if samples == 1:
        return np.zeros((1, 2))
    rng = np.random.default_rng(check_int("seed", seed))
    side = int(np.ceil(np.sqrt(samples)))
    cells = np.array([(i, j) for j in range(side) for i in range(side)], dtype=float)
    chosen = cells[np.sort(rng.permutation(len(cells))[:samples])]
    return (chosen + rng.random((samples, 2))) / side - 0.5
