"""Surfaces for bump mapping, in numpy only.

Blinn's perturbed normal on a parametric surface p(u, v), its tangent frame, the
sphere, and the orange's dimples.

Public through :mod:`labkit.bumpmap`, which re-exports everything listed here.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import as_finite_array, as_vectors, check_int, check_positive

__all__ = ["light_to_tangent_space", "orange_heights", "perturb_normal", "sphere_normal_map",
           "sphere_patch", "tangent_frame"]


def _heights(d: ArrayLike) -> NDArray[np.float64]:
    d = as_finite_array("d", d, ndim=2)
    if min(d.shape) < 2:
        raise ValueError(f"d must have at least 2 rows and 2 columns; got shape {d.shape}")
    return d


def _unit(v: NDArray[np.float64]) -> NDArray[np.float64]:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def perturb_normal(p_u: ArrayLike, p_v: ArrayLike, d_u: ArrayLike, d_v: ArrayLike
                   ) -> NDArray[np.float64]:
    """Blinn's perturbed unit normal of ``p + d(u, v) n``, dropping the d·n_u terms.

    ``n' ∝ p_u × p_v + d_u (n × p_v) + d_v (p_u × n)`` with n = unit(p_u × p_v). (The
    slide's ``d_v (n × p_u)`` has the wrong sign.)

    Parameters
    ----------
    p_u, p_v : (..., 3) array_like
        The surface's partial derivatives; not parallel.
    d_u, d_v : (...) array_like
        The partial derivatives of the displacement d(u, v).

    Returns
    -------
    (..., 3) ndarray
        Unit perturbed normals.

    Examples
    --------
    The plane p = (u, v, 0) gives (−d_u, −d_v, 1), normalised:

    >>> perturb_normal([1, 0, 0], [0, 1, 0], 0.5, 0.0)
    array([-0.4472136 ,  0.        ,  0.89442719])
    >>> perturb_normal([1, 0, 0], [2, 0, 0], 0.0, 0.0)
    Traceback (most recent call last):
    ...
    ValueError: p_u and p_v must not be parallel (p_u × p_v = 0); got them parallel at index ()
    """
    p_u = as_vectors("p_u", p_u)
    p_v = as_vectors("p_v", p_v)
    d_u = as_finite_array("d_u", d_u)
    d_v = as_finite_array("d_v", d_v)
    cross = np.cross(p_u, p_v)
    length = np.linalg.norm(cross, axis=-1)
    scale = np.linalg.norm(p_u, axis=-1) * np.linalg.norm(p_v, axis=-1)
    flat = length <= 1e-12 * np.maximum(scale, 1e-300)
    if np.any(flat):
        where = tuple(int(i) for i in np.argwhere(flat)[0]) if flat.ndim else ()
        raise ValueError("p_u and p_v must not be parallel (p_u × p_v = 0); got them parallel "
                         f"at index {where}")
    n = cross / length[..., None]
    bent = cross + d_u[..., None] * np.cross(n, p_v) + d_v[..., None] * np.cross(p_u, n)
    return _unit(bent)


def tangent_frame(p_u: ArrayLike, p_v: ArrayLike) -> NDArray[np.float64]:
    """Return the orthonormal frame (T, B, N) of tangent space.

    T runs along p_u, N = unit(p_u × p_v), B = N × T (so T × B = N).

    Returns
    -------
    (..., 3, 3) ndarray
        Rows T, B, N; ``frame @ v`` expresses a world vector v in tangent space.

    Examples
    --------
    >>> tangent_frame([1, 0, 0], [0, 0, -1]).tolist()   # the lecture's square in y = 0
    [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]
    """
    p_u = as_vectors("p_u", p_u, nonzero=True)
    p_v = as_vectors("p_v", p_v, nonzero=True)
    T = _unit(p_u)
    N = _unit(np.cross(p_u, p_v))
    return np.stack([T, np.cross(N, T), N], axis=-2)


def light_to_tangent_space(p_u: ArrayLike, p_v: ArrayLike, L: ArrayLike
                           ) -> NDArray[np.float64]:
    """Express world vectors `L` in the tangent frame of a surface: ``(T·L, B·L, N·L)``.

    The frame is :func:`tangent_frame`'s: T = unit(p_u), N = unit(p_u × p_v),
    B = N × T. This is what ``bumpMap.js`` does to the light (and the eye) so the normal
    map's values can be used as they are.

    Parameters
    ----------
    p_u, p_v : (..., 3) array_like
        The surface's tangents ∂p/∂u and ∂p/∂v (not parallel, any length).
    L : (..., 3) array_like
        World vectors, e.g. from the surface point to the light.

    Returns
    -------
    (..., 3) ndarray

    Examples
    --------
    The lecture's square (T = +x, B = −z, N = +y), light straight above:

    >>> light_to_tangent_space([1, 0, 0], [0, 0, -1], [0, 2, 0]).tolist()
    [0.0, 0.0, 2.0]
    """
    u, v = as_vectors("p_u", p_u, nonzero=True), as_vectors("p_v", p_v, nonzero=True)
    if np.any(np.linalg.norm(np.cross(u, v), axis=-1) < 1e-12):
        raise ValueError("p_u and p_v must not be parallel: p_u × p_v = 0 has no normal")
    frame = tangent_frame(u, v)
    vectors = as_finite_array("L", L)
    if vectors.ndim == 0 or vectors.shape[-1] != 3:
        raise ValueError(f"L must have shape (..., 3); got {vectors.shape}")
    return np.einsum("...ij,...j->...i", frame, vectors)


def sphere_patch(u: ArrayLike, v: ArrayLike, radius: float = 1.0
                 ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Return the sphere p(u, v) = r (cos v cos u, cos v sin u, sin v) and its derivatives.

    u is the longitude (radians, texture s = u / 2π), v the latitude in [−π/2, π/2]
    (t = v / π + ½); p_u × p_v points outward.

    Returns
    -------
    p, p_u, p_v : (..., 3) ndarray

    Examples
    --------
    >>> p, p_u, p_v = sphere_patch(0.0, 0.0)
    >>> p, p_u, p_v
    (array([1., 0., 0.]), array([0., 1., 0.]), array([0., 0., 1.]))
    """
    u = as_finite_array("u", u)
    v = as_finite_array("v", v)
    radius = check_positive("radius", radius)
    u, v = np.broadcast_arrays(u, v)
    cu, su, cv, sv = np.cos(u), np.sin(u), np.cos(v), np.sin(v)
    p = radius * np.stack([cv * cu, cv * su, sv], axis=-1)
    p_u = radius * np.stack([-cv * su, cv * cu, np.zeros_like(u)], axis=-1)
    p_v = radius * np.stack([-sv * cu, -sv * su, cv], axis=-1)
    return p, p_u, p_v


