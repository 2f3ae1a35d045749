"""Sphere maps, latitude–longitude maps and the unfolded cube cross (numpy only).

Re-exported by :mod:`labkit.envmap`; see :mod:`labkit.envmap.core` for the cube-map conventions.

Latitude–longitude (Blinn–Newell) images have row 0 at the zenith (+y) and the middle
column looking down −z (where the default camera looks); longitude grows toward +x, so
the image reads the right way round from inside the sphere.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import as_finite_array, as_vectors, check_choice, check_int
from labkit.envmap.core import cube_face_direction, cube_faces, sample_cube

__all__ = [
    "cross_to_cube",
    "cube_to_cross",
    "cube_to_latlong",
    "cube_to_sphere_map",
    "latlong_direction",
    "latlong_to_cube",
    "latlong_uv",
    "sample_latlong",
    "sphere_map_direction",
    "sphere_map_uv",
]

# Where each face sits in the 3 × 4 cross, as (row, column) of n × n cells:
#        +y
#    -x  +z  +x  -z
#        -y
# With faces stored as GL receives them this cross is seamless (each face seen from
# outside the cube).
_CROSS = {0: (1, 2), 1: (1, 0), 2: (0, 1), 3: (2, 1), 4: (1, 1), 5: (1, 3)}


def sphere_map_uv(R: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """OpenGL's ``GL_SPHERE_MAP`` coordinates of the eye-space reflection `R`.

    ``m = 2√(Rx² + Ry² + (Rz + 1)²)``, ``s = Rx/m + ½``, ``t = Ry/m + ½`` (OpenGL 2.1),
    with `R` normalised first. The one direction the map cannot hold, straight away from
    the viewer (0, 0, −1), lands on the rim at ``(1, ½)``.

    Parameters
    ----------
    R : (..., 3) array_like
        Non-zero reflection directions in eye coordinates.

    Returns
    -------
    s, t : (...) ndarrays in [0, 1]

    Examples
    --------
    >>> [float(v) for v in sphere_map_uv([0, 0, 1])]      # back toward the eye: centre
    [0.5, 0.5]
    >>> [round(float(v), 4) for v in sphere_map_uv([1, 0, 0])]
    [0.8536, 0.5]
    """
    R = as_vectors("R", R, nonzero=True, atol=1e-12)
    R = R / np.linalg.norm(R, axis=-1, keepdims=True)
    m = 2.0 * np.sqrt(R[..., 0] ** 2 + R[..., 1] ** 2 + (R[..., 2] + 1.0) ** 2)
    away = m < 1e-9
    safe = np.where(away, 1.0, m)
    s = np.where(away, 1.0, R[..., 0] / safe + 0.5)
    t = np.where(away, 0.5, R[..., 1] / safe + 0.5)
    return s, t


def sphere_map_direction(s: ArrayLike, t: ArrayLike) -> NDArray[np.float64]:
    """Return the unit eye-space direction a sphere map stores at ``(s, t)``; NaN outside the disc.

    The map is the picture of a mirror ball seen from far along +z: the point
    ``(a, b) = (2s − 1, 2t − 1)`` has normal ``n = (a, b, √(1 − a² − b²))`` and shows
    ``R = reflect((0, 0, −1), n)``.

    Examples
    --------
    >>> sphere_map_direction(0.5, 0.5)
    array([0., 0., 1.])
    >>> np.round(sphere_map_direction(*sphere_map_uv([0.6, 0.0, -0.8])), 6)
    array([ 0.6,  0. , -0.8])
    """
    s = as_finite_array("s", s)
    t = as_finite_array("t", t)
    a, b = np.broadcast_arrays(2.0 * s - 1.0, 2.0 * t - 1.0)
    r2 = a * a + b * b
    nz = np.sqrt(np.where(r2 <= 1.0, 1.0 - r2, np.nan))
    return np.stack([2 * nz * a, 2 * nz * b, 2 * nz * nz - 1.0], axis=-1)


def cube_to_sphere_map(faces: Sequence[ArrayLike] | ArrayLike, size: int, *,
                       view: ArrayLike | None = None, fill: float = 0.0,
                       filter: str = "linear") -> NDArray[np.float64]:
    """Make an OpenGL sphere map ``(size, size, C)`` from a cube map.

    Texel ``[j, i]`` sits at ``(s, t) = ((i + ½)/size, (j + ½)/size)`` (row 0 is t = 0,
    the bottom of the picture) and shows the cube map in the world direction of the
    eye-space reflection :func:`sphere_map_direction` gives there; `view` is the viewing
    matrix (3×3 or 4×4, default identity: eye space is world space). Outside the disc
    the map is `fill`. A sphere map is only right for the view it was made for.

    Examples
    --------
    >>> six = [np.full((1, 1), float(k)) for k in range(6)]
    >>> sphere = cube_to_sphere_map(six, 5, filter="nearest")[..., 0]
    >>> float(sphere[2, 2]), float(sphere[2, 4]), float(sphere[0, 0])   # +z, +x, outside
    (4.0, 0.0, 0.0)
    """
    size = check_int("size", size, minimum=1)
    rotation = np.eye(3) if view is None else as_finite_array("view", view)[:3, :3]
    centres = _texel_centres(size)
    t, s = np.meshgrid(centres, centres, indexing="ij")
    eye_directions = sphere_map_direction(s, t)
    inside = np.all(np.isfinite(eye_directions), axis=-1)
    cube = cube_faces(faces)
    out = np.full((size, size, cube.shape[3]), float(fill))
    out[inside] = sample_cube(cube, eye_directions[inside] @ rotation, filter=filter)
    return out


def latlong_uv(R: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Latitude–longitude coordinates ``(u, v)`` in [0, 1] of the directions `R`.

    ``u = atan2(x, −z)/2π + ½`` (longitude, ½ looking down −z) and ``v = acos(y/|R|)/π``
    (0 at the zenith +y, 1 at the nadir).

    Examples
    --------
    >>> [float(v) for v in latlong_uv([0, 0, -1])]
    [0.5, 0.5]
    >>> [float(v) for v in latlong_uv([1, 0, 0])]
    [0.75, 0.5]
    """
    R = as_vectors("R", R, nonzero=True, atol=1e-12)
    length = np.linalg.norm(R, axis=-1)
    u = np.arctan2(R[..., 0], -R[..., 2]) / (2 * np.pi) + 0.5
    v = np.arccos(np.clip(R[..., 1] / length, -1.0, 1.0)) / np.pi
    return u, v


