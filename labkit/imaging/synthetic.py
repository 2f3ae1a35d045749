"""The lecture's test images, made in numpy: the sinc hat and the aerial photograph's stand-in."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from labkit._validation import check_int, check_positive

__all__ = ["sinc_hat", "synthetic_terrain"]


def sinc_hat(size: int = 256) -> NDArray[np.float64]:
    """Make the lecture's 2-D sinc "hat": ``(1 + sin r / r) / 2``, x, y = π(8i/size − 4).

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
    """Make a hill-shaded fractal island: the lecture's aerial Honolulu image's stand-in.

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
