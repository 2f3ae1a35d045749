"""Lecture 1's environment maps, generated (nothing is downloaded) and cached.

* :func:`six_colour_faces` — the lecture's room: six 1×1 faces, +X red, −X green,
  +Y blue, −Y cyan, +Z yellow, −Z magenta.
* :func:`room_faces` — the same colours, lighter, with a grid and each face's name, so
  orientation can be read off a render. The names read the right way round from inside
  the room (in a skybox); in a mirror they read reversed, as in real life.
* :func:`latlong_sky` — a latitude–longitude sky and ground with a compass ring.

All return uint8 arrays in the conventions of :mod:`labkit.envmap`.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from labkit.envmap.core import CUBE_FACES
from labkit.envmap.maps import latlong_direction

__all__ = ["FACE_COLOURS", "latlong_sky", "room_faces", "six_colour_faces"]

#: The lecture's wall colours in GL face order (+x, −x, +y, −y, +z, −z).
FACE_COLOURS = ((255, 0, 0), (0, 255, 0), (0, 0, 255), (0, 255, 255), (255, 255, 0),
                (255, 0, 255))


def six_colour_faces() -> NDArray[np.uint8]:
    """Return the lecture's cube map: ``(6, 1, 1, 3)`` uint8, one texel a face.

    Examples
    --------
    >>> six_colour_faces()[4, 0, 0].tolist()       # +z is yellow
    [255, 255, 0]
    """
    return np.array(FACE_COLOURS, dtype=np.uint8).reshape(6, 1, 1, 3)


@lru_cache(maxsize=4)
def _room(size: int) -> NDArray[np.uint8]:
    from PIL import Image, ImageDraw, ImageFont

    font = ImageFont.load_default(size=max(8, size // 4))
    small = ImageFont.load_default(size=max(6, size // 12))
    faces = []
    for name, colour in zip(CUBE_FACES, FACE_COLOURS, strict=True):
        light = tuple(int(0.55 * c + 0.45 * 255) for c in colour)
        dark = tuple(int(0.45 * c) for c in colour)
        image = Image.new("RGB", (size, size), light)
        draw = ImageDraw.Draw(image)
        step = max(2, size // 8)
        for k in range(0, size + 1, step):
            draw.line([(k, 0), (k, size)], fill=dark, width=max(1, size // 128))
            draw.line([(0, k), (size, k)], fill=dark, width=max(1, size // 128))
        draw.rectangle([0, 0, size - 1, size - 1], outline=(40, 40, 40), width=max(1, size // 64))
        label = name.upper()
        draw.text((size / 2, size / 2), label, fill=(20, 20, 20), font=font, anchor="mm")
        draw.text((size / 2, size / 8), "up", fill=(20, 20, 20), font=small, anchor="mm")
        # Stored faces are seen from outside the cube; mirror them so that text reads
        # correctly from inside, which is how a skybox shows them.
        faces.append(np.asarray(image)[:, ::-1])
    stacked = np.stack(faces)  # on the four walls row 0 (t = 0) is the +y edge: "up"
    stacked.setflags(write=False)
    return stacked


def room_faces(size: int = 128) -> NDArray[np.uint8]:
    """Return a labelled room: ``(6, size, size, 3)`` uint8, grid lines and face names.

    Examples
    --------
    >>> faces = room_faces(32)
    >>> faces.shape, faces.dtype.name
    ((6, 32, 32, 3), 'uint8')
    """
    if not isinstance(size, int) or size < 8:
        raise ValueError(f"size must be an integer >= 8; got {size!r}")
    return _room(size).copy()


@lru_cache(maxsize=4)
def _sky(height: int) -> NDArray[np.uint8]:
    v, u = np.meshgrid((np.arange(height) + 0.5) / height,
                       (np.arange(2 * height) + 0.5) / (2 * height), indexing="ij")
    direction = latlong_direction(u, v)
    up = direction[..., 1]
    sky = np.stack([0.45 + 0.35 * (1 - up), 0.65 + 0.25 * (1 - up), np.ones_like(up)], -1)
    ground = np.stack([0.45 + 0.1 * up, 0.35 + 0.1 * up, 0.2 + 0.05 * up], -1)
    image = np.where(up[..., None] >= 0, sky, ground)
    # A ring of coloured posts on the horizon at the compass points of the room's walls.
    longitude = 2 * np.pi * (u - 0.5)
    for angle, colour in ((0.0, FACE_COLOURS[5]), (np.pi / 2, FACE_COLOURS[0]),
                          (np.pi, FACE_COLOURS[4]), (-np.pi / 2, FACE_COLOURS[1])):
        distance = np.abs(np.angle(np.exp(1j * (longitude - angle))))
        post = (distance < 0.12) & (np.abs(up) < 0.25)
        image[post] = np.array(colour) / 255.0
    # Latitude lines every 30°.
    latitude = np.degrees(np.arcsin(np.clip(up, -1, 1)))
    image[np.abs(latitude - 30 * np.round(latitude / 30)) < 0.6] *= 0.7
    out = np.clip(np.rint(255 * image), 0, 255).astype(np.uint8)
    out.setflags(write=False)
    return out


def latlong_sky(height: int = 256) -> NDArray[np.uint8]:
    """Return a latitude–longitude sky: ``(height, 2·height, 3)`` uint8.

    Blue sky above the horizon, brown ground below, coloured posts on the horizon in the
    directions of the room's walls (−z magenta straight ahead in the middle column).

    Examples
    --------
    >>> sky = latlong_sky(32)
    >>> sky.shape, bool(sky[0, 0, 2] > sky[-1, 0, 2])
    ((32, 64, 3), True)
    """
    if not isinstance(height, int) or height < 8:
        raise ValueError(f"height must be an integer >= 8; got {height!r}")
    return _sky(height).copy()
