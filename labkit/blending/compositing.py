"""The frame buffer's blending arithmetic (lecture 3): blend factors, equations, *over*.

Colours are RGBA floats in ``[0, 1]`` with shape ``(..., 4)``. :func:`blend` is
``gl.blendFunc`` / ``gl.blendFuncSeparate`` / ``gl.blendEquation``: every factor, every
equation, the result clamped as a fixed-point frame buffer clamps it. :func:`over` is
Porter and Duff's *over* for straight and premultiplied alpha, :func:`canvas_on_page`
what a browser shows of a WebGL canvas.

Examples
--------
The lecture's example, a half-transparent red polygon over an opaque grey:

>>> blend([1, 0, 0, 0.5], [0.5, 0.5, 0.5, 1], "SRC_ALPHA", "ONE_MINUS_SRC_ALPHA")
array([0.75, 0.25, 0.25, 0.75])
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import as_finite_array, check_choice

__all__ = ["EQUATIONS", "FACTORS", "blend", "canvas_on_page", "over", "over_premultiplied",
           "premultiply", "unpremultiply"]

#: Every factor ``gl.blendFunc`` accepts, in the order of the GL specification's table.
FACTORS = (
    "ZERO", "ONE",
    "SRC_COLOR", "ONE_MINUS_SRC_COLOR", "DST_COLOR", "ONE_MINUS_DST_COLOR",
    "SRC_ALPHA", "ONE_MINUS_SRC_ALPHA", "DST_ALPHA", "ONE_MINUS_DST_ALPHA",
    "CONSTANT_COLOR", "ONE_MINUS_CONSTANT_COLOR", "CONSTANT_ALPHA", "ONE_MINUS_CONSTANT_ALPHA",
    "SRC_ALPHA_SATURATE",
)
#: The equations of ``gl.blendEquation`` (MIN and MAX ignore the factors, as in GL).
EQUATIONS = ("ADD", "SUBTRACT", "REVERSE_SUBTRACT", "MIN", "MAX")


def _rgba(name: str, value: ArrayLike) -> NDArray[np.float64]:
    """Return `value` as RGBA ``(..., 4)`` in [0, 1], or raise an error naming `name`."""
    array = as_finite_array(name, value)
    if array.ndim == 0 or array.shape[-1] != 4:
        raise ValueError(f"{name} must be RGBA colours of shape (..., 4); got shape "
                         f"{array.shape}")
    if array.size and (array.min() < 0.0 or array.max() > 1.0):
        raise ValueError(f"{name} must lie in [0, 1] (a frame buffer stores nothing else); "
                         f"got values from {array.min():g} to {array.max():g}")
    return array


def _factor(name: str, src: NDArray, dst: NDArray, constant: NDArray) -> NDArray[np.float64]:
    """Return the four-component factor called `name` (already validated)."""
    one = np.ones_like(src)
    if name == "SRC_ALPHA_SATURATE":
        f = np.minimum(src[..., 3:], 1.0 - dst[..., 3:])
        return np.concatenate([np.broadcast_to(f, src[..., :3].shape), one[..., 3:]], axis=-1)
    base = name.removeprefix("ONE_MINUS_")
    value = {
        "ZERO": 0.0 * one, "ONE": one,
        "SRC_COLOR": src, "DST_COLOR": dst, "CONSTANT_COLOR": constant * one,
        "SRC_ALPHA": src[..., 3:] * one, "DST_ALPHA": dst[..., 3:] * one,
        "CONSTANT_ALPHA": constant[..., 3:] * one,
    }[base]
    return 1.0 - value if name.startswith("ONE_MINUS_") else value


def _equation(eq: str, a: NDArray, b: NDArray, fa: NDArray, fb: NDArray) -> NDArray:
    """``gl.blendEquation``: combine source `a` and destination `b` with their factors."""
    if eq == "ADD":
        return fa * a + fb * b
    if eq == "SUBTRACT":
        return fa * a - fb * b
    if eq == "REVERSE_SUBTRACT":
        return fb * b - fa * a
    return np.minimum(a, b) if eq == "MIN" else np.maximum(a, b)


def blend(src: ArrayLike, dst: ArrayLike, sfactor: str = "SRC_ALPHA",
          dfactor: str = "ONE_MINUS_SRC_ALPHA", *, sfactor_alpha: str | None = None,
          dfactor_alpha: str | None = None, equation: str = "ADD",
          equation_alpha: str | None = None, constant: ArrayLike = (0.0, 0.0, 0.0, 0.0)
          ) -> NDArray[np.float64]:
    """Blend a source fragment into the frame buffer, as ``gl.blendFunc`` does.

    ``C' = S ⊙ src ∘ D ⊙ dst`` per component, where ``∘`` is the equation (``+`` for
    ADD) and ``S``, ``D`` the source and destination factors; the result is clamped to
    [0, 1] as a fixed-point frame buffer stores it.

    Parameters
    ----------
    src, dst : (..., 4) array_like
        Source (the incoming fragment) and destination (the frame buffer) RGBA in
        [0, 1]; they broadcast against each other.
    sfactor, dfactor : str, default: "SRC_ALPHA", "ONE_MINUS_SRC_ALPHA"
        Names from :data:`FACTORS`, as in ``gl.blendFunc`` without the ``gl.``.
    sfactor_alpha, dfactor_alpha : str, optional
        Separate factors for the alpha component (``gl.blendFuncSeparate``); default:
        the colour factors.
    equation, equation_alpha : str, default: "ADD"
        From :data:`EQUATIONS` (``gl.blendEquationSeparate``); MIN and MAX use no
        factors.
    constant : (4,) array_like, default: (0, 0, 0, 0)
        ``gl.blendColor``, for the CONSTANT_* factors.

    Returns
    -------
    (..., 4) ndarray
        The new frame-buffer colour.

    Raises
    ------
    ValueError
        For an unknown factor or equation (the message lists the valid ones), or colours
        outside [0, 1] or not of shape (..., 4).

    Examples
    --------
    >>> blend([0.2, 0.4, 0.6, 1.0], [0.5, 0.5, 0.5, 1.0], "ONE", "ONE")
    array([0.7, 0.9, 1. , 1. ])
    >>> blend([1, 0, 0, 0.5], [0, 0, 1, 1], "SRC_ALPHA", "ONE_MINUS_SRC_ALPHA",
    ...       sfactor_alpha="ONE", dfactor_alpha="ONE_MINUS_SRC_ALPHA")
    array([0.5, 0. , 0.5, 1. ])
    >>> blend([1, 0, 0, 1], [0, 0, 1, 1], "SRC_ALPA", "ONE")
    Traceback (most recent call last):
    ...
    ValueError: sfactor must be one of 'ZERO', 'ONE', 'SRC_COLOR', ...; got 'SRC_ALPA'
    """
    src_a, dst_a = _rgba("src", src), _rgba("dst", dst)
    const = _rgba("constant", constant)
    if const.shape != (4,):
        raise ValueError(f"constant must be one RGBA colour of shape (4,); got {const.shape}")
    names = {"sfactor": sfactor, "dfactor": dfactor,
             "sfactor_alpha": sfactor if sfactor_alpha is None else sfactor_alpha,
             "dfactor_alpha": dfactor if dfactor_alpha is None else dfactor_alpha}
    for key, value in names.items():
        check_choice(key, value, FACTORS)
    eq_rgb = check_choice("equation", equation, EQUATIONS)
    eq_a = check_choice("equation_alpha", equation if equation_alpha is None else equation_alpha,
                        EQUATIONS)
    src_a, dst_a = np.broadcast_arrays(src_a, dst_a)
    s_rgb = _factor(names["sfactor"], src_a, dst_a, const)
    d_rgb = _factor(names["dfactor"], src_a, dst_a, const)
    s_a = _factor(names["sfactor_alpha"], src_a, dst_a, const)
    d_a = _factor(names["dfactor_alpha"], src_a, dst_a, const)
    s = np.concatenate([s_rgb[..., :3], s_a[..., 3:]], axis=-1)
    d = np.concatenate([d_rgb[..., :3], d_a[..., 3:]], axis=-1)
    out = np.empty_like(src_a)
    for channels, eq in ((slice(0, 3), eq_rgb), (slice(3, 4), eq_a)):
        a, b = src_a[..., channels], dst_a[..., channels]
        fa, fb = s[..., channels], d[..., channels]
        out[..., channels] = _equation(eq, a, b, fa, fb)
    return np.clip(out, 0.0, 1.0)


def premultiply(rgba: ArrayLike) -> NDArray[np.float64]:
    """Straight RGBA to premultiplied: ``(αR, αG, αB, α)``.

    Examples
    --------
    >>> premultiply([1.0, 0.5, 0.0, 0.5])
    array([0.5 , 0.25, 0.  , 0.5 ])
    """
    c = _rgba("rgba", rgba)
    return np.concatenate([c[..., :3] * c[..., 3:], c[..., 3:]], axis=-1)


def unpremultiply(rgba: ArrayLike) -> NDArray[np.float64]:
    """Premultiplied RGBA to straight; a fully transparent pixel becomes (0, 0, 0, 0).

    Examples
    --------
    >>> unpremultiply([0.5, 0.25, 0.0, 0.5])
    array([1. , 0.5, 0. , 0.5])
    """
    c = _rgba("rgba", rgba)
    alpha = c[..., 3:]
    safe = np.where(alpha > 0, alpha, 1.0)
    rgb = np.where(alpha > 0, np.clip(c[..., :3] / safe, 0.0, 1.0), 0.0)
    return np.concatenate([rgb, alpha], axis=-1)


def over_premultiplied(src: ArrayLike, dst: ArrayLike) -> NDArray[np.float64]:
    """Porter–Duff *over* for premultiplied RGBA: ``src + (1 − α_src)·dst``.

    The same formula holds for all four components, which is why premultiplied alpha
    composites with a single ``blendFunc(ONE, ONE_MINUS_SRC_ALPHA)``.

    Parameters
    ----------
    src, dst : (..., 4) array_like
        Premultiplied colours in [0, 1] (each colour component at most its alpha).

    Examples
    --------
    >>> over_premultiplied([0.5, 0.0, 0.0, 0.5], [0.0, 0.0, 1.0, 1.0])
    array([0.5, 0. , 0.5, 1. ])
    """
    s, d = _rgba("src", src), _rgba("dst", dst)
    return np.clip(s + (1.0 - s[..., 3:]) * d, 0.0, 1.0)


def over(src: ArrayLike, dst: ArrayLike, *, premultiplied: bool = False
         ) -> NDArray[np.float64]:
    """Porter–Duff *over*: `src` in front of `dst`, for straight or premultiplied alpha.

    With straight colours the result alpha is ``α_s + α_d(1 − α_s)`` and its colour the
    alpha-weighted mix divided by that alpha (straight again). Over an opaque `dst`
    this is the slide's ``R' = α₁R₁ + (1 − α₁)R₀``.

    Examples
    --------
    >>> over([0, 0, 1, 0.5], [1, 0, 0, 0.5])
    array([0.33333333, 0.        , 0.66666667, 0.75      ])
    >>> over([0, 0, 1, 0.5], [1, 1, 1, 1])
    array([0.5, 0.5, 1. , 1. ])
    """
    if premultiplied:
        return over_premultiplied(src, dst)
    return unpremultiply(over_premultiplied(premultiply(src), premultiply(dst)))


def canvas_on_page(canvas: ArrayLike, page: ArrayLike = (1.0, 1.0, 1.0), *,
                   premultiplied: bool = True) -> NDArray[np.float64]:
    """Show a WebGL canvas pixel over the page behind it, as the browser does.

    WebGL's default context has ``premultipliedAlpha: true``: the page compositor takes
    the canvas RGB as already multiplied by α and shows ``rgb + (1 − α)·page``. With
    ``premultiplied=False`` it shows ``α·rgb + (1 − α)·page``.

    Parameters
    ----------
    canvas : (..., 4) array_like
        The drawing buffer's RGBA.
    page : (3,) or (..., 3) array_like, default: white
        The page colour behind the canvas.

    Examples
    --------
    The cubet demo: one red face blended over the grey clear colour leaves
    (0.75, 0.25, 0.25) with α 0.75 in the canvas, which a white page shows as:

    >>> canvas_on_page([0.75, 0.25, 0.25, 0.75])
    array([1. , 0.5, 0.5])
    """
    c = _rgba("canvas", canvas)
    p = as_finite_array("page", page)
    if p.ndim == 0 or p.shape[-1] != 3:
        raise ValueError(f"page must be RGB colours of shape (..., 3); got shape {p.shape}")
    rgb = c[..., :3] if premultiplied else c[..., :3] * c[..., 3:]
    return np.clip(rgb + (1.0 - c[..., 3:]) * p, 0.0, 1.0)
