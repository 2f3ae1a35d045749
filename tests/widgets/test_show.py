"""show() and difference(): pictures that read without a kernel."""

from __future__ import annotations

import base64
import io

import numpy as np
import pytest
from PIL import Image

from labkit.widgets import Picture, difference, show


def _decoded(bundle: dict, mime: str) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(base64.b64decode(bundle[mime]))).convert("RGB"))


def test_show_lays_panels_side_by_side_under_their_captions() -> None:
    red = np.zeros((20, 40, 3), np.uint8)
    red[..., 0] = 255
    grey = np.full((10, 60), 0.5)
    picture = show(red, grey, captions=["red", "grey"], gap=4)
    pixels = np.asarray(picture)
    top = pixels.shape[0] - 20
    assert pixels.shape == (top + 20, 40 + 4 + 60, 3)
    assert pixels[top:, :40].tolist() == red.tolist()              # first panel intact
    assert (pixels[top:top + 10, 44:] == 128).all()               # 0.5 → 128
    assert (pixels[top + 10:, 44:] == 255).all()                  # shorter panel padded white
    assert (pixels[:top, :40] < 128).any(), "the caption is drawn above its panel"
    # a caption wider than its panel widens the column; the panel is centred in it
    wide = np.asarray(show(red, captions=["a caption far wider than forty pixels"]))
    assert wide.shape[1] > 40


def test_show_y_up_flips_rows_so_row_zero_is_at_the_bottom() -> None:
    image = np.zeros((4, 2), np.uint8)
    image[0] = 255                                        # row 0: y = 0
    assert (np.asarray(show(image, y_up=True))[-1] == 255).all()
    assert (np.asarray(show(image))[0] == 255).all()


def test_show_enlarges_with_nearest_texels() -> None:
    checker = np.array([[0, 255], [255, 0]], np.uint8)
    pixels = np.asarray(show(checker, height=8))
    assert pixels.shape == (8, 8, 3)
    assert set(np.unique(pixels)) == {0, 255}


def test_a_picture_is_a_png_in_the_notebook() -> None:
    picture = show(np.eye(6), captions=["eye"])
    bundle = picture._repr_mimebundle_()
    assert set(bundle) == {"image/png", "text/plain"}
    assert _decoded(bundle, "image/png").tolist() == np.asarray(picture).tolist()
    assert "eye" in bundle["text/plain"]


@pytest.mark.parametrize(("images", "kwargs", "error", "words"), [
    ((), {}, TypeError, "at least one image"),
    ((np.zeros((2, 2, 2)),), {}, ValueError, "(H, W, 3)"),
    ((np.zeros((0, 3)),), {}, ValueError, "at least one pixel"),
    ((np.array([[np.nan]]),), {}, ValueError, "finite"),
    ((np.zeros((2, 2)),), {"captions": "one"}, TypeError, "captions=['one']"),
    ((np.zeros((2, 2)),), {"captions": ["a", "b"]}, ValueError, "one entry per image (1)"),
    ((np.zeros((2, 2)),), {"height": 0}, ValueError, "height must be >= 1"),
    ((np.array([["a"]]),), {}, TypeError, "numbers"),
])
def test_show_names_what_is_wrong(images, kwargs, error, words) -> None:
    with pytest.raises(error) as info:
        show(*images, **kwargs)
    assert words in str(info.value)


def test_difference_marks_pixels_beyond_the_tolerance() -> None:
    a = np.zeros((4, 5, 3), np.uint8)
    b = a.copy()
    b[1, 2] = (0, 9, 0)                 # beyond 8
    b[3, 4] = (8, 8, 8)                 # within
    image, agree = difference(a, b)
    assert agree == pytest.approx(19 / 20)
    assert image[1, 2].tolist() == [220, 30, 30]
    assert image[3, 4].tolist() == [235, 235, 235]
    assert difference(a, b, tolerance=10)[1] == 1.0
    with pytest.raises(ValueError, match="one shape"):
        difference(a, np.zeros((4, 4, 3), np.uint8))


def test_picture_saves_a_png(tmp_path) -> None:
    path = show(np.ones((3, 3))).save(tmp_path / "p.png")
    assert (np.asarray(Image.open(path)) == 255).all()
    assert isinstance(show(np.ones((3, 3))), Picture)
