"""The straight-alpha over exercise (labkit/grading/exercises/blending.py): an
independent solution passes, typical mistakes lose points."""

from __future__ import annotations

import numpy as np
import pytest

import labkit


def _over(src, dst, *, divide=True):
    s, d = np.asarray(src, float), np.asarray(dst, float)
    if np.any((s < 0) | (s > 1)) or np.any((d < 0) | (d > 1)):
        raise ValueError("src and dst must lie in [0, 1]")
    alpha = s[..., 3:] + d[..., 3:] * (1 - s[..., 3:])
    rgb = s[..., :3] * s[..., 3:] + d[..., :3] * d[..., 3:] * (1 - s[..., 3:])
    if divide:
        rgb = np.where(alpha > 0, rgb / np.where(alpha > 0, alpha, 1), 0)
    return np.concatenate([rgb, alpha], -1)


def _slide_over_everywhere(src, dst):  # α₁R₁ + (1 − α₁)R₀ on all four components
    s, d = np.asarray(src, float), np.asarray(dst, float)
    if np.any((s < 0) | (s > 1)) or np.any((d < 0) | (d > 1)):
        raise ValueError("src and dst must lie in [0, 1]")
    return s[..., 3:] * s + (1 - s[..., 3:]) * d


def test_an_independent_straight_over_passes() -> None:
    feedback = labkit.check("blending.over", _over)
    assert feedback.status == "passed" and feedback.points == 2.0
    # its alpha is the coverage union of the antialiasing section
    assert _over([0, 0, 0, 0.3], [0, 0, 0, 0.6])[3] == pytest.approx(
        float(labkit.blending.coverage_union(0.3, 0.6)))


@pytest.mark.parametrize("wrong", [
    lambda s, d: _over(s, d, divide=False),
    _slide_over_everywhere,
    lambda s, d: labkit.blending.over_premultiplied(s, d),
], ids=["not divided by α", "the opaque-dst formula", "the premultiplied formula"])
def test_straight_over_mistakes_lose_points(wrong) -> None:
    assert labkit.check("blending.over", wrong).points < 0.9 * 2.0
