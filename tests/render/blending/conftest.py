"""What lecture 3's render tests share: the translucency scene, and a pixel comparison."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Any

import numpy as np
import pytest


@pytest.fixture(scope="module")
def translucency() -> Iterator[Any]:
    """One 192² :class:`~labkit.render.blending.TranslucencyScene` for a test module."""
    from labkit.render.blending import TranslucencyScene

    with TranslucencyScene(size=(192, 192)) as scene:
        yield scene


@pytest.fixture
def pixels_close() -> Callable[..., float]:
    """``pixels_close(a, b, tol=2)``: the fraction of pixels whose channels all lie within
    `tol` of each other."""
    def close(a: np.ndarray, b: np.ndarray, tol: int = 2) -> float:
        return float((np.abs(a.astype(int) - b.astype(int)).max(-1) <= tol).mean())

    return close
