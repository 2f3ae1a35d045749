"""The float-packing exercise (labkit/grading/exercises/imaging.py): an independent
solution passes, typical mistakes lose points."""

from __future__ import annotations

import numpy as np
import pytest

import labkit


def _digits(x, *, base=256.0, rnd=np.floor, check=True):
    x = np.asarray(x, float)
    if check and np.any((x < 0) | (x >= 1)):
        raise ValueError("x must lie in [0, 1)")
    return np.stack([rnd(x * base ** (k + 1)) % 256 for k in range(4)], -1).astype(np.uint8)


def test_an_independent_float_packing_passes_and_round_trips() -> None:
    feedback = labkit.check("imaging.float_to_rgba8", _digits)
    assert feedback.status == "passed" and feedback.points == 2.0
    values = np.float32(np.linspace(2 ** -8, 1 - 2 ** -24, 1001)).astype(np.float64)
    assert np.array_equal(labkit.imaging.rgba8_to_float(_digits(values)), values)


@pytest.mark.parametrize("wrong", [
    lambda x: _digits(x, rnd=np.round),
    lambda x: _digits(x, base=255.0),
    lambda x: _digits(x)[..., ::-1],
    lambda x: _digits(x, check=False),
], ids=["rounding", "powers of 255", "least significant first", "no range check"])
def test_float_packing_mistakes_lose_points(wrong) -> None:
    assert labkit.check("imaging.float_to_rgba8", wrong).points < 0.9 * 2.0


def test_float_packing_rejects_what_it_cannot_hold() -> None:
    with pytest.raises(ValueError, match=r"x must lie in \[0, 1\)"):
        labkit.imaging.float_to_rgba8([0.5, 1.0])
    with pytest.raises(ValueError, match="rgba must hold bytes"):
        labkit.imaging.rgba8_to_float([[0, 0, 0, 256]])
    with pytest.raises(ValueError, match=r"\(\.\.\., 4\)"):
        labkit.imaging.rgba8_to_float([1, 2, 3])
