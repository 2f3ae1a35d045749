"""Lecture 4, imaging applications: the fragment shader as an image operator (numpy only).

Every operator here is what one fragment pass of the lecture computes, written as whole-
array numpy so it can be checked against the GLSL version pixel for pixel:

* :func:`enhance` — ``10|f(x+d,y) − f(x−d,y)| + 10|f(x,y+d) − f(x,y−d)|``;
* :func:`sobel` — gradient magnitude with the standard 1-2-1 kernel, or the lecture's
  3/1-weighted variant;
* :func:`pseudo_color` — r unchanged, g → 2g below ½ else 2 − 2g, b → 1 − b;
* :func:`convolve_by_shifts` — filtering as a sum of shifted, scaled copies (the
  "multirendering" view), equal to the direct :func:`convolve`;
* :func:`accumulate` — the accumulation buffer, in floating point;
* :func:`pack_rgba` / :func:`unpack_rgba` — four scalars per texel.

Images are ``(H, W)`` or ``(H, W, C)`` arrays, row 0 on top. Integer images are read as
8-bit (or 16-bit for ``uint16``) and scaled to [0, 1]; floats are used as they are.
Samples outside the image repeat the edge, as a texture with ``CLAMP_TO_EDGE`` does.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import as_finite_array, check_choice, check_int, check_positive

__all__ = [
    "SOBEL_WEIGHTS",
    "accumulate",
    "as_image",
    "convolve",
    "convolve_by_shifts",
    "enhance",
    "float_to_rgba8",
    "from_unorm8",
    "jitter_offsets",
    "neighbour_average",
    "pack_rgba",
    "pseudo_color",
    "rgba8_to_float",
    "shift",
    "sinc_hat",
    "sobel",
    "sobel_kernels",
    "synthetic_terrain",
    "to_unorm8",
    "unpack_rgba",
]

#: Centre weight of each Sobel variant: the standard kernel is 1-2-1, the lecture's 1-3-1.
SOBEL_WEIGHTS = {"standard": 2.0, "lecture": 3.0}


def as_image(name: str, img: ArrayLike) -> NDArray[np.float64]:
    """Check an image and return it as float64: ``(H, W)`` or ``(H, W, C)`` with C ≤ 4.

    ``uint8`` and other integer images must hold values in [0, 255] and are divided by
    255; ``uint16`` images are divided by 65535; booleans become 0 and 1; floats must be
    finite and are not rescaled.

    Examples
    --------
    >>> as_image("img", np.array([[0, 255]], dtype=np.uint8))
    array([[0., 1.]])
    >>> as_image("img", [[0, 300]])
    Traceback (most recent call last):
    ...
    ValueError: img is an integer image, so its values must lie in [0, 255]; got values ...
    >>> as_image("img", np.zeros(5))
    Traceback (most recent call last):
    ...
    ValueError: img must be 2-D or 3-D; got a 1-D array of shape (5,)
    """
    raw = np.asarray(img)
    if raw.dtype == object or raw.dtype.kind not in "biuf":
        raise TypeError(f"{name} must be a numeric image array; got dtype {raw.dtype}")
    image = as_finite_array(name, raw, ndim=(2, 3))
    _check_image_shape(name, image.shape)
    if raw.dtype.kind in "iu":
        top = 65535 if raw.dtype == np.uint16 else 255
        low, high = int(raw.min()), int(raw.max())
        if low < 0 or high > top:
            raise ValueError(f"{name} is an integer image, so its values must lie in [0, {top}]; "
                             f"got values from {low} to {high}")
        image = image / top
    return image


def _check_image_shape(name: str, shape: tuple[int, ...]) -> None:
    """A 2-D or 3-D image's shape: 1 to 4 channels, at least one pixel."""
    if len(shape) == 3 and not 1 <= shape[2] <= 4:
        raise ValueError(f"{name} must have 1 to 4 channels (H, W, C); got shape {shape}")
    if min(shape[:2]) < 1:
        raise ValueError(f"{name} must have at least one pixel; got shape {shape}")


