"""labkit.imaging.packing: four scalars a texel, and the 8-bit round trip."""

from __future__ import annotations

import numpy as np
import pytest

from labkit import imaging

RNG = np.random.default_rng(4)


@pytest.mark.parametrize("shape", [(1, 4), (3, 8), (5, 16)])
def test_pack_then_unpack_is_identity(shape):
    values = RNG.standard_normal(shape)
    packed = imaging.pack_rgba(values)
    assert packed.shape == (shape[0], shape[1] // 4, 4)
    assert np.array_equal(imaging.unpack_rgba(packed), values)
    assert packed[0, 0, 1] == values[0, 1]


@pytest.mark.parametrize("shape", [(2, 3), (1, 5), (4,)])
def test_pack_rejects_widths_that_are_not_multiples_of_4(shape):
    with pytest.raises(ValueError, match="values must"):
        imaging.pack_rgba(np.zeros(shape))


def test_unorm8_round_trip_error_is_at_most_half_a_step():
    values = np.linspace(-3.0, 5.0, 10001)
    back = imaging.from_unorm8(imaging.to_unorm8(values, -3.0, 5.0), -3.0, 5.0)
    assert np.abs(back - values).max() <= 8.0 / 510 + 1e-12
    with pytest.raises(ValueError, match="high must be greater"):
        imaging.to_unorm8(values, 1.0, 1.0)
