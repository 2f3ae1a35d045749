"""labkit.imaging.accumulation: the float accumulation buffer and the stratified jitter."""

from __future__ import annotations

import numpy as np
import pytest

from labkit import imaging


def test_accumulate_in_float_avoids_8_bit_wraparound():
    frames = [np.full((2, 2), 200, np.uint8)] * 4
    assert np.allclose(imaging.accumulate(frames), 200 / 255)


def test_accumulate_weights_and_arrays():
    stack = np.stack([np.zeros((2, 3)), np.ones((2, 3))])
    assert np.allclose(imaging.accumulate(stack, weights=[1, 3]), 0.75)


@pytest.mark.parametrize("frames, weights, match", [
    ([], None, "non-empty"),
    ([np.zeros((2, 2)), np.zeros((2, 3))], None, "one shape"),
    ([np.zeros((2, 2))], [1, 2], "one entry per frame"),
    ([np.zeros((2, 2))] * 2, [-1, 2], "non-negative"),
])
def test_accumulate_errors(frames, weights, match):
    with pytest.raises(ValueError, match=match):
        imaging.accumulate(frames, weights)


@pytest.mark.parametrize("n", [1, 2, 5, 9, 16, 32])
def test_jitter_offsets_are_stratified_in_the_pixel(n):
    o = imaging.jitter_offsets(n)
    assert o.shape == (n, 2) and np.all(o >= -0.5) and np.all(o < 0.5)
    if n > 1:
        side = int(np.ceil(np.sqrt(n)))
        cells = {tuple(c) for c in np.floor((o + 0.5) * side).astype(int)}
        assert len(cells) == n                     # one sample a cell
