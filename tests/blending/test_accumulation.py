"""labkit.blending.accumulation: 8-bit rounding of the slide's accumulation, and its error."""

from __future__ import annotations

import numpy as np
import pytest

from labkit import blending


def test_quantize() -> None:
    np.testing.assert_allclose(blending.quantize([0.4, 0.6], bits=1), [0.0, 1.0])
    assert len(np.unique(blending.quantize(np.linspace(0, 1, 1000)))) == 256
    with pytest.raises(ValueError, match="bits must be >= 1"):
        blending.quantize(0.5, bits=0)


def test_accumulate() -> None:
    images = np.random.default_rng(5).random((10, 8, 8))
    np.testing.assert_allclose(blending.accumulate(images, bits=None), images.mean(0))
    eight = blending.accumulate(images)
    assert np.all(np.abs(eight - images.mean(0)) <= 10 * 0.5 / 255 + 1e-12)
    np.testing.assert_allclose(eight * 255, np.round(eight * 255))
    with pytest.raises(ValueError, match="images must lie in"):
        blending.accumulate(np.full((2, 2), 2.0))


def test_accumulation_error_grows_with_n() -> None:
    errors = [blending.accumulation_error(n, size=32) for n in (1, 2, 8, 32, 128)]
    assert errors[0] == 0.0
    assert errors[-1] > errors[2] > errors[1]
    # n roundings of ±½ level add up like a random walk: about √(n/12)·0.8 levels
    assert 2.0 < errors[-1] < 4.0
