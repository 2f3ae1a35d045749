"""Argument checks shared by every labkit module.

Each check names the parameter, states the rule and shows what was received, in the
style ``N must have shape (..., 3); got (4, 2)``.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "as_finite_array",
    "as_vectors",
    "check_choice",
    "check_int",
    "check_positive",
    "check_shape",
]


def _describe(value: Any) -> str:
    text = repr(value)
    if len(text) > 60:
        text = text[:57] + "..."
    return f"{text} that is a {type(value).__name__}"


def as_finite_array(name: str, value: ArrayLike, *, ndim: int | Iterable[int] | None = None,
                    dtype: type = np.float64) -> NDArray:
    """Convert `value` to a float array, rejecting NaN, infinity and wrong dimensionality.

    Examples
    --------
    >>> as_finite_array("d", [[0, 1], [2, 3]], ndim=2).shape
    (2, 2)
    >>> as_finite_array("d", [1.0, float("nan")])
    Traceback (most recent call last):
    ...
    ValueError: d must contain only finite values; got 1 NaN or infinite entries
    """
    try:
        array: NDArray = np.asarray(value, dtype=dtype)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{name} must be an array of numbers; got {_describe(value)}") from exc
    if ndim is not None:
        allowed = (ndim,) if isinstance(ndim, int) else tuple(ndim)
        if array.ndim not in allowed:
            rule = " or ".join(f"{n}-D" for n in allowed)
            raise ValueError(f"{name} must be {rule}; got a {array.ndim}-D array of shape "
                             f"{array.shape}")
    bad = int(np.count_nonzero(~np.isfinite(array))) if array.dtype.kind in "fc" else 0
    if bad:
        raise ValueError(f"{name} must contain only finite values; got {bad} NaN or infinite "
                         "entries")
    return array


def as_vectors(name: str, value: ArrayLike, *, unit: bool = False, nonzero: bool = False,
               atol: float = 1e-6) -> NDArray[np.float64]:
    """Convert `value` to a float64 array of 3-vectors with shape ``(..., 3)``.

    With ``unit=True`` every vector must have length 1 (within `atol`); with
    ``nonzero=True`` none may be the zero vector.

    Examples
    --------
    >>> as_vectors("N", [0, 0, 1], unit=True)
    array([0., 0., 1.])
    >>> as_vectors("N", [[1, 2], [3, 4]])
    Traceback (most recent call last):
    ...
    ValueError: N must have shape (..., 3); got (2, 2)
    >>> as_vectors("N", [0, 0, 2], unit=True)
    Traceback (most recent call last):
    ...
    ValueError: N must contain unit vectors (length 1 ± 1e-06); got length 2 at index ()
    """
    array = as_finite_array(name, value)
    if array.ndim == 0 or array.shape[-1] != 3:
        raise ValueError(f"{name} must have shape (..., 3); got {array.shape}")
    if unit or nonzero:
        length = np.linalg.norm(array, axis=-1)
        if nonzero or unit:
            zero = length < atol
            if np.any(zero):
                where = tuple(int(i) for i in np.argwhere(zero)[0])
                raise ValueError(f"{name} must not contain zero vectors; got one at index "
                                 f"{where}")
        if unit:
            off = np.abs(length - 1.0) > atol
            if np.any(off):
                index = tuple(int(i) for i in np.argwhere(off)[0]) if length.ndim else ()
                raise ValueError(f"{name} must contain unit vectors (length 1 ± {atol:g}); got "
                                 f"length {float(length[index]):.6g} at index {index}")
    return array


def check_shape(name: str, array: NDArray, shape: tuple[int | None, ...]) -> None:
    """Require ``array.shape`` to match `shape`, where ``None`` matches any size.

    Examples
    --------
    >>> check_shape("img", np.zeros((4, 4, 3)), (None, None, 3))
    >>> check_shape("img", np.zeros((4, 4)), (None, None, 3))
    Traceback (most recent call last):
    ...
    ValueError: img must have shape (H, W, 3); got (4, 4)
    """
    letters = iter("HWDCKLMN")
    rule = tuple(str(s) if s is not None else next(letters) for s in shape)
    ok = len(array.shape) == len(shape) and all(
        want is None or want == got for want, got in zip(shape, array.shape, strict=True))
    if not ok:
        raise ValueError(f"{name} must have shape ({', '.join(rule)}); got {array.shape}")


def check_choice(name: str, value: Any, allowed: Iterable[Any]) -> Any:
    """Require `value` to be one of `allowed`; the error lists the valid choices.

    Examples
    --------
    >>> check_choice("method", "numpy", ["python", "numpy", "glsl"])
    'numpy'
    >>> check_choice("method", "cuda", ["python", "numpy", "glsl"])
    Traceback (most recent call last):
    ...
    ValueError: method must be one of 'python', 'numpy', 'glsl'; got 'cuda'
    """
    options = list(allowed)
    if value not in options:
        listed = ", ".join(repr(o) for o in options)
        raise ValueError(f"{name} must be one of {listed}; got {value!r}")
    return value


def check_positive(name: str, value: Any, *, allow_zero: bool = False) -> float:
    """Require a finite real number > 0 (or ≥ 0 with ``allow_zero``).

    Examples
    --------
    >>> check_positive("spacing", 0.5)
    0.5
    >>> check_positive("spacing", 0)
    Traceback (most recent call last):
    ...
    ValueError: spacing must be > 0; got 0
    """
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a real number; got {_describe(value)}")
    number = float(value)
    if not np.isfinite(number) or number < 0 or (number == 0 and not allow_zero):
        rule = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"{name} must be {rule}; got {value!r}")
    return number


def check_int(name: str, value: Any, *, minimum: int | None = None,
              maximum: int | None = None) -> int:
    """Require an integer within ``[minimum, maximum]``.

    Examples
    --------
    >>> check_int("width", 512, minimum=2)
    512
    >>> check_int("width", 1, minimum=2)
    Traceback (most recent call last):
    ...
    ValueError: width must be >= 2; got 1
    >>> check_int("width", 2.5)
    Traceback (most recent call last):
    ...
    TypeError: width must be an integer; got 2.5 that is a float
    """
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be an integer; got {_describe(value)}")
    number = int(value)
    if minimum is not None and number < minimum:
        raise ValueError(f"{name} must be >= {minimum}; got {number}")
    if maximum is not None and number > maximum:
        raise ValueError(f"{name} must be <= {maximum}; got {number}")
    return number
