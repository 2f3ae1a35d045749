"""labkit.fractals.colouring: the lecture's colourings, the smooth one, and what each needs."""

from __future__ import annotations

import numpy as np
import pytest

from labkit import fractals


@pytest.mark.parametrize("colouring", fractals.COLOURINGS)
def test_colourize_shapes_and_range(colouring):
    e = fractals.escape(20, 10, max_iter=50)
    image = fractals.colourize(e.counts, e.magnitude2, colouring=colouring, max_iter=50)
    assert image.shape == (10, 20, 3) and image.dtype == np.uint8
    assert image.max() > image.min()


def test_lecture_colourings_follow_the_slides():
    # Escaped points have v = 1: mandelbrot2 gives (1, 1, 0.5), mandelbrot1 (1, ~0.51, 0).
    assert fractals.colourize([[3]], [[17.0]]).tolist() == [[[255, 255, 128]]]
    assert fractals.colourize([[3]], [[17.0]], colouring="mandelbrot1").tolist() == \
        [[[255, round(255 * 0.5 * (np.sin(np.pi / 180) + 1)), 0]]]
    v = 0.3
    expected = [v, 0.5 * np.sin(3 * np.pi * v) + 1, 0.5 * np.cos(19 * np.pi * v) + 1]
    got = fractals.colourize([[100]], [[v]])[0, 0]
    assert np.allclose(got, np.round(np.clip(expected, 0, 1) * 255))


def test_smooth_colouring_is_black_inside_and_continuous_outside():
    e = fractals.escape(200, 2, center=(-1.5, 0.6), size=1.0, max_iter=100)
    image = fractals.colourize(e.counts, e.magnitude2, colouring="smooth", max_iter=100)
    assert np.all(image[e.counts == 100] == 0)
    steps = np.abs(np.diff(image[0].astype(int), axis=0)).max(axis=1)
    assert np.median(steps) < 12


def test_colourize_needs_what_it_reads():
    with pytest.raises(ValueError, match="magnitude2 must be given"):
        fractals.colourize([[1]])
    with pytest.raises(ValueError, match="max_iter must be given"):
        fractals.colourize([[1]], colouring="grey")
    with pytest.raises(ValueError, match="colouring must be one of"):
        fractals.colourize([[1]], [[1.0]], colouring="rainbow")
