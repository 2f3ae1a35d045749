"""labkit.imaging.images: what counts as an image (shape, dtype, range), and the clamped shift."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from labkit import imaging

RNG = np.random.default_rng(4)


@pytest.mark.parametrize("func", [imaging.enhance, imaging.sobel, imaging.pseudo_color])
@pytest.mark.parametrize("shape", [(5,), (2, 2, 2, 2), ()])
def test_operators_reject_arrays_that_are_not_images(func, shape):
    with pytest.raises(ValueError, match="img must be 2-D or 3-D"):
        func(np.zeros(shape))


@pytest.mark.parametrize("func", [imaging.enhance, imaging.sobel, imaging.pseudo_color])
@pytest.mark.parametrize("bad", [[[0, 256]], [[-1, 3]]])
def test_integer_images_outside_8_bit_are_rejected(func, bad):
    with pytest.raises(ValueError, match=r"integer image.*\[0, 255\]"):
        func(np.array(bad, dtype=np.int64))


def test_uint16_images_use_their_own_range():
    img = np.array([[0, 65535]], dtype=np.uint16)
    assert imaging.as_image("img", img).tolist() == [[0.0, 1.0]]
    with pytest.raises(ValueError, match="must be 2-D or 3-D"):
        imaging.as_image("img", np.zeros(3, np.uint16))


def test_uint8_and_float_images_agree():
    img8 = (RNG.random((9, 11)) * 255).astype(np.uint8)
    assert np.allclose(imaging.sobel(img8), imaging.sobel(img8 / 255.0))


@pytest.mark.parametrize("bad", [np.array([[np.nan, 0.0]]), np.array([["a", "b"]])])
def test_non_finite_or_non_numeric_images_are_rejected(bad):
    with pytest.raises((ValueError, TypeError)):
        imaging.enhance(bad)


def test_too_many_channels_is_an_error():
    with pytest.raises(ValueError, match="1 to 4 channels"):
        imaging.sobel(np.zeros((4, 4, 5)))


def test_shift_repeats_edges():
    img = np.arange(6.0).reshape(2, 3)
    assert imaging.shift(img, 0, 1).tolist() == [[3, 4, 5], [3, 4, 5]]
    assert imaging.shift(img, 5, 0)[:, 0].tolist() == [2, 5]


def test_import_needs_no_vtk():
    code = ("import sys, labkit.imaging; bad = [m for m in ('vtk', 'pyvista', 'ipywidgets') "
            "if any(k == m or k.startswith(m + '.') for k in sys.modules)]; print(bad)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]"