def latlong_direction(u: ArrayLike, v: ArrayLike) -> NDArray[np.float64]:
    """Return the unit direction at latitude–longitude coordinates ``(u, v)``.

    Examples
    --------
    >>> np.round(latlong_direction(0.75, 0.5), 12) + 0.0
    array([1., 0., 0.])
    """
    u = as_finite_array("u", u)
    v = as_finite_array("v", v)
    phi = 2 * np.pi * (u - 0.5)
    theta = np.pi * v
    sin_theta = np.sin(theta)
    return np.stack(np.broadcast_arrays(sin_theta * np.sin(phi), np.cos(theta),
                                        -sin_theta * np.cos(phi)), axis=-1)


def sample_latlong(image: ArrayLike, R: ArrayLike) -> NDArray[np.float64]:
    """Look up a lat-long `image` ``(H, W[, C])`` bilinearly in the directions `R`.

    The look-up wraps around in longitude and is clamped at the poles.

    Examples
    --------
    >>> sky = np.zeros((2, 4, 3)); sky[0] = 1.0            # upper half bright
    >>> sample_latlong(sky, [[0, 1, 0], [0, -1, 0]])
    array([[1., 1., 1.],
           [0., 0., 0.]])
    """
    image = as_finite_array("image", image, ndim=(2, 3))
    if image.ndim == 2:
        image = image[..., None]
    height, width = image.shape[:2]
    u, v = latlong_uv(R)
    x = u * width - 0.5
    y = np.clip(v * height - 0.5, 0, height - 1)
    i0 = np.floor(x).astype(np.int64)
    j0 = np.floor(y).astype(np.int64)
    fx = (x - i0)[..., None]
    fy = (y - j0)[..., None]
    i1 = (i0 + 1) % width
    i0 %= width
    j1 = np.minimum(j0 + 1, height - 1)
    top = image[j0, i0] * (1 - fx) + image[j0, i1] * fx
    bottom = image[j1, i0] * (1 - fx) + image[j1, i1] * fx
    return top * (1 - fy) + bottom * fy


