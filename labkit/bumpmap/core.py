"""Bump maps (lecture 2), in numpy: height maps, their normals, tangent-space shading.

Blinn's idea: leave the geometry alone and perturb the normal. For a surface p(u, v)
with unit normal n, the displaced surface is ``p' = p + d(u, v) n``; dropping the
``d n_u`` and ``d n_v`` terms (d is small),

    p'_u × p'_v  ≈  p_u × p_v + d_u (n × p_v) + d_v (p_u × n).

The slide writes the last term as ``d_v (n × p_u)``, which has the wrong sign: for the
plane p = (u, v, 0) the correct normal is (−d_u, −d_v, 1). :func:`perturb_normal`
implements the correct form, :func:`height_to_normals` its special case for a height
field z = d[row, col] (rows along +y, columns along +x).

Tangent space: the normal map's x, y, z are along the tangent T (+s in the texture),
the bitangent B (+t) and the normal N, with T × B = N.

The functions for general surfaces (:func:`perturb_normal`, :func:`tangent_frame`, the
sphere and the orange) live in ``labkit.bumpmap.surfaces`` and are re-exported here.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import (
    as_finite_array,
    as_vectors,
    check_choice,
    check_int,
    check_positive,
)
from labkit.bumpmap.surfaces import (
    _heights,
    _unit,
)

__all__ = [
    "DIFFERENCES",
    "IMAGE_NAMES",
    "decode_normals",
    "diffuse_tangent_space",
    "emboss",
    "encode_normals",
    "height_gradient",
    "height_to_normals",
    "image_heights",
    "square_heights",
]

#: Finite differences :func:`height_gradient` offers: the slides' backward difference
#: d[i] − d[i−1], the forward difference d[i+1] − d[i] of Angel's ``bumpMap.js``, and the
#: central difference (d[i+1] − d[i−1]) / 2.
DIFFERENCES = ("backward", "forward", "central")

#: scikit-image sample images that ship with it (no download) and make good heights.
IMAGE_NAMES = ("brick", "camera", "coins", "gravel", "grass", "moon", "text")


def square_heights(size: int = 257, height: float = 1.0) -> NDArray[np.float64]:
    """Return the lecture's height map: zeros with a raised centred square.

    For the default 257×257 array the square is ``d[i, j] = height`` for i, j in
    [64, 192), as in ``bumpMap.js`` (texSize 256: from texSize/4 to 3·texSize/4).

    Parameters
    ----------
    size : int, default: 257
        Rows and columns (at least 5).
    height : float, default: 1.0

    Returns
    -------
    (size, size) ndarray

    Examples
    --------
    >>> d = square_heights()
    >>> d.shape, d[63:65, 100].tolist(), d[191:193, 191].tolist()
    ((257, 257), [0.0, 1.0], [1.0, 0.0])
    """
    size = check_int("size", size, minimum=5)
    height = float(as_finite_array("height", height, ndim=0))
    d = np.zeros((size, size))
    low, high = (size - 1) // 4, 3 * (size - 1) // 4
    d[low:high, low:high] = height
    return d


def height_gradient(d: ArrayLike, spacing: float = 1.0, *, difference: str = "backward"
                    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Finite-difference slopes of the height field z = d[row, col].

    Columns run along +x, rows along +y, both `spacing` apart. Beyond the border the
    array is extended by its edge values, so the slopes have the shape of `d` (and are
    0 across the border).

    Parameters
    ----------
    d : (H, W) array_like
        Heights, finite.
    spacing : float, default: 1.0
        Grid step, > 0.
    difference : {"backward", "forward", "central"}, default: "backward"

    Returns
    -------
    d_x, d_y : (H, W) ndarray
        ∂d/∂x (along a row) and ∂d/∂y (down the columns).

    Examples
    --------
    >>> d_x, d_y = height_gradient([[0, 1, 3], [0, 1, 3]])
    >>> d_x
    array([[0., 1., 2.],
           [0., 1., 2.]])
    >>> height_gradient([[0, 1, 3]], difference="forward")
    Traceback (most recent call last):
    ...
    ValueError: d must have at least 2 rows and 2 columns; got shape (1, 3)
    """
    d = _heights(d)
    spacing = check_positive("spacing", spacing)
    check_choice("difference", difference, DIFFERENCES)
    padded = np.pad(d, 1, mode="edge")
    centre = padded[1:-1, 1:-1]
    if difference == "backward":
        d_x, d_y = centre - padded[1:-1, :-2], centre - padded[:-2, 1:-1]
    elif difference == "forward":
        d_x, d_y = padded[1:-1, 2:] - centre, padded[2:, 1:-1] - centre
    else:
        d_x = 0.5 * (padded[1:-1, 2:] - padded[1:-1, :-2])
        d_y = 0.5 * (padded[2:, 1:-1] - padded[:-2, 1:-1])
    return d_x / spacing, d_y / spacing


