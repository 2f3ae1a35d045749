"""The lecture's bump-map demo traced in numpy: the CPU reference the GPU render must match.

``bumpMap.js`` draws one unit square in the y = 0 plane, seen from (2, 2, 2) looking at
(0.5, 0, 0.5) through ``ortho(±0.75, ±0.75, ±5.5)``, shaded per fragment with
``0.7 · max(N_tex · L, 0)`` where L points from the fragment to a light circling at
(5.5 sin θ, 2, 5.5 cos θ). This module casts one ray per pixel centre, samples the normal
texture as the GPU does (nearest texel), and shades it the same way.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit import bumpmap
from labkit._validation import as_vectors, check_int, check_shape

__all__ = ["EYE", "FOCAL_POINT", "HALF_HEIGHT", "KD", "SQUARE_CORNERS", "SQUARE_FRAME",
           "SQUARE_TCOORDS", "UP", "light_position", "shade_square", "square_hit"]

EYE = (2.0, 2.0, 2.0)
FOCAL_POINT = (0.5, 0.0, 0.5)
UP = (0.0, 1.0, 0.0)
HALF_HEIGHT = 0.75  # ortho(-0.75, 0.75, -0.75, 0.75, -5.5, 5.5)
KD = 0.7  # white light times 0.7 grey material

#: The square's corners and texture coordinates (s, t) = (x, 1 − z): s runs along the
#: tangent T = +x and t along the bitangent B = N × T = −z, as the demo's frame says.
SQUARE_CORNERS = ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (1.0, 0.0, 1.0), (0.0, 0.0, 1.0))
SQUARE_TCOORDS = tuple((x, 1.0 - z) for x, _, z in SQUARE_CORNERS)
#: Rows T, B, N of the square's tangent space.
SQUARE_FRAME = bumpmap.tangent_frame([1.0, 0.0, 0.0], [0.0, 0.0, -1.0])


def light_position(theta: float, radius: float = 5.5, height: float = 2.0
                   ) -> NDArray[np.float64]:
    """The demo's light at angle `theta` (radians): (r sin θ, 2, r cos θ).

    Examples
    --------
    >>> light_position(0.0)
    array([0. , 2. , 5.5])
    """
    return np.array([radius * np.sin(theta), height, radius * np.cos(theta)])


def _camera_basis() -> tuple[NDArray, NDArray, NDArray]:
    eye, focal, up = (np.asarray(v, float) for v in (EYE, FOCAL_POINT, UP))
    forward = (focal - eye) / np.linalg.norm(focal - eye)
    right = np.cross(forward, up)
    right /= np.linalg.norm(right)
    return forward, right, np.cross(right, forward)


def square_hit(size: int = 512) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Where each pixel centre's ray meets the plane y = 0, and whether inside the square.

    Returns
    -------
    points : (size, size, 3) ndarray
        World points, top image row first.
    inside : (size, size) ndarray of bool

    Examples
    --------
    >>> points, inside = square_hit(64)
    >>> bool(inside[32, 32]), bool(inside[0, 0])
    (True, False)
    """
    size = check_int("size", size, minimum=2)
    forward, right, up = _camera_basis()
    ndc = (np.arange(size) + 0.5) / size * 2 - 1
    x = ndc[None, :, None] * HALF_HEIGHT
    y = -ndc[:, None, None] * HALF_HEIGHT  # top row first
    origin = np.asarray(EYE) + x * right + y * up
    t = -origin[..., 1] / forward[1]
    points = origin + t[..., None] * forward
    inside = (points[..., 0] >= 0) & (points[..., 0] <= 1) & (points[..., 2] >= 0) & (
        points[..., 2] <= 1)
    return points, inside


def shade_square(normal_rgb: ArrayLike, light: ArrayLike, *, size: int = 512,
                 background: float = 1.0, ambient: float = 0.0) -> NDArray[np.uint8]:
    """The demo's frame computed on the CPU: ``(size, size, 3)`` uint8 grey.

    Parameters
    ----------
    normal_rgb : (H, W, 3) uint8 array_like
        The normal texture, row 0 at t = 0.
    light : (3,) array_like
        The light's world position.
    size : int, default: 512
    background : float, default: 1.0
        Grey outside the square (white).
    ambient : float, default: 0.0
        Added to the diffuse grey, clamped to 1 (bumpMap has none, bumpMap2 0.2).

    Examples
    --------
    >>> flat = np.full((4, 4, 3), (128, 128, 255), np.uint8)
    >>> image = shade_square(flat, light_position(0.0), size=32)
    >>> image.shape, int(image[0, 0, 0]), 50 < int(image[16, 16, 0]) < 80
    ((32, 32, 3), 255, True)
    """
    rgb = np.asarray(normal_rgb)
    check_shape("normal_rgb", rgb, (None, None, 3))
    light = as_vectors("light", light)
    points, inside = square_hit(size)
    height, width = rgb.shape[:2]
    s = points[..., 0]
    t = 1.0 - points[..., 2]
    col = np.clip((s * width).astype(int), 0, width - 1)
    row = np.clip((t * height).astype(int), 0, height - 1)
    normals = bumpmap.decode_normals(rgb)[row, col]
    to_light = light - points
    L = np.einsum("ij,...j->...i", SQUARE_FRAME, to_light)
    grey = np.minimum(ambient + bumpmap.diffuse_tangent_space(normals, L, kd=KD), 1.0)
    grey = np.where(inside, grey, background)
    value = np.round(255 * grey).astype(np.uint8)
    return np.repeat(value[..., None], 3, axis=-1)
