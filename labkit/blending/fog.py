"""OpenGL 2.1's fixed-function fog: the fog factor of a distance, and a fogged colour."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import as_finite_array, check_choice, check_positive

__all__ = ["FOG_MODES", "apply_fog", "fog_factor"]

#: The fixed-function fog modes.
FOG_MODES = ("linear", "exp", "exp2")


def fog_factor(z: ArrayLike, mode: str = "linear", *, start: float = 0.0, end: float = 1.0,
               density: float = 1.0) -> NDArray[np.float64]:
    """OpenGL's fixed-function fog factor f (1: no fog, 0: all fog), clamped to [0, 1].

    ``linear``: ``(end − z)/(end − start)``; ``exp``: ``e^(−density·z)``; ``exp2``:
    ``e^(−(density·z)²)``, with z the distance from the eye.

    Parameters
    ----------
    z : array_like
        Eye distances (any shape).
    mode : {"linear", "exp", "exp2"}, default: "linear"
    start, end : float, default: 0, 1
        Where linear fog begins and where it is complete (``end != start``).
    density : float, default: 1
        For the exponential modes, ``>= 0``.

    Examples
    --------
    >>> fog_factor([0.0, 0.5, 1.0, 2.0])
    array([1. , 0.5, 0. , 0. ])
    >>> fog_factor(1.0, "exp2", density=1.0)
    array(0.36787944)
    """
    d = as_finite_array("z", z)
    check_choice("mode", mode, FOG_MODES)
    if mode == "linear":
        start, end = float(start), float(end)
        if not (np.isfinite(start) and np.isfinite(end)) or end == start:
            raise ValueError(f"start and end must be finite and differ for linear fog; got "
                             f"start={start!r}, end={end!r}")
        f = (end - d) / (end - start)
    else:
        k = check_positive("density", density, allow_zero=True)
        f = np.exp(-k * d) if mode == "exp" else np.exp(-((k * d) ** 2))
    return np.asarray(np.clip(f, 0.0, 1.0))


def apply_fog(color: ArrayLike, z: ArrayLike, fog_color: ArrayLike = (0.5, 0.5, 0.5),
              mode: str = "linear", *, start: float = 0.0, end: float = 1.0,
              density: float = 1.0) -> NDArray[np.float64]:
    """Fog a colour: ``C' = f·C + (1 − f)·C_fog``, f from :func:`fog_factor`.

    Parameters
    ----------
    color : (..., 3) or (..., 4) array_like
        Colours in [0, 1]; an alpha channel is left as it is (as OpenGL's fog does).
    z : (...) array_like
        Eye distances, broadcasting against ``color[..., 0]``.
    fog_color : (3,) array_like, default: grey

    Examples
    --------
    >>> apply_fog([1.0, 0.0, 0.0], 0.25, (0.0, 0.0, 1.0))
    array([0.75, 0.  , 0.25])
    """
    c = as_finite_array("color", color)
    if c.ndim == 0 or c.shape[-1] not in (3, 4):
        raise ValueError(f"color must have shape (..., 3) or (..., 4); got {c.shape}")
    if c.size and (c.min() < 0 or c.max() > 1):
        raise ValueError(f"color must lie in [0, 1]; got values from {c.min():g} to "
                         f"{c.max():g}")
    fog = as_finite_array("fog_color", fog_color)
    if fog.shape != (3,):
        raise ValueError(f"fog_color must be one RGB colour of shape (3,); got {fog.shape}")
    f = fog_factor(z, mode, start=start, end=end, density=density)[..., None]
    out = c.copy()
    out[..., :3] = f * c[..., :3] + (1.0 - f) * fog
    return out
