"""labkit.imaging.convolution: filtering by shifted copies equals direct convolution."""

from __future__ import annotations

import numpy as np
import pytest

from labkit import imaging

RNG = np.random.default_rng(4)


def _random(shape):
    return RNG.random(shape)


@pytest.mark.parametrize("shape", [(2, 2), (3, 4), (4, 1)])
def test_kernel_must_be_odd_sized(shape):
    with pytest.raises(ValueError, match="kernel must have odd height and width"):
        imaging.convolve(np.zeros((5, 5)), np.ones(shape))
    with pytest.raises(ValueError, match="kernel must have odd"):
        imaging.convolve_by_shifts(np.zeros((5, 5)), np.ones(shape))


def test_kernel_must_be_2d():
    with pytest.raises(ValueError, match="kernel must be 2-D"):
        imaging.convolve(np.zeros((5, 5)), np.ones((3, 3, 3)))


@pytest.mark.parametrize("kshape", [(1, 1), (3, 3), (1, 5), (5, 3), (7, 7)])
@pytest.mark.parametrize("ishape", [(8, 9), (6, 5, 3)])
def test_shifts_equal_direct_convolution(kshape, ishape):
    img, kernel = _random(ishape), RNG.standard_normal(kshape)
    assert np.allclose(imaging.convolve_by_shifts(img, kernel), imaging.convolve(img, kernel))


def test_convolution_matches_scipy_correlate():
    from scipy import ndimage

    img, kernel = _random((10, 12)), RNG.standard_normal((3, 5))
    assert np.allclose(imaging.convolve(img, kernel),
                       ndimage.correlate(img, kernel, mode="nearest"))
