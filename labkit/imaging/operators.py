"""The lecture's image operators, each what one fragment pass computes, in whole-array numpy.

Each is checked against its GLSL version pixel for pixel:

* :func:`enhance` — ``10|f(x+d,y) − f(x−d,y)| + 10|f(x,y+d) − f(x,y−d)|``;
* :func:`sobel` — gradient magnitude with the standard 1-2-1 kernel, or the lecture's
  3/1-weighted variant;
* :func:`pseudo_color` — r unchanged, g → 2g below ½ else 2 − 2g, b → 1 − b;
* :func:`neighbour_average` — the ping-pong demo's 4-neighbour mean, iterated.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import check_choice, check_int, check_positive
from labkit.imaging.convolution import convolve_by_shifts
from labkit.imaging.images import _shifts, as_image, shift

__all__ = ["SOBEL_WEIGHTS", "enhance", "neighbour_average", "pseudo_color", "sobel",
           "sobel_kernels"]


#: Centre weight of each Sobel variant: the standard kernel is 1-2-1, the lecture's 1-3-1.
SOBEL_WEIGHTS = {"standard": 2.0, "lecture": 3.0}


def _opaque(out: NDArray[np.float64]) -> NDArray[np.float64]:
    # The lecture's shaders end with gl_FragColor.w = 1.0: an RGBA result is opaque.
    if out.ndim == 3 and out.shape[2] == 4:
        out[..., 3] = 1.0
    return out


def enhance(img: ArrayLike, *, d: int = 1, gain: float = 10.0, clip: bool = True
            ) -> NDArray[np.float64]:
    """Apply the lecture's image enhancer.

    ``gain·|f(x+d,y) − f(x−d,y)| + gain·|f(x,y+d) − f(x,y−d)|``.

    Parameters
    ----------
    img : (H, W) or (H, W, C) array_like
        The image; every channel is enhanced on its own (an alpha channel becomes 1).
    d : int, default: 1
        The texel spacing, in pixels (the shader's ``d = 1.0/256.0`` on a 256² texture).
    gain : float, default: 10.0
    clip : bool, default: True
        Clamp to [0, 1] as writing to an 8-bit frame buffer does.

    Returns
    -------
    (H, W) or (H, W, C) ndarray of float64

    Examples
    --------
    >>> enhance(np.array([[0.0, 0.0, 0.05, 0.05]]))
    array([[0. , 0.5, 0.5, 0. ]])
    """
    image = as_image("img", img)
    d = check_int("d", d, minimum=1)
    gain = check_positive("gain", gain, allow_zero=True)
    out = gain * (np.abs(shift(image, d, 0) - shift(image, -d, 0))
                  + np.abs(shift(image, 0, d) - shift(image, 0, -d)))
    return _opaque(np.clip(out, 0.0, 1.0) if clip else out)


def sobel_kernels(weights: str = "standard") -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Return the x and y Sobel kernels as 3×3 arrays (row 0 on top, x right, y down).

    ``"standard"`` has centre weight 2 (1-2-1), ``"lecture"`` the slide's weight 3 (1-3-1).

    Examples
    --------
    >>> kx, ky = sobel_kernels()
    >>> kx
    array([[-1.,  0.,  1.],
           [-2.,  0.,  2.],
           [-1.,  0.,  1.]])
    >>> bool(np.all(ky == kx.T))
    True
    """
    centre = SOBEL_WEIGHTS[check_choice("weights", weights, SOBEL_WEIGHTS)]
    kx = np.outer([1.0, centre, 1.0], [-1.0, 0.0, 1.0])
    return kx, kx.T.copy()


def sobel(img: ArrayLike, *, weights: str = "standard") -> NDArray[np.float64]:
    """Gradient magnitude ``√(gx² + gy²)`` by the Sobel operator, unnormalised.

    Parameters
    ----------
    img : (H, W) or (H, W, C) array_like
    weights : {"standard", "lecture"}, default: "standard"
        The standard 1-2-1 smoothing, or the lecture's 3 (centre) and 1 (diagonals).

    Returns
    -------
    ndarray of float64, the shape of `img`
        Not clipped: on a [0, 1] image it reaches 4√2 with the standard kernel
        (``skimage.filters.sobel`` divides by 4√2).

    Examples
    --------
    >>> step = np.array([[0.0, 0.0, 1.0, 1.0]] * 3)
    >>> sobel(step)
    array([[0., 4., 4., 0.],
           [0., 4., 4., 0.],
           [0., 4., 4., 0.]])
    """
    image = as_image("img", img)
    kx, ky = sobel_kernels(weights)
    gx = convolve_by_shifts(image, kx)
    gy = convolve_by_shifts(image, ky)
    return _opaque(np.sqrt(gx * gx + gy * gy))


def pseudo_color(img: ArrayLike) -> NDArray[np.float64]:
    """Map colours as the lecture does: r kept, g → 2g below ½ else 2 − 2g, b → 1 − b.

    Parameters
    ----------
    img : (H, W) or (H, W, 3|4) array_like
        A luminance image (used for all three channels, as a luminance texture is read),
        or an RGB(A) image whose r, g, b are mapped as the shader maps them.

    Returns
    -------
    (H, W, 3) ndarray of float64, or (H, W, 4) for an RGBA `img`
        The mapped colours; an RGBA image keeps its α channel unchanged.

    Examples
    --------
    >>> pseudo_color(np.array([[0.0, 0.25, 0.5, 1.0]]))[0]
    array([[0.  , 0.  , 1.  ],
           [0.25, 0.5 , 0.75],
           [0.5 , 1.  , 0.5 ],
           [1.  , 0.  , 0.  ]])
    >>> pseudo_color(np.array([[[0.2, 0.2, 0.2, 0.4]]]))[0, 0]   # α passes through
    array([0.2, 0.4, 0.8, 0.4])
    """
    image = as_image("img", img)
    if image.ndim == 2:
        image = np.repeat(image[..., None], 3, axis=2)
    elif image.shape[2] not in (3, 4):
        raise ValueError(f"img must be (H, W) luminance or (H, W, 3|4) colour; got shape "
                         f"{image.shape}")
    out = image.copy()
    g = image[..., 1]
    out[..., 1] = np.where(g < 0.5, 2.0 * g, 2.0 - 2.0 * g)
    out[..., 2] = 1.0 - image[..., 2]
    return out


def neighbour_average(img: ArrayLike, iterations: int = 1) -> NDArray[np.float32]:
    """Replace each texel by the mean of its 4 neighbours, repeatedly (the ping-pong demo).

    Computed in float32 in the order a fragment shader adds, ``0.25·(((r + l) + u) +
    d)``, so a float render-to-texture iteration matches it bit for bit.

    Examples
    --------
    >>> neighbour_average(np.array([[0.0, 1.0, 0.0]]), 1)
    array([[0.25, 0.5 , 0.25]], dtype=float32)
    """
    image = as_image("img", img).astype(np.float32)
    iterations = check_int("iterations", iterations, minimum=0)
    quarter = np.float32(0.25)
    for _ in range(iterations):
        c = _shifts(image, 1)
        image = quarter * (((c[(1, 0)] + c[(-1, 0)]) + c[(0, -1)]) + c[(0, 1)])
    return image
