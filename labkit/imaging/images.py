"""Images as lecture 4's functions read them: checked, scaled, and shifted as a texture is sampled.

Images are ``(H, W)`` or ``(H, W, C)`` arrays, row 0 on top. Integer images are read as
8-bit (or 16-bit for ``uint16``) and scaled to [0, 1]; floats are used as they are.
Samples outside the image repeat the edge, as a texture with ``CLAMP_TO_EDGE`` does.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import as_finite_array, check_int

__all__ = ["as_image", "shift"]


def as_image(name: str, img: ArrayLike) -> NDArray[np.float64]:
    """Check an image and return it as float64: ``(H, W)`` or ``(H, W, C)`` with C ≤ 4.

    ``uint8`` and other integer images must hold values in [0, 255] and are divided by
    255; ``uint16`` images are divided by 65535; booleans become 0 and 1; floats must be
    finite and are not rescaled.

    Examples
    --------
    >>> as_image("img", np.array([[0, 255]], dtype=np.uint8))
    array([[0., 1.]])
    >>> as_image("img", [[0, 300]])
    Traceback (most recent call last):
    ...
    ValueError: img is an integer image, so its values must lie in [0, 255]; got values ...
    >>> as_image("img", np.zeros(5))
    Traceback (most recent call last):
    ...
    ValueError: img must be 2-D or 3-D; got a 1-D array of shape (5,)
    """
    raw = np.asarray(img)
    if raw.dtype == object or raw.dtype.kind not in "biuf":
        raise TypeError(f"{name} must be a numeric image array; got dtype {raw.dtype}")
    image = as_finite_array(name, raw, ndim=(2, 3))
    _check_image_shape(name, image.shape)
    if raw.dtype.kind in "iu":
        top = 65535 if raw.dtype == np.uint16 else 255
        low, high = int(raw.min()), int(raw.max())
        if low < 0 or high > top:
            raise ValueError(f"{name} is an integer image, so its values must lie in [0, {top}]; "
                             f"got values from {low} to {high}")
        image = image / top
    return image


def _check_image_shape(name: str, shape: tuple[int, ...]) -> None:
    """Check a 2-D or 3-D image's shape: 1 to 4 channels, at least one pixel."""
    if len(shape) == 3 and not 1 <= shape[2] <= 4:
        raise ValueError(f"{name} must have 1 to 4 channels (H, W, C); got shape {shape}")
    if min(shape[:2]) < 1:
        raise ValueError(f"{name} must have at least one pixel; got shape {shape}")


def shift(img: ArrayLike, dx: int, dy: int) -> NDArray[np.float64]:
    """Return the image seen `dx` pixels to the right and `dy` pixels down.

    ``out[r, c] = img[r + dy, c + dx]``, repeating the edge outside (a clamped texture
    look-up).

    Examples
    --------
    >>> shift(np.array([[1.0, 2.0, 3.0]]), 1, 0)
    array([[2., 3., 3.]])
    >>> shift(np.array([[1.0, 2.0, 3.0]]), -1, 0)
    array([[1., 1., 2.]])
    """
    image = as_image("img", img)
    dx, dy = check_int("dx", dx), check_int("dy", dy)
    h, w = image.shape[:2]
    rows = np.clip(np.arange(h) + dy, 0, h - 1)
    cols = np.clip(np.arange(w) + dx, 0, w - 1)
    return image[rows][:, cols]


def _shifts(image: NDArray[np.floating], reach: int) -> dict[tuple[int, int], NDArray]:
    """All shifted copies within `reach`, keyed by (dx, dy), from one padded array."""
    pad = [(reach, reach), (reach, reach)] + [(0, 0)] * (image.ndim - 2)
    padded = np.pad(image, pad, mode="edge")
    h, w = image.shape[:2]
    return {(dx, dy): padded[reach + dy:reach + dy + h, reach + dx:reach + dx + w]
            for dy in range(-reach, reach + 1) for dx in range(-reach, reach + 1)}
