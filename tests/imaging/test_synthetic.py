"""labkit.imaging.synthetic: the sinc hat is the lecture's formula, the terrain is repeatable."""

from __future__ import annotations

import numpy as np
import pytest

from labkit import imaging


def test_sinc_hat_matches_the_lecture_formula():
    hat = imaging.sinc_hat(256)
    i, j = 37, 201
    x, y = np.pi * (8 * i / 256 - 4), np.pi * (8 * j / 256 - 4)
    r = np.hypot(x, y)
    assert hat[i, j] == pytest.approx((1 + np.sin(r) / r) / 2)
    assert hat[128, 128] == 1.0 and 0 <= hat.min() and hat.max() <= 1


def test_terrain_is_deterministic_and_has_land_and_sea():
    a, b = imaging.synthetic_terrain(128), imaging.synthetic_terrain(128)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, imaging.synthetic_terrain(128, seed=8))
    assert 0.2 < np.mean(a > 0.22) < 0.8          # both land and water
