"""labkit.blending.fog: the fixed-function fog factor of each mode, and a fogged colour."""

from __future__ import annotations

import numpy as np
import pytest

from labkit import blending


@pytest.mark.parametrize(("mode", "formula"), [
    ("linear", lambda z: np.clip((8.0 - z) / (8.0 - 2.0), 0, 1)),
    ("exp", lambda z: np.exp(-0.3 * z)),
    ("exp2", lambda z: np.exp(-((0.3 * z) ** 2))),
])
def test_fog_factor_modes(mode: str, formula: object) -> None:
    z = np.linspace(0, 12, 25)
    got = blending.fog_factor(z, mode, start=2.0, end=8.0, density=0.3)
    np.testing.assert_allclose(got, formula(z))
    assert got.min() >= 0 and got.max() <= 1


def test_fog_factor_clamps_negative_distances_and_reversed_range() -> None:
    assert blending.fog_factor(-1.0, "exp", density=1.0) == 1.0
    np.testing.assert_allclose(blending.fog_factor([0, 5, 10], start=10, end=0), [0, 0.5, 1])


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"mode": "fog"}, "mode must be one of 'linear', 'exp', 'exp2'"),
    ({"start": 1.0, "end": 1.0}, "start and end must be finite and differ"),
    ({"mode": "exp", "density": -1.0}, "density must be >= 0"),
])
def test_fog_factor_bad_input(kwargs: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        blending.fog_factor([1.0], **kwargs)


def test_apply_fog() -> None:
    color = np.array([[[1.0, 0.0, 0.0, 0.5]]])
    out = blending.apply_fog(color, [[0.5]], (0, 0, 1), "linear", start=0, end=1)
    np.testing.assert_allclose(out, [[[0.5, 0.0, 0.5, 0.5]]])
    with pytest.raises(ValueError, match="fog_color must be one RGB"):
        blending.apply_fog([1, 0, 0], 0.5, (1, 1, 1, 1))
    with pytest.raises(ValueError, match=r"color must have shape \(\.\.\., 3\) or"):
        blending.apply_fog([1, 0], 0.5)