def height_to_normals(d: ArrayLike, spacing: float = 1.0, *, difference: str = "backward"
                      ) -> NDArray[np.float64]:
    """Return unit normals of the surface z = d[row, col]: normalise (−∂d/∂x, −∂d/∂y, 1).

    Parameters
    ----------
    d : (H, W) array_like
        Heights; rows along +y, columns along +x.
    spacing : float, default: 1.0
        Grid step in the units of `d`, > 0 (smaller steps make steeper slopes).
    difference : {"backward", "forward", "central"}, default: "backward"
        The slides use backward differences, Angel's ``bumpMap.js`` forward ones.

    Returns
    -------
    (H, W, 3) ndarray
        Unit normals, z > 0.

    Examples
    --------
    A ramp rising along +x tilts its normal towards −x:

    >>> height_to_normals([[0, 1], [0, 1]], difference="forward")[0, 0]
    array([-0.70710678,  0.        ,  0.70710678])
    >>> height_to_normals([[0, 1], [0, 1]], spacing=0)
    Traceback (most recent call last):
    ...
    ValueError: spacing must be > 0; got 0
    """
    d_x, d_y = height_gradient(d, spacing, difference=difference)
    n = np.stack([-d_x, -d_y, np.ones_like(d_x)], axis=-1)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def encode_normals(n: ArrayLike) -> NDArray[np.uint8]:
    """Pack unit normals into RGB8 as ``round(255 (0.5 n + 0.5))``.

    (``bumpMap.js`` truncates instead of rounding, a half-step darker.)

    Examples
    --------
    >>> encode_normals([0, 0, 1])
    array([128, 128, 255], dtype=uint8)
    """
    n = as_vectors("n", n)
    return np.round(255 * np.clip(0.5 * n + 0.5, 0.0, 1.0)).astype(np.uint8)


def decode_normals(rgb: ArrayLike) -> NDArray[np.float64]:
    """Unpack RGB8 normals as a fragment shader does: ``normalize(2 c − 1)``, c = rgb/255.

    Examples
    --------
    >>> decode_normals([128, 128, 255]).round(4)
    array([0.0039, 0.0039, 1.    ])
    """
    rgb = np.asarray(rgb)
    if rgb.dtype != np.uint8:
        rgb = as_finite_array("rgb", rgb)
        if np.any((rgb < 0) | (rgb > 255)):
            raise ValueError("rgb must hold values in [0, 255]")
    n = 2.0 * as_vectors("rgb", rgb) / 255.0 - 1.0
    length = np.linalg.norm(n, axis=-1, keepdims=True)
    return n / np.where(length > 0, length, 1.0)


def diffuse_tangent_space(N: ArrayLike, L: ArrayLike, kd: float = 0.7
                          ) -> NDArray[np.float64]:
    """Return the bump shader's colour: ``kd · max(N · normalize(L), 0)``.

    Parameters
    ----------
    N : (..., 3) array_like
        Unit normals in tangent space (decoded from the normal map).
    L : (..., 3) array_like
        Directions to the light in tangent space, any nonzero length.
    kd : float, default: 0.7
        The diffuse product (light × material), 0.7 grey in the lecture.

    Returns
    -------
    (...) ndarray
        Grey levels in [0, kd].

    Examples
    --------
    >>> diffuse_tangent_space([0, 0, 1], [0, 3, 4])
    array(0.56)
    """
    N = as_vectors("N", N, unit=True, atol=1e-3)
    L = as_vectors("L", L, nonzero=True, atol=1e-12)
    kd = check_positive("kd", kd, allow_zero=True)
    cosine = np.sum(N * _unit(L), axis=-1)
    return np.asarray(kd * np.maximum(cosine, 0.0))


def emboss(d: ArrayLike, toward: tuple[int, int] = (1, 1), strength: float = 1.0
           ) -> NDArray[np.float64]:
    """Emboss a height map: ``0.5 + strength · (d − d one step towards the light)``.

    The lecture's two-pass recipe: draw the heights, subtract a copy shifted by a pixel
    towards the light, add mid-grey, clip to [0, 1]. Slopes that face the light (heights
    falling towards it) turn bright, slopes facing away dark, flat parts mid-grey.

    Parameters
    ----------
    d : (H, W) array_like
    toward : (int, int), default: (1, 1)
        The (rows, columns) step towards the light; beyond the border the edge value
        is used.
    strength : float, default: 1.0

    Returns
    -------
    (H, W) ndarray in [0, 1]

    Examples
    --------
    >>> emboss([[0, 0, 1, 1]] * 2, toward=(0, 1))
    array([[0.5, 0. , 0.5, 0.5],
           [0.5, 0. , 0.5, 0.5]])
    """
    d = _heights(d)
    dr, dc = (check_int("toward", o) for o in toward)
    strength = float(as_finite_array("strength", strength, ndim=0))
    h, w = d.shape
    rows = np.clip(np.arange(h) + dr, 0, h - 1)
    cols = np.clip(np.arange(w) + dc, 0, w - 1)
    return np.clip(0.5 + strength * (d - d[rows][:, cols]), 0.0, 1.0)


def image_heights(name: str = "brick", *, size: int | None = 256, smooth: float = 1.0
                  ) -> NDArray[np.float64]:
    """Heights in [0, 1] from a scikit-image sample image (bright = high).

    Parameters
    ----------
    name : str, default: "brick"
        One of :data:`IMAGE_NAMES` (they ship with scikit-image; nothing downloads).
    size : int or None, default: 256
        Resample to size×size (None keeps the image's shape).
    smooth : float, default: 1.0
        Gaussian blur sigma in pixels before use (0: none); raw photographs are noisy.

    Examples
    --------
    >>> d = image_heights("moon", size=64)
    >>> d.shape, 0.0 <= float(d.min()) < float(d.max()) <= 1.0
    ((64, 64), True)
    """
    check_choice("name", name, IMAGE_NAMES)
    smooth = check_positive("smooth", smooth, allow_zero=True)
    from skimage import data, transform
    from skimage.filters import gaussian

    image = np.asarray(getattr(data, name)(), dtype=float)
    if image.ndim == 3:
        image = image[..., :3].mean(axis=-1)
    image = (image - image.min()) / max(float(np.ptp(image)), 1e-12)
    image = image[::-1]  # photographs store the top row first; heights have rows along +y
    if size is not None:
        size = check_int("size", size, minimum=2)
        image = transform.resize(image, (size, size), anti_aliasing=True)
    if smooth > 0:
        image = gaussian(image, sigma=smooth)
    return np.clip(image, 0.0, 1.0)
