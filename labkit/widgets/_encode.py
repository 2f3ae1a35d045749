"""Encoding frames for the browser: JPEG by default (3 ms at 800², PNG costs 26 ms)."""

from __future__ import annotations

import io

import numpy as np

__all__ = ["encode"]


def encode(image: np.ndarray, *, format: str = "jpeg", quality: int = 85) -> bytes:
    """Encode an ``(H, W, 3)`` uint8 frame as JPEG or PNG bytes.

    Examples
    --------
    >>> encode(np.zeros((4, 4, 3), np.uint8))[:2] == b"\\xff\\xd8"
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
