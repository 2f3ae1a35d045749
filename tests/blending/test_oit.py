"""labkit.blending.oit: weighted blended OIT is order-independent and exact for one layer."""

from __future__ import annotations

import numpy as np
import pytest

from labkit import blending


@pytest.mark.parametrize("blue_first", [False, True])
def test_weighted_blended_oit_is_order_independent_and_exact_for_one_layer(
        two_quads, blue_first: bool) -> None:
    polys, colors = two_quads(blue_first)
    image = blending.weighted_blended_oit(polys, colors, (64, 64))
    other = blending.weighted_blended_oit(*two_quads(not blue_first), (64, 64))
    np.testing.assert_allclose(image, other)                       # any draw order
    truth = blending.composite_polygons(polys, colors, (64, 64))
    # one layer: exactly over; two layers: an approximation, near but not equal
    np.testing.assert_allclose(image[50, 15], truth[50, 15])
    np.testing.assert_allclose(image[5, 5], [1, 1, 1])
    assert 0 < np.abs(image[32, 32] - truth[32, 32]).max() < 0.15
    # by hand at the overlap: w = 0.5·3000·(1 − d)³ with d = (z + 1)/2
    w_red, w_blue = 0.5 * 3000 * 0.4 ** 3, 0.5 * 3000 * 0.6 ** 3
    average = np.array([w_red * 0.5, 0.0, w_blue * 0.5]) / (0.5 * (w_red + w_blue))
    np.testing.assert_allclose(image[32, 32], 0.75 * average + 0.25)


def test_weighted_blended_oit_keeps_opaque_occlusion() -> None:
    near_opaque = [[-1, -1, -0.5], [1, -1, -0.5], [1, 1, -0.5], [-1, 1, -0.5]]
    far_glass = [[-1, -1, 0.5], [1, -1, 0.5], [1, 1, 0.5], [-1, 1, 0.5]]
    image = blending.weighted_blended_oit([far_glass, near_opaque],
                                          [[1, 0, 0, 0.5], [0, 1, 0, 1]], (4, 4))
    np.testing.assert_allclose(image, np.broadcast_to([0, 1, 0], (4, 4, 3)))
    with pytest.raises(ValueError, match="depth_range"):
        blending.weighted_blended_oit([far_glass], [[1, 0, 0, 0.5]], (4, 4),
                                      depth_range=(1, -1))
    assert blending.oit_weight(0.0, 1.0) == 3000 and blending.oit_weight(1.0, 1.0) == 0.01