def _texel_angles(shape: tuple[int, int]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Longitude and latitude of texel centres of an (H, W) map on the sphere."""
    height, width = shape
    u = 2 * np.pi * (np.arange(width) + 0.5) / width
    v = np.pi * ((np.arange(height) + 0.5) / height - 0.5)
    return np.meshgrid(u, v)


def orange_heights(shape: tuple[int, int] = (256, 512), *, count: int = 1500,
                   radius: float = 0.035, seed: int = 0) -> NDArray[np.float64]:
    """Dimples of an orange peel as a height map over the sphere's (s, t) texture.

    Up to `count` round dimples of angular `radius` (radians) are scattered over the
    sphere, no two closer than 1.8 radii (dart throwing, so they do not merge into
    blobs); each is a smooth pit of depth 1, ``−(1 − (r/radius)²)²``. Rows run along t
    (latitude, south to north), columns along s (longitude), texel centres as in
    :func:`sphere_normal_map`.

    Examples
    --------
    >>> d = orange_heights((32, 64), count=50, seed=1)
    >>> d.shape, bool(d.min() < -0.5), float(d.max())
    ((32, 64), True, 0.0)
    """
    height, width = (check_int("shape", s, minimum=4) for s in shape)
    count = check_int("count", count, minimum=0)
    radius = check_positive("radius", radius)
    rng = np.random.default_rng(seed)
    candidates = rng.normal(size=(20 * count + 1, 3))
    candidates /= np.linalg.norm(candidates, axis=1, keepdims=True)
    closest = np.cos(1.8 * radius)
    centres = np.empty((count, 3))
    placed = 0
    for candidate in candidates:
        if placed == count:
            break
        if placed == 0 or np.max(centres[:placed] @ candidate) < closest:
            centres[placed] = candidate
            placed += 1
    centres = centres[:placed]
    u, v = _texel_angles((height, width))
    p, _, _ = sphere_patch(u, v)
    d = np.zeros((height, width))
    reach = 2 * np.sin(radius / 2)  # chord length of the dimple's angular radius
    lat_c = np.arcsin(np.clip(centres[:, 2], -1, 1))
    lon_c = np.arctan2(centres[:, 1], centres[:, 0]) % (2 * np.pi)
    lat_step, lon_step = np.pi / height, 2 * np.pi / width
    for centre, lat, lon in zip(centres, lat_c, lon_c, strict=True):
        # only the texels near the dimple: a latitude band and, away from the poles,
        # a longitude window (wrapping around)
        lo = max(int((lat - radius + np.pi / 2) / lat_step) - 1, 0)
        hi = min(int((lat + radius + np.pi / 2) / lat_step) + 2, height)
        widest = np.cos(min(abs(lat) + radius, np.pi / 2))
        if widest * np.pi > radius:
            half = int(radius / max(widest, 1e-9) / lon_step) + 2
            cols = (int(lon / lon_step) + np.arange(-half, half + 1)) % width
        else:
            cols = np.arange(width)
        patch = p[lo:hi][:, cols]
        r = np.clip(np.linalg.norm(patch - centre, axis=-1) / reach, 0.0, 1.0)
        d[lo:hi, cols] = np.minimum(d[lo:hi][:, cols], -(1 - r**2) ** 2)
    return d


def sphere_normal_map(d: ArrayLike, radius: float = 1.0, *, strength: float = 1.0
                      ) -> NDArray[np.float64]:
    """Return a tangent-space normal map for a sphere whose (s, t) texture holds heights `d`.

    Each texel's normal is :func:`perturb_normal` of the sphere patch with the slopes of
    ``strength · d`` (central differences, wrapping around in longitude), expressed in
    that texel's (T, B, N) frame.

    Parameters
    ----------
    d : (H, W) array_like
        Heights in units of `radius`; rows along t (latitude), columns along s.
    radius : float, default: 1.0
    strength : float, default: 1.0

    Returns
    -------
    (H, W, 3) ndarray

    Examples
    --------
    >>> sphere_normal_map(np.zeros((4, 8)))[1, 2]
    array([0., 0., 1.])
    """
    d = _heights(d) * float(as_finite_array("strength", strength, ndim=0))
    height, width = d.shape
    u, v = _texel_angles(d.shape)
    _, p_u, p_v = sphere_patch(u, v, radius)
    d_u = (np.roll(d, -1, axis=1) - np.roll(d, 1, axis=1)) / (2 * (2 * np.pi / width))
    padded = np.pad(d, ((1, 1), (0, 0)), mode="edge")
    d_v = (padded[2:] - padded[:-2]) / (2 * (np.pi / height))
    n = perturb_normal(p_u, p_v, radius * d_u, radius * d_v)
    return np.einsum("...ij,...j->...i", tangent_frame(p_u, p_v), n)
