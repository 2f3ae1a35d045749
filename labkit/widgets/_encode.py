"""Encode live-view frames for the browser.

JPEG is the default: a live view sends a frame per slider move, and JPEG encodes several
times faster than PNG and is smaller (``benchmarks/bench_foundation.py`` times both);
PNG is there for a frame that must arrive exact.
"""

from __future__ import annotations

import io

import numpy as np

__all__ = ["encode"]


def encode(image: np.ndarray, *, format: str = "jpeg", quality: int = 85) -> bytes:
    r"""Encode an ``(H, W, 3)`` uint8 frame as JPEG or PNG bytes.

    Parameters
    ----------
    image : (H, W, 3) or (H, W, 4) uint8 array
        The frame; JPEG drops an alpha channel.
    format : {"jpeg", "png"}, default: "jpeg"
        The encoding; PNG at the fastest compression level, since a frame is sent once.
    quality : int, default: 85
        JPEG's quality (1-95).

    Examples
    --------
    >>> encode(np.zeros((4, 4, 3), np.uint8))[:2] == b"\xff\xd8"
    True
    """
    from PIL import Image

    buffer = io.BytesIO()
    if format == "jpeg":
        Image.fromarray(image[..., :3]).save(buffer, format="JPEG", quality=quality)
    elif format == "png":
        Image.fromarray(image).save(buffer, format="PNG", compress_level=1)
    else:
        raise ValueError(f"format must be 'jpeg' or 'png'; got {format!r}")
    return buffer.getvalue()
