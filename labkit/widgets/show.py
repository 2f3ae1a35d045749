"""``show`` and ``difference``: pictures in a notebook that read without a kernel.

``show(a, b, captions=["GPU", "numpy"])`` lays images side by side, each under its
caption, and returns a :class:`Picture`. A picture is a plain PNG in the notebook's
output (``image/png``), so GitHub, nbviewer and an exported HTML page show it as
the notebook's author saw it; no widget state is needed.

Row order: numpy images have row 0 on top, as an image file does; ``y_up=True`` is for
arrays whose rows run along +y (height maps, escape counts, frames read from GL in
its own order), which are flipped so that +y points up on the page.
"""

from __future__ import annotations

import base64
import io
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import check_int, check_positive

__all__ = ["Picture", "difference", "show"]

def _as_rgb(name: str, image: ArrayLike) -> NDArray[np.uint8]:
    """Convert one panel to ``(H, W, 3)`` uint8, naming `name` in any error.

    Grey is repeated, alpha dropped, booleans become 0 or 255, floats in [0, 1] are
    scaled to 0..255 (values outside are clipped).
    """
    array = np.asarray(image)
    if array.dtype == bool:
        array = array.astype(np.uint8) * 255
    if array.ndim == 3 and array.shape[2] == 1:
        array = array[..., 0]
    if array.ndim not in (2, 3) or (array.ndim == 3 and array.shape[2] not in (3, 4)):
        raise ValueError(f"{name} must be an (H, W), (H, W, 3) or (H, W, 4) image; got shape "
                         f"{array.shape}")
    if array.shape[0] == 0 or array.shape[1] == 0:
        raise ValueError(f"{name} must have at least one pixel; got shape {array.shape}")
    if array.dtype.kind not in "uif":
        raise TypeError(f"{name} must hold numbers; got dtype {array.dtype}")
    if array.dtype != np.uint8:
        values = array.astype(np.float64)
        bad = int(np.count_nonzero(~np.isfinite(values)))
        if bad:
            raise ValueError(f"{name} must contain only finite values; got {bad} NaN or "
                             "infinite entries")
        if array.dtype.kind == "f":
            values = 255.0 * values
        array = np.rint(np.clip(values, 0, 255)).astype(np.uint8)
    if array.ndim == 2:
        array = np.repeat(array[..., None], 3, axis=2)
    return np.ascontiguousarray(array[..., :3])


def _scaled(image: NDArray[np.uint8], height: int) -> NDArray[np.uint8]:
    from PIL import Image

    if image.shape[0] == height:
        return image
    width = max(1, round(image.shape[1] * height / image.shape[0]))
    # Enlarging keeps texels as blocks (a 2×2 texture should look like one); shrinking
    # averages.
    method = (Image.Resampling.NEAREST if height > image.shape[0]
              else Image.Resampling.LANCZOS)
    return np.asarray(Image.fromarray(image).resize((width, height), method))


class Picture:
    """Images side by side with captions, as one ``(H, W, 3)`` uint8 array.

    In a notebook it shows as a PNG; ``np.asarray(picture)`` is its pixels and
    :meth:`save` writes it to a file.
    """

    def __init__(self, pixels: NDArray[np.uint8], captions: Sequence[str]) -> None:
        self.pixels = pixels
        self.captions = list(captions)

    def __array__(self, dtype: Any = None, copy: Any = None) -> NDArray:
        """Return the pixels, so that numpy functions take a picture as an image."""
        return self.pixels if dtype is None else self.pixels.astype(dtype)

    @property
    def shape(self) -> tuple[int, ...]:
        """The pixels' shape, ``(H, W, 3)``."""
        return self.pixels.shape

    def png(self) -> bytes:
        """Encode the picture as PNG (optimised: a notebook keeps it in its file)."""
        from PIL import Image

        buffer = io.BytesIO()
        Image.fromarray(self.pixels).save(buffer, format="PNG", optimize=True)
        return buffer.getvalue()

    def save(self, path: str | Path) -> Path:
        """Write the picture as a PNG file; returns the path."""
        path = Path(path)
        path.write_bytes(self.png())
        return path

    def _repr_mimebundle_(self, **_: Any) -> dict[str, str]:
        return {"image/png": base64.b64encode(self.png()).decode("ascii"),
                "text/plain": repr(self)}

    def __repr__(self) -> str:
        """Name the picture's size and captions, as a notebook shows it without images."""
        height, width = self.pixels.shape[:2]
        named = f": {' | '.join(self.captions)}" if any(self.captions) else ""
        return f"<Picture {width}×{height}{named}>"