def shift(img: ArrayLike, dx: int, dy: int) -> NDArray[np.float64]:
    """The image seen `dx` pixels to the right and `dy` pixels down: ``out[r, c] =
    img[r + dy, c + dx]``, repeating the edge outside (a clamped texture look-up).

    Examples
    --------
    >>> shift(np.array([[1.0, 2.0, 3.0]]), 1, 0)
    array([[2., 3., 3.]])
    >>> shift(np.array([[1.0, 2.0, 3.0]]), -1, 0)
    array([[1., 1., 2.]])
    """
    image = as_image("img", img)
    dx, dy = check_int("dx", dx), check_int("dy", dy)
    h, w = image.shape[:2]
    rows = np.clip(np.arange(h) + dy, 0, h - 1)
    cols = np.clip(np.arange(w) + dx, 0, w - 1)
    return image[rows][:, cols]


def _shifts(image: NDArray[np.float64], reach: int) -> dict[tuple[int, int], NDArray]:
    """All shifted copies within `reach`, keyed by (dx, dy), from one padded array."""
    pad = [(reach, reach), (reach, reach)] + [(0, 0)] * (image.ndim - 2)
    padded = np.pad(image, pad, mode="edge")
    h, w = image.shape[:2]
    return {(dx, dy): padded[reach + dy:reach + dy + h, reach + dx:reach + dx + w]
            for dy in range(-reach, reach + 1) for dx in range(-reach, reach + 1)}


def _opaque(out: NDArray[np.float64]) -> NDArray[np.float64]:
    # The lecture's shaders end with gl_FragColor.w = 1.0: an RGBA result is opaque.
    if out.ndim == 3 and out.shape[2] == 4:
        out[..., 3] = 1.0
    return out