def _texel_centres(n: int) -> NDArray[np.float64]:
    return (np.arange(n) + 0.5) / n


def cube_to_latlong(faces: Sequence[ArrayLike] | ArrayLike, height: int, *,
                    filter: str = "linear") -> NDArray[np.float64]:
    """Resample a cube map into a ``(height, 2·height, C)`` latitude–longitude image.

    Examples
    --------
    >>> six = [np.full((1, 1), float(k)) for k in range(6)]
    >>> cube_to_latlong(six, 4, filter="nearest")[..., 0]
    array([[2., 2., 2., 2., 2., 2., 2., 2.],
           [4., 1., 1., 5., 5., 0., 0., 4.],
           [4., 1., 1., 5., 5., 0., 0., 4.],
           [3., 3., 3., 3., 3., 3., 3., 3.]])
    """
    height = check_int("height", height, minimum=1)
    check_choice("filter", filter, ("nearest", "linear"))
    v, u = np.meshgrid(_texel_centres(height), _texel_centres(2 * height), indexing="ij")
    return sample_cube(faces, latlong_direction(u, v), filter=filter)


def latlong_to_cube(image: ArrayLike, size: int) -> NDArray[np.float64]:
    """Resample a lat-long image into a ``(6, size, size, C)`` cube map.

    Examples
    --------
    >>> sky = np.zeros((8, 16)); sky[:4] = 1.0
    >>> cube = latlong_to_cube(sky, 2)
    >>> float(cube[2].min()), float(cube[3].max())     # +y all sky, -y all ground
    (1.0, 0.0)
    """
    size = check_int("size", size, minimum=1)
    centres = _texel_centres(size)
    t, s = np.meshgrid(centres, centres, indexing="ij")
    directions = cube_face_direction(np.arange(6)[:, None, None], s, t)
    return sample_latlong(image, directions)


def cube_to_cross(faces: Sequence[ArrayLike] | ArrayLike, *, fill: float = 0) -> NDArray:
    """Unfold a cube map into a ``(3n, 4n, C)`` horizontal cross (dtype kept).

    The layout is ``+y`` above ``+z``, the middle row ``−x, +z, +x, −z``, ``−y`` below
    ``+z``; neighbouring cells share their edges. Empty cells are `fill`.

    Examples
    --------
    >>> six = [np.full((1, 1), k) for k in range(1, 7)]
    >>> cube_to_cross(six)[..., 0]
    array([[0, 3, 0, 0],
           [2, 5, 1, 6],
           [0, 4, 0, 0]])
    """
    cube = cube_faces(faces)
    n = cube.shape[1]
    cross = np.full((3 * n, 4 * n, cube.shape[3]), fill, dtype=cube.dtype)
    for face, (row, column) in _CROSS.items():
        cross[row * n:(row + 1) * n, column * n:(column + 1) * n] = cube[face]
    return cross


def cross_to_cube(cross: ArrayLike) -> NDArray:
    """Return the inverse of :func:`cube_to_cross`: six faces from a ``(3n, 4n[, C])`` cross.

    Examples
    --------
    >>> six = np.arange(6).reshape(6, 1, 1, 1)
    >>> bool(np.array_equal(cross_to_cube(cube_to_cross(six)), six))
    True
    """
    cross = np.asarray(cross)
    if cross.ndim == 2:
        cross = cross[..., None]
    if cross.ndim != 3 or cross.shape[0] * 4 != cross.shape[1] * 3 or cross.shape[0] % 3:
        raise ValueError(f"cross must have shape (3n, 4n[, C]); got {np.shape(cross)}")
    n = cross.shape[0] // 3
    return np.stack([cross[r * n:(r + 1) * n, c * n:(c + 1) * n]
                     for r, c in (_CROSS[f] for f in range(6))])
