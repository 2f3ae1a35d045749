"""The lecture's bump-map demo square traced in numpy: the CPU twin the GPU render must match.

``bumpMap.js`` draws one unit square in the y = 0 plane, seen from (2, 2, 2) looking at
(0.5, 0, 0.5) through ``ortho(±0.75, ±0.75, ±5.5)``, shaded per fragment with
``0.7 · max(N_tex · L, 0)`` where L points from the fragment to a light circling at
(5.5 sin θ, 2, 5.5 cos θ). This module casts one ray per pixel centre, samples the normal
texture as the GPU does (nearest texel), and shades it the same way.
"""

from __future__ import annotations

from functools import lru_cache
from typing import TypedDict

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import as_vectors, check_int, check_shape
from labkit.bumpmap.core import (
    decode_normals,
    diffuse_tangent_space,
    encode_normals,
    height_to_normals,
    square_heights,
)
from labkit.bumpmap.surfaces import tangent_frame

__all__ = ["EYE", "FOCAL_POINT", "HALF_HEIGHT", "KD", "LECTURE_CAMERA", "RADIANS_PER_FRAME",
           "SQUARE_CORNERS", "SQUARE_FRAME", "SQUARE_TCOORDS", "UP", "coded_normal_map",
           "light_position", "shade_square", "square_hit", "square_normal_map"]

EYE = (2.0, 2.0, 2.0)
FOCAL_POINT = (0.5, 0.0, 0.5)
UP = (0.0, 1.0, 0.0)
HALF_HEIGHT = 0.75  # ortho(-0.75, 0.75, -0.75, 0.75, -5.5, 5.5)
KD = 0.7  # white light times 0.7 grey material
RADIANS_PER_FRAME = 0.01  # bumpMap.js: light angle 0.01 t, t += 1 a frame


class _Camera(TypedDict):
    """The keyword arguments of :func:`labkit.render.plotter.place_camera` for a camera."""

    eye: tuple[float, float, float]
    target: tuple[float, float, float]
    up: tuple[float, float, float]
    ortho: float
    clipping: tuple[float, float]


#: The demo's camera as :func:`labkit.render.plotter.place_camera` takes it: lookAt(EYE,
#: FOCAL_POINT, UP) with ortho(±HALF_HEIGHT). The square lies well inside ortho's ±5.5
#: depth range; VTK needs a positive near plane.
LECTURE_CAMERA: _Camera = {
    "eye": EYE, "target": FOCAL_POINT, "up": UP, "ortho": HALF_HEIGHT,
    "clipping": (0.01, 5.5 + float(np.linalg.norm(np.subtract(EYE, FOCAL_POINT))))}

#: The square's corners and texture coordinates (s, t) = (x, 1 − z): s runs along the
#: tangent T = +x and t along the bitangent B = N × T = −z, as the demo's frame says.
SQUARE_CORNERS = ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (1.0, 0.0, 1.0), (0.0, 0.0, 1.0))
SQUARE_TCOORDS = tuple((x, 1.0 - z) for x, _, z in SQUARE_CORNERS)
#: Rows T, B, N of the square's tangent space.
SQUARE_FRAME = tangent_frame([1.0, 0.0, 0.0], [0.0, 0.0, -1.0])



@lru_cache(maxsize=8)
def square_normal_map(difference: str = "forward") -> NDArray[np.uint8]:
    """Return the lecture's normal texture: 256×256 RGB8 from the 257×257 raised square."""
    normals = height_to_normals(square_heights(), difference=difference)
    return encode_normals(normals[:256, :256])



@lru_cache(maxsize=1)
def coded_normal_map() -> NDArray[np.uint8]:
    """Return the normal texture as ``bumpMap.js`` builds and lays it out, in our texel layout.

    bumpMap.js stores ``normals[i][j] = (d_ij − d_(i+1)j, d_ij − d_i(j+1), 1)`` with row
    ``i`` uploaded under ``UNPACK_FLIP_Y`` (``i = 0`` at t = 1), runs s along +z and t
    along +x, and reads it through the frame T = +x, B = N × T = −z. Our texel (row along
    1 − z, column along x) therefore reads its texel ``[255 − column, 255 − row]``, which
    is the normal map of the *sunken* square −d: the raised square of the code's heights
    shows as a dent.
    """
    d = square_heights()
    coded = np.stack([d[:256, :256] - d[1:, :256], d[:256, :256] - d[:256, 1:],
                      np.ones((256, 256))], axis=-1)
    coded /= np.linalg.norm(coded, axis=-1, keepdims=True)
    row, column = np.mgrid[0:256, 0:256]
    return encode_normals(coded[255 - column, 255 - row])


def light_position(theta: float, radius: float = 5.5, height: float = 2.0
                   ) -> NDArray[np.float64]:
    """Return the demo's light at angle `theta` (radians): (r sin θ, 2, r cos θ).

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
    """Return the demo's frame computed on the CPU: ``(size, size, 3)`` uint8 grey.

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
    normals = decode_normals(rgb)[row, col]
    to_light = light - points
    L = np.einsum("ij,...j->...i", SQUARE_FRAME, to_light)
    grey = np.minimum(ambient + diffuse_tangent_space(normals, L, kd=KD), 1.0)
    grey = np.where(inside, grey, background)
    value = np.round(255 * grey).astype(np.uint8)
    return np.repeat(value[..., None], 3, axis=-1)