def enhance(img: ArrayLike, *, d: int = 1, gain: float = 10.0, clip: bool = True
            ) -> NDArray[np.float64]:
    """The lecture's image enhancer: ``gain·|f(x+d,y) − f(x−d,y)| + gain·|f(x,y+d) −
    f(x,y−d)|``.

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
    """The x and y Sobel kernels as 3×3 arrays (row 0 on top, x to the right, y down).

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
    """The lecture's pseudo-colour map: r unchanged, g → 2g below ½ else 2 − 2g, b → 1 − b.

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


def sinc_hat(size: int = 256) -> NDArray[np.float64]:
    """The lecture's 2-D sinc "hat": ``(1 + sin r / r) / 2`` with x, y = π(8i/size − 4).

    Returns
    -------
    (size, size) ndarray of float64 in [0, 1]
        The lecture stores ``255·`` this in a luminance texture.

    Examples
    --------
    >>> hat = sinc_hat(256)
    >>> hat.shape, float(hat[128, 128])
    ((256, 256), 1.0)
    """
    size = check_int("size", size, minimum=2)
    t = np.pi * (8.0 * np.arange(size) / size - 4.0)
    r = np.hypot(*np.meshgrid(t, t, indexing="ij"))
    return (1.0 + np.sinc(r / np.pi)) / 2.0


def synthetic_terrain(size: int = 256, *, seed: int = 7, roughness: float = 2.2
                      ) -> NDArray[np.float64]:
    """A hill-shaded fractal island: the stand-in for the lecture's aerial Honolulu image.

    Spectral synthesis (random phases, amplitude ∝ 1/f^roughness) gives the heights; sea
    below 0 is flat and dark, land is lit from the north-west, so the picture has the
    coastlines, ridges and smooth water an aerial photograph has.

    Returns
    -------
    (size, size) ndarray of float64 in [0, 1]

    Examples
    --------
    >>> t = synthetic_terrain(64)
    >>> t.shape, bool(0.0 <= t.min() and t.max() <= 1.0)
    ((64, 64), True)
    """
    size = check_int("size", size, minimum=8)
    roughness = check_positive("roughness", roughness)
    rng = np.random.default_rng(check_int("seed", seed))
    f = np.fft.fftfreq(size)
    radius = np.hypot(*np.meshgrid(f, f, indexing="ij"))
    radius[0, 0] = 1.0
    spectrum = radius ** -roughness * np.exp(2j * np.pi * rng.random((size, size)))
    spectrum[0, 0] = 0.0
    height = np.fft.ifft2(spectrum).real
    height = (height - height.mean()) / height.std()
    yy, xx = np.mgrid[-1:1:size * 1j, -1:1:size * 1j]
    height = 0.7 * height + 2.5 * (0.6 - np.hypot(xx, yy + 0.1))  # one island, not a continent
    gy, gx = np.gradient(np.maximum(height, 0.0) * size / 20.0)
    light = np.array([-1.0, -1.0, 1.4]) / np.linalg.norm([-1.0, -1.0, 1.4])
    shade = (-gx * light[0] - gy * light[1] + light[2]) / np.sqrt(gx * gx + gy * gy + 1)
    land = (0.25 + 0.6 * np.clip(shade, 0.0, 1.0)) * (0.8 + 0.1 * np.tanh(height))
    sea = 0.18 + 0.05 * np.tanh(2.0 * height)                  # lighter over the shallows
    return np.clip(np.where(height > 0.0, land, sea), 0.0, 1.0)


def _check_kernel(kernel: ArrayLike) -> NDArray[np.float64]:
    k = as_finite_array("kernel", kernel, ndim=2)
    if k.shape[0] % 2 == 0 or k.shape[1] % 2 == 0:
        raise ValueError(f"kernel must have odd height and width so it has a centre; got "
                         f"shape {k.shape}")
    return k


def convolve_by_shifts(img: ArrayLike, kernel: ArrayLike) -> NDArray[np.float64]:
    """Filter by adding shifted, scaled copies: ``Σ k[i, j] · shift(img, j − cx, i − cy)``.

    This is the lecture's multirendering view of a filter: each kernel entry is one
    render of the image moved by a texel and weighted, summed in an accumulation
    buffer. `kernel` is applied as a correlation (not flipped), as a fragment shader
    that reads ``texture(x + dx, y + dy)`` with weight ``k`` does.

    Parameters
    ----------
    img : (H, W) or (H, W, C) array_like
    kernel : (KH, KW) array_like with odd KH and KW

    Examples
    --------
    >>> convolve_by_shifts(np.array([[0.0, 1.0, 0.0]]), [[1, 2, 3]])
    array([[3., 2., 1.]])
    """
    image = as_image("img", img)
    k = _check_kernel(kernel)
    cy, cx = k.shape[0] // 2, k.shape[1] // 2
    copies = _shifts(image, max(cx, cy))
    out = np.zeros_like(image)
    for (i, j), weight in np.ndenumerate(k):
        if weight != 0.0:
            out += weight * copies[(j - cx, i - cy)]
    return out


def convolve(img: ArrayLike, kernel: ArrayLike) -> NDArray[np.float64]:
    """The same filter computed directly: each output pixel is the dot product of the
    kernel with the window around it (edge repeated). Equals :func:`convolve_by_shifts`.

    Examples
    --------
    >>> img = np.random.default_rng(0).random((6, 5))
    >>> k = [[0, 1, 0], [1, -4, 1], [0, 1, 0]]
    >>> bool(np.allclose(convolve(img, k), convolve_by_shifts(img, k)))
    True
    """
    image = as_image("img", img)
    k = _check_kernel(kernel)
    cy, cx = k.shape[0] // 2, k.shape[1] // 2
    pad = [(cy, cy), (cx, cx)] + [(0, 0)] * (image.ndim - 2)
    windows = np.lib.stride_tricks.sliding_window_view(np.pad(image, pad, mode="edge"),
                                                       k.shape, axis=(0, 1))
    return np.einsum("...ij,ij->...", windows, k)


def neighbour_average(img: ArrayLike, iterations: int = 1) -> NDArray[np.float32]:
    """The ping-pong demo: replace each texel by the mean of its 4 neighbours, repeatedly.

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


