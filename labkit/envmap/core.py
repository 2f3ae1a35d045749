"""Lecture 1: reflection and environment maps (numpy only).

Vectors are ``(..., 3)`` arrays and every function broadcasts over the leading axes.
Directions follow OpenGL: GLSL's ``reflect(I, N)`` and ``refract(I, N, eta)`` take the
incident vector `I` pointing *from* the eye toward the surface; the lecture's
``R = 2(N·V)N − V`` takes `V` pointing *to* the viewer.

Cube maps are six square faces in the order +x, −x, +y, −y, +z, −z. ``faces[f][j, i]``
is the texel at ``(s, t) = ((i + ½)/n, (j + ½)/n)``: row ``j`` grows with `t`, which is
the row order in which ``gl.texImage2D`` receives a face. Which face a direction picks
and its ``(s, t)`` follow the GL 4.6 specification, §8.13 "Selection of cube map
images".

This module is the package's core; its companions build on it: sphere and lat-long maps
(:mod:`labkit.envmap.maps`), the CPU "software reflection" renderer
(:mod:`labkit.envmap.software`) and the lecture's generated maps
(:mod:`labkit.envmap.textures`). :mod:`labkit.envmap` re-exports all four.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import as_finite_array, as_vectors, check_choice

__all__ = [
    "CUBE_FACES",
    "cube_face_direction",
    "cube_face_uv",
    "cube_faces",
    "fresnel_schlick",
    "normal_matrix",
    "reflect",
    "reflect_toward_viewer",
    "refract",
    "sample_cube",
]

#: Face names in OpenGL's order (``GL_TEXTURE_CUBE_MAP_POSITIVE_X`` + index).
CUBE_FACES = ("+x", "-x", "+y", "-y", "+z", "-z")

# GL 4.6 Table 8.19: for each face, the major axis and how (sc, tc) are made from R.
# Row f: (major axis, sign of ma, s axis, s sign, t axis, t sign).
_TABLE = np.array([
    (0, +1, 2, -1, 1, -1),   # +x: sc = -rz, tc = -ry
    (0, -1, 2, +1, 1, -1),   # -x: sc = +rz, tc = -ry
    (1, +1, 0, +1, 2, +1),   # +y: sc = +rx, tc = +rz
    (1, -1, 0, +1, 2, -1),   # -y: sc = +rx, tc = -rz
    (2, +1, 0, +1, 1, -1),   # +z: sc = +rx, tc = -ry
    (2, -1, 0, -1, 1, -1),   # -z: sc = -rx, tc = -ry
])


def reflect(I: ArrayLike, N: ArrayLike) -> NDArray[np.float64]:
    """Mirror the incident direction `I` about the unit normal `N`: ``I − 2(N·I)N``.

    This is GLSL's ``reflect``: `I` points from the eye toward the surface.

    Parameters
    ----------
    I : (..., 3) array_like
        Incident vectors (any length; the result has the same length).
    N : (..., 3) array_like
        Unit surface normals.

    Returns
    -------
    (..., 3) ndarray
        The reflected vectors, broadcast over the leading axes of `I` and `N`.

    Raises
    ------
    ValueError
        If a shape is not ``(..., 3)``, a value is not finite or `N` is not unit length.

    Examples
    --------
    >>> reflect([0, 0, -1], [0, 0, 1])
    array([0., 0., 1.])
    >>> reflect([1, -1, 0], [0, 1, 0])
    array([1., 1., 0.])
    """
    I = as_vectors("I", I)
    N = as_vectors("N", N, unit=True)
    return I - 2.0 * np.sum(N * I, axis=-1, keepdims=True) * N


def reflect_toward_viewer(V: ArrayLike, N: ArrayLike) -> NDArray[np.float64]:
    """Return the lecture's form ``R = 2(N·V)N − V`` with `V` pointing *to* the viewer.

    A text copy of the slides that lost its minus signs in transcription reads
    ``R = 2(N·V)N V``. Note ``reflect_toward_viewer(V, N) == reflect(-V, N)``.

    Parameters
    ----------
    V : (..., 3) array_like
        Vectors from the surface toward the viewer.
    N : (..., 3) array_like
        Unit surface normals.

    Returns
    -------
    (..., 3) ndarray

    Examples
    --------
    >>> reflect_toward_viewer([0, 0, 1], [0, 0, 1])
    array([0., 0., 1.])
    >>> reflect_toward_viewer([1, 1, 0], [0, 1, 0])
    array([-1.,  1.,  0.])
    """
    V = as_vectors("V", V)
    N = as_vectors("N", N, unit=True)
    return 2.0 * np.sum(N * V, axis=-1, keepdims=True) * N - V


def _ratio(eta: ArrayLike) -> NDArray[np.float64]:
    eta = as_finite_array("eta", eta)
    if np.any(eta <= 0):
        raise ValueError(f"eta must be > 0 (the ratio n1/n2 of refractive indices); got "
                         f"{eta.ravel()[np.argmax(eta.ravel() <= 0)]:g}")
    return eta


def refract(I: ArrayLike, N: ArrayLike, eta: ArrayLike) -> NDArray[np.float64]:
    """Refract the unit incident direction `I` at a surface with unit normal `N`.

    GLSL's ``refract``: with ``k = 1 − η²(1 − (N·I)²)`` the result is the zero vector
    when ``k < 0`` (total internal reflection) and ``ηI − (η(N·I) + √k)N`` otherwise.

    Parameters
    ----------
    I : (..., 3) array_like
        Unit incident directions, pointing toward the surface.
    N : (..., 3) array_like
        Unit normals on the side `I` comes from.
    eta : float or (...) array_like
        The ratio ``n1 / n2`` of refractive indices (air into glass: 1/1.52, into water:
        1/1.33); must be positive.

    Returns
    -------
    (..., 3) ndarray
        Unit refracted directions, or zero vectors on total internal reflection.

    Examples
    --------
    >>> refract([0, 0, -1], [0, 0, 1], 1 / 1.52)
    array([ 0.,  0., -1.])
    >>> np.round(refract([0.6, 0, -0.8], [0, 0, 1], 1 / 1.5), 4)
    array([ 0.4   ,  0.    , -0.9165])
    >>> refract([0.8, 0, -0.6], [0, 0, 1], 1.5)   # glass into air, past the critical angle
    array([0., 0., 0.])
    """
    I = as_vectors("I", I, unit=True)
    N = as_vectors("N", N, unit=True)
    eta = _ratio(eta)[..., None]
    cos_i = np.sum(N * I, axis=-1, keepdims=True)
    k = 1.0 - eta * eta * (1.0 - cos_i * cos_i)
    out = eta * I - (eta * cos_i + np.sqrt(np.maximum(k, 0.0))) * N
    return np.where(k < 0.0, 0.0, out)


def normal_matrix(M: ArrayLike) -> NDArray[np.float64]:
    """Return the matrix that carries normals where `M` carries positions: ``(M₃ₓ₃⁻¹)ᵀ``.

    A normal is not a position: it must stay perpendicular to the surface's tangents.
    Tangents turn with the upper-left 3×3 of `M` (translations move points, not
    directions); a normal n stays perpendicular to them exactly when it goes through
    the inverse transpose. For a rotation that is the rotation itself; under a
    non-uniform scale it is not, and the model matrix would tilt normals wrongly.
    Angel's ``reflectionMap.js`` passes the inverse *untransposed*: for its rotations,
    the inverse rotation.

    Parameters
    ----------
    M : (3, 3) or (4, 4) array_like
        A model or model-view matrix; only its upper-left 3×3 matters.

    Returns
    -------
    (3, 3) ndarray

    Examples
    --------
    >>> normal_matrix(np.diag([2.0, 1.0, 0.5, 1.0]))
    array([[0.5, 0. , 0. ],
           [0. , 1. , 0. ],
           [0. , 0. , 2. ]])
    """
    matrix = as_finite_array("M", M, ndim=2)
    if matrix.shape not in ((3, 3), (4, 4)):
        raise ValueError(f"M must be a 3×3 or 4×4 matrix; got shape {matrix.shape}")
    linear = matrix[:3, :3]
    if abs(np.linalg.det(linear)) < 1e-12:
        raise ValueError("M must be invertible: its upper-left 3×3 has determinant 0, so "
                         "it flattens space and normals have no image")
    return np.linalg.inv(linear).T


def fresnel_schlick(I: ArrayLike, N: ArrayLike, eta: ArrayLike) -> NDArray[np.float64]:
    """Schlick's approximation of the fraction of light reflected (not refracted).

    ``F = F0 + (1 − F0)(1 − cos θ)⁵`` with ``F0 = ((1 − η)/(1 + η))²``. Going into a
    denser medium (η < 1) θ is the angle of incidence; going out of one (η > 1) it is the
    angle of the transmitted ray, and ``F = 1`` past the critical angle.

    Parameters
    ----------
    I, N : (..., 3) array_like
        Unit incident directions (toward the surface) and unit normals.
    eta : float or (...) array_like
        ``n1 / n2``, positive.

    Returns
    -------
    (...) ndarray
        Reflectance in [0, 1]; the refracted share is ``1 − F``.

    Examples
    --------
    >>> round(float(fresnel_schlick([0, 0, -1], [0, 0, 1], 1 / 1.5)), 4)   # head-on: F0
    0.04
    >>> float(fresnel_schlick([1, 0, 0], [0, 0, 1], 1 / 1.5))               # grazing
    1.0
    """
    I = as_vectors("I", I, unit=True)
    N = as_vectors("N", N, unit=True)
    eta = _ratio(eta)
    f0 = ((1.0 - eta) / (1.0 + eta)) ** 2
    cos_i = np.clip(-np.sum(N * I, axis=-1), 0.0, 1.0)
    k = 1.0 - eta * eta * (1.0 - cos_i * cos_i)
    cos = np.where(eta > 1.0, np.sqrt(np.maximum(k, 0.0)), cos_i)
    f = f0 + (1.0 - f0) * (1.0 - cos) ** 5
    return np.where((eta > 1.0) & (k < 0.0), 1.0, f)


def cube_face_uv(R: ArrayLike) -> tuple[NDArray[np.int64], NDArray[np.float64],
                                         NDArray[np.float64]]:
    """Which cube-map face the direction `R` hits, and where: ``(face, s, t)``.

    The component of largest magnitude picks the face (0..5 for +x, −x, +y, −y, +z, −z);
    the other two, divided by it, give ``s = (sc/|ma| + 1)/2`` and ``t = (tc/|ma| + 1)/2``
    with ``sc`` and ``tc`` as in the GL specification's table (e.g. on +z: ``sc = rx``,
    ``tc = −ry``). Ties, which the specification leaves to the implementation, go to x
    before y before z.

    Parameters
    ----------
    R : (..., 3) array_like
        Directions, any non-zero length.

    Returns
    -------
    face : (...) int ndarray
    s, t : (...) float ndarrays in [0, 1]

    Raises
    ------
    ValueError
        If `R` has the wrong shape, non-finite values or a zero vector.

    Examples
    --------
    >>> face, s, t = cube_face_uv([0.2, 0.5, 1.0])
    >>> int(face), float(s), float(t)
    (4, 0.6, 0.25)
    >>> cube_face_uv([[-2, 0, 0], [0, -1, 0.5]])[0]
    array([1, 3])
    """
    R = as_vectors("R", R, nonzero=True, atol=1e-12)
    absolute = np.abs(R)
    axis = np.argmax(absolute, axis=-1)  # first maximum: x before y before z on ties
    major = np.take_along_axis(R, axis[..., None], axis=-1)[..., 0]
    face = 2 * axis + (major < 0)
    row = _TABLE[face]
    ma = np.abs(major)
    sc = row[..., 3] * np.take_along_axis(R, row[..., 2:3], axis=-1)[..., 0]
    tc = row[..., 5] * np.take_along_axis(R, row[..., 4:5], axis=-1)[..., 0]
    return face.astype(np.int64), 0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0)


def cube_face_direction(face: ArrayLike, s: ArrayLike, t: ArrayLike) -> NDArray[np.float64]:
    """Return the direction (not normalised) that :func:`cube_face_uv` maps to ``(face, s, t)``.

    Parameters
    ----------
    face : int or (...) int array_like
        0..5 for +x, −x, +y, −y, +z, −z.
    s, t : float or (...) array_like
        Coordinates on the face, in [0, 1].

    Returns
    -------
    (..., 3) ndarray
        A direction whose major component is ±1.

    Examples
    --------
    >>> cube_face_direction(4, 0.5, 0.5)
    array([0., 0., 1.])
    >>> cube_face_direction(0, 0.0, 0.0)       # +x face, s = t = 0: sc = -rz, tc = -ry
    array([1., 1., 1.])
    """
    face = np.asarray(face)
    if face.dtype.kind not in "iu" or np.any((face < 0) | (face > 5)):
        raise ValueError(f"face must be integers 0..5 (+x, -x, +y, -y, +z, -z); got {face!r}")
    s = as_finite_array("s", s)
    t = as_finite_array("t", t)
    face, s, t = np.broadcast_arrays(face, s, t)
    row = _TABLE[face]
    out = np.zeros((*face.shape, 3))
    np.put_along_axis(out, row[..., 0:1], row[..., 1:2].astype(float), axis=-1)
    np.put_along_axis(out, row[..., 2:3], (row[..., 3] * (2.0 * s - 1.0))[..., None], axis=-1)
    np.put_along_axis(out, row[..., 4:5], (row[..., 5] * (2.0 * t - 1.0))[..., None], axis=-1)
    return out + 0.0  # no negative zeros


def cube_faces(faces: Sequence[ArrayLike] | ArrayLike) -> NDArray:
    """Check a cube map and stack it as one ``(6, n, n, C)`` array (dtype kept).

    Parameters
    ----------
    faces : sequence of six (n, n) or (n, n, C) arrays, or a (6, n, n[, C]) array
        Square faces of one size, in the order +x, −x, +y, −y, +z, −z.

    Examples
    --------
    >>> cube_faces([np.zeros((2, 2, 3))] * 6).shape
    (6, 2, 2, 3)
    >>> cube_faces([np.zeros((2, 2))] * 5 + [np.zeros((4, 4))])
    Traceback (most recent call last):
    ...
    ValueError: faces must be six square faces of one size; face 5 (-z) is (4, 4), face 0 is (2, 2)
    """
    if isinstance(faces, np.ndarray):
        items = list(faces) if faces.ndim >= 3 else [faces]
    else:  # not an array: a sequence of faces (anything else fails to iterate)
        items = list(cast(Sequence[ArrayLike], faces))
    if len(items) != 6:
        raise ValueError(f"faces must hold 6 faces (+x, -x, +y, -y, +z, -z); got {len(items)}")
    arrays = [np.asarray(f) for f in items]
    first = arrays[0].shape
    for index, array in enumerate(arrays):
        if array.dtype.kind not in "biuf":
            raise ValueError(f"faces must be numeric arrays; face {index} has dtype "
                             f"{array.dtype}")
        if array.ndim not in (2, 3) or array.shape[0] != array.shape[1]:
            raise ValueError(f"faces must be (n, n) or (n, n, C) arrays; face {index} "
                             f"({CUBE_FACES[index]}) is {array.shape}")
        if array.shape != first:
            raise ValueError(f"faces must be six square faces of one size; face {index} "
                             f"({CUBE_FACES[index]}) is {array.shape}, face 0 is {first}")
        if array.dtype.kind == "f" and not np.all(np.isfinite(array)):
            raise ValueError(f"faces must contain only finite values; face {index} does not")
    stacked = np.stack(arrays)
    return stacked[..., None] if stacked.ndim == 3 else stacked


def sample_cube(faces: Sequence[ArrayLike] | ArrayLike, R: ArrayLike, *,
                filter: str = "nearest") -> NDArray[np.float64]:
    """Look up the cube map `faces` in the directions `R`, like GLSL's ``texture``.

    Parameters
    ----------
    faces : six (n, n[, C]) arrays or a (6, n, n[, C]) array
        The cube map, see :func:`cube_faces`; ``faces[f][j, i]`` sits at
        ``(s, t) = ((i + ½)/n, (j + ½)/n)``.
    R : (..., 3) array_like
        Non-zero directions.
    filter : {"nearest", "linear"}, default: "nearest"
        ``"nearest"`` takes texel ``(⌊s·n⌋, ⌊t·n⌋)`` (clamped to the face);
        ``"linear"`` blends the four nearest texels of the one face, clamping at its
        edges (GL without seamless cube-map filtering).

    Returns
    -------
    (..., C) ndarray of float64
        The colours, in the units of `faces`.

    Examples
    --------
    >>> six = [np.full((1, 1, 3), c) for c in
    ...        [(255, 0, 0), (0, 255, 0), (0, 0, 255), (0, 255, 255), (255, 255, 0),
    ...         (255, 0, 255)]]
    >>> sample_cube(six, [0.1, 0.2, 0.5])          # +z: yellow
    array([255., 255.,   0.])
    >>> sample_cube(six, [[0, -1, 0.2], [-1, 0, 0]])
    array([[  0., 255., 255.],
           [  0., 255.,   0.]])
    """
    cube = cube_faces(faces)
    check_choice("filter", filter, ("nearest", "linear"))
    face, s, t = cube_face_uv(R)
    n = cube.shape[1]
    if filter == "nearest":
        i = np.clip(np.floor(s * n).astype(np.int64), 0, n - 1)
        j = np.clip(np.floor(t * n).astype(np.int64), 0, n - 1)
        return cube[face, j, i].astype(np.float64)
    x = s * n - 0.5
    y = t * n - 0.5
    i0 = np.floor(x).astype(np.int64)
    j0 = np.floor(y).astype(np.int64)
    fx = (x - i0)[..., None]
    fy = (y - j0)[..., None]
    i1 = np.clip(i0 + 1, 0, n - 1)
    j1 = np.clip(j0 + 1, 0, n - 1)
    i0 = np.clip(i0, 0, n - 1)
    j0 = np.clip(j0, 0, n - 1)
    texel = cube.astype(np.float64)
    top = texel[face, j0, i0] * (1 - fx) + texel[face, j0, i1] * fx
    bottom = texel[face, j1, i0] * (1 - fx) + texel[face, j1, i1] * fx
    return top * (1 - fy) + bottom * fy