def show(*images: ArrayLike, captions: Sequence[str] | None = None, y_up: bool = False,
         height: int | None = None, gap: int = 8, font_size: int = 14) -> Picture:
    """Lay images side by side, each under its caption, as a :class:`Picture`.

    Parameters
    ----------
    *images : (H, W) or (H, W, 3|4) arrays
        uint8 (0..255), floats in [0, 1] (clipped) or booleans; alpha is not shown.
    captions : sequence of str, optional
        One caption per image, drawn above it.
    y_up : bool, default: False
        The arrays' rows run along +y (row 0 at the bottom); they are flipped for the page.
    height : int, optional
        Scale every panel to this height in pixels (nearest texels when enlarging);
        by default panels keep their size and shorter ones are padded with white.
    gap : int, default: 8
        White pixels between panels.
    font_size : int, default: 14
        The captions' size in pixels.

    Examples
    --------
    >>> ramp = np.linspace(0, 1, 64).reshape(8, 8)
    >>> picture = show(ramp, ramp > 0.5, captions=["ramp", "> ½"], height=64)
    >>> picture.shape
    (86, 136, 3)
    >>> show(ramp, captions=["a", "b"])
    Traceback (most recent call last):
    ...
    ValueError: captions must have one entry per image (1); got 2
    """
    if not images:
        raise TypeError("show() needs at least one image")
    panels = [_as_rgb(f"images[{i}]" if len(images) > 1 else "image", image)
              for i, image in enumerate(images)]
    if captions is None:
        captions = [""] * len(panels)
    elif isinstance(captions, str):
        raise TypeError(f"captions must be a sequence of strings, one per image; got the "
                        f"string {captions!r} (write captions=[{captions!r}])")
    captions = [str(c) for c in captions]
    if len(captions) != len(panels):
        raise ValueError(f"captions must have one entry per image ({len(panels)}); got "
                         f"{len(captions)}")
    gap = check_int("gap", gap, minimum=0)
    if y_up:
        panels = [p[::-1] for p in panels]
    if height is not None:
        height = check_int("height", height, minimum=1)
        panels = [_scaled(p, height) for p in panels]
    from labkit.render.gallery import side_by_side

    return Picture(side_by_side(panels, captions, gap=gap,
                                font_size=int(check_positive("font_size", font_size))), captions)


def difference(a: ArrayLike, b: ArrayLike, *, tolerance: int = 8
               ) -> tuple[NDArray[np.uint8], float]:
    """Mark where two images differ, and the fraction of pixels that agree.

    The picture is red where any channel differs by more than `tolerance` (out of 255)
    and light grey elsewhere, so a student sees at once where an answer is off.

    Parameters
    ----------
    a, b : (H, W) or (H, W, 3|4) arrays of one shape
        uint8, or floats in [0, 1].
    tolerance : int, default: 8
        The largest difference in a channel (0..255) that still agrees: JPEG and
        rounding leave a few levels either way.

    Returns
    -------
    picture : (H, W, 3) uint8 array
        Red where the images differ, light grey where they agree.
    agree : float
        The fraction of pixels that agree, in [0, 1].

    Examples
    --------
    >>> a = np.zeros((2, 2, 3), np.uint8); b = a.copy(); b[0, 0] = 200
    >>> picture, agree = difference(a, b)
    >>> agree, picture[0, 0].tolist(), picture[1, 1].tolist()
    (0.75, [220, 30, 30], [235, 235, 235])
    """
    first, second = _as_rgb("a", a), _as_rgb("b", b)
    if first.shape != second.shape:
        raise ValueError(f"a and b must have one shape; got {np.shape(a)} and {np.shape(b)}")
    tolerance = check_int("tolerance", tolerance, minimum=0)
    off = np.abs(first.astype(np.int16) - second.astype(np.int16)).max(axis=-1) > tolerance
    out = np.full(first.shape, 235, np.uint8)
    out[off] = (220, 30, 30)
    return out, float(1.0 - off.mean())