def accumulate(frames: Sequence[ArrayLike] | ArrayLike,
               weights: ArrayLike | None = None) -> NDArray[np.float64]:
    """The accumulation buffer in floating point: the (weighted) mean of `frames`.

    Parameters
    ----------
    frames : sequence of (H, W[, C]) images, or an (N, H, W[, C]) array
        uint8 frames are read as k/255 before adding, so no 8-bit rounding builds up.
    weights : (N,) array_like, optional
        Non-negative weights, normalised to sum to 1; equal weights by default.

    Returns
    -------
    (H, W[, C]) ndarray of float64

    Examples
    --------
    >>> a = np.zeros((1, 2), np.uint8); b = np.full((1, 2), 255, np.uint8)
    >>> accumulate([a, b])
    array([[0.5, 0.5]])
    >>> accumulate([a, b], weights=[3, 1])
    array([[0.25, 0.25]])
    """
    if isinstance(frames, np.ndarray) and frames.ndim in (3, 4):
        frames = list(frames)
    if not isinstance(frames, (list, tuple)) or not frames:
        raise ValueError("frames must be a non-empty sequence of images; got "
                         f"{type(frames).__name__}")
    # The equal mean of 8-bit renders (what a scene accumulates) adds them as integers:
    # converting each to float first cost more than the renders' read-back.
    rendered = weights is None and all(
        isinstance(f, np.ndarray) and f.dtype == np.uint8 and f.ndim in (2, 3) for f in frames)
    if rendered:
        _check_image_shape("frames[0]", frames[0].shape)  # any uint8 value is in range
        images = list(frames)
    else:
        images = [as_image(f"frames[{i}]", f) for i, f in enumerate(frames)]
    for i, image in enumerate(images[1:], start=1):
        if image.shape != images[0].shape:
            raise ValueError(f"frames must all have one shape; frames[0] is {images[0].shape}"
                             f" but frames[{i}] is {image.shape}")
    if rendered:
        return np.sum(images, axis=0, dtype=np.uint32) / (255.0 * len(images))
    if weights is None:
        w = np.full(len(images), 1.0 / len(images))
    else:
        w = as_finite_array("weights", weights, ndim=1)
        if w.shape[0] != len(images):
            raise ValueError(f"weights must have one entry per frame ({len(images)}); got "
                             f"{w.shape[0]}")
        if np.any(w < 0) or w.sum() <= 0:
            raise ValueError("weights must be non-negative with a positive sum; got "
                             f"{w.tolist()}")
        w = w / w.sum()
    total = np.zeros_like(images[0])
    for weight, image in zip(w, images, strict=True):
        total += weight * image
    return total


def jitter_offsets(samples: int, *, seed: int = 0) -> NDArray[np.float64]:
    """Sub-pixel offsets for jittered antialiasing: one random point in each cell of a
    ⌈√n⌉ × ⌈√n⌉ grid over the pixel (stratified), in pixels, each in [−½, ½).

    Returns
    -------
    (samples, 2) ndarray of float64
        ``(dx, dy)``; a single sample is the pixel centre (0, 0).

    Examples
    --------
    >>> jitter_offsets(1)
    array([[0., 0.]])
    >>> o = jitter_offsets(16)
    >>> o.shape, bool(np.all(np.abs(o) <= 0.5))
    ((16, 2), True)
    """
    samples = check_int("samples", samples, minimum=1)
    if samples == 1:
        return np.zeros((1, 2))
    rng = np.random.default_rng(check_int("seed", seed))
    side = int(np.ceil(np.sqrt(samples)))
    cells = np.array([(i, j) for j in range(side) for i in range(side)], dtype=float)
    chosen = cells[np.sort(rng.permutation(len(cells))[:samples])]
    return (chosen + rng.random((samples, 2))) / side - 0.5


def pack_rgba(values: ArrayLike) -> NDArray[np.float64]:
    """Pack four scalars into each RGBA texel: columns 4k … 4k+3 become texel k's r, g, b, a.

    Parameters
    ----------
    values : (H, W) array_like with W a multiple of 4

    Returns
    -------
    (H, W // 4, 4) ndarray of float64

    Examples
    --------
    >>> pack_rgba(np.arange(8.0).reshape(1, 8))
    array([[[0., 1., 2., 3.],
            [4., 5., 6., 7.]]])
    """
    array = as_finite_array("values", values, ndim=2)
    if array.shape[1] % 4:
        raise ValueError(f"values must have a width that is a multiple of 4 to fill RGBA "
                         f"texels; got shape {array.shape}")
    return array.reshape(array.shape[0], array.shape[1] // 4, 4)


def unpack_rgba(packed: ArrayLike) -> NDArray[np.float64]:
    """Undo :func:`pack_rgba`: ``(H, K, 4)`` texels back to ``(H, 4K)`` scalars.

    Examples
    --------
    >>> unpack_rgba([[[0, 1, 2, 3], [4, 5, 6, 7]]])
    array([[0., 1., 2., 3., 4., 5., 6., 7.]])
    """
    array = as_finite_array("packed", packed, ndim=3)
    if array.shape[2] != 4:
        raise ValueError(f"packed must have shape (H, K, 4), four scalars a texel; got "
                         f"{array.shape}")
    return array.reshape(array.shape[0], 4 * array.shape[1])


def float_to_rgba8(x: ArrayLike) -> NDArray[np.uint8]:
    """Store floats in [0, 1) in the four 8-bit channels of an RGBA8 texel, losslessly.

    The four bytes are the first four base-256 digits of x: ``r = ⌊256x⌋ mod 256``,
    ``g = ⌊256²x⌋ mod 256``, ``b = ⌊256³x⌋ mod 256``, ``a = ⌊256⁴x⌋ mod 256``, the most
    significant first. That is 32 bits of fixed point: every x that is a multiple of
    2⁻³² (float32 values of [2⁻⁸, 1) all are) comes back exactly from
    :func:`rgba8_to_float`; others lose what lies beyond the 32nd bit. An 8-bit frame
    buffer can then carry a GPGPU result to the CPU without the 1/510 rounding.

    Parameters
    ----------
    x : (...) array_like of floats in [0, 1)

    Returns
    -------
    (..., 4) ndarray of uint8

    Examples
    --------
    >>> float_to_rgba8([0.5, 1 / 3]).tolist()
    [[128, 0, 0, 0], [85, 85, 85, 85]]
    """
    values = as_finite_array("x", x)
    if values.size and (values.min() < 0.0 or values.max() >= 1.0):
        raise ValueError(f"x must lie in [0, 1), the range four base-256 digits hold; got "
                         f"values from {values.min()} to {values.max()}")
    # exact in float64: x·2³² < 2³², an integer part the mantissa holds
    fixed = np.floor(np.ldexp(values, 32)).astype(np.uint64)
    shifts = np.array([24, 16, 8, 0], dtype=np.uint64)
    return ((fixed[..., None] >> shifts) & np.uint64(255)).astype(np.uint8)


def rgba8_to_float(rgba: ArrayLike) -> NDArray[np.float64]:
    """Undo :func:`float_to_rgba8`: ``r/256 + g/256² + b/256³ + a/256⁴``.

    Examples
    --------
    >>> rgba8_to_float([[128, 0, 0, 0], [255, 255, 255, 255]]) == [0.5, 1 - 2.0 ** -32]
    array([ True,  True])
    """
    texels = np.asarray(rgba)
    if texels.ndim == 0 or texels.shape[-1] != 4:
        raise ValueError(f"rgba must have shape (..., 4); got {texels.shape}")
    if texels.dtype.kind not in "iu" or (texels.size and (texels.min() < 0
                                                          or texels.max() > 255)):
        raise ValueError(f"rgba must hold bytes, integers 0…255; got {texels.dtype} values")
    weights = 256.0 ** -np.arange(1, 5)
    return texels.astype(np.float64) @ weights


def to_unorm8(values: ArrayLike, low: float, high: float) -> NDArray[np.uint8]:
    """Store `values` as an 8-bit frame buffer does: map [low, high] to 0…255, rounding.

    The round trip through :func:`from_unorm8` is off by at most ``(high − low)/510``.

    Examples
    --------
    >>> to_unorm8([-1.0, 0.0, 1.0], -1.0, 1.0)
    array([  0, 128, 255], dtype=uint8)
    """
    array = as_finite_array("values", values)
    if not high > low:
        raise ValueError(f"high must be greater than low; got low={low!r}, high={high!r}")
    unit = np.clip((array - low) / (high - low), 0.0, 1.0)
    return np.rint(unit * 255.0).astype(np.uint8)


def from_unorm8(codes: ArrayLike, low: float, high: float) -> NDArray[np.float64]:
    """Read 8-bit codes back into [low, high] (the inverse of :func:`to_unorm8`).

    Examples
    --------
    >>> from_unorm8([0, 255], -1.0, 1.0)
    array([-1.,  1.])
    """
    array = np.asarray(codes, dtype=np.float64)
    return low + (high - low) * array / 255.0
