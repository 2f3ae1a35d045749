"""The golden-image fixture of tests/conftest.py: a missing golden image fails, a
regenerated one is written, an image off its golden image fails with the pictures saved."""

from __future__ import annotations

import sys

import numpy as np
import pytest


@pytest.fixture
def folders(image_regression, tmp_path, monkeypatch):
    """The fixture's module, with its golden and failure folders moved to tmp_path."""
    module = sys.modules[type(image_regression).__module__]
    monkeypatch.setattr(module, "IMAGES", tmp_path / "images")
    monkeypatch.setattr(module, "FAILED", tmp_path / "failed")
    (tmp_path / "images").mkdir()
    return module, tmp_path


def test_a_missing_golden_image_fails(image_regression, folders) -> None:
    _, root = folders
    image = np.full((4, 4, 3), 200, np.uint8)
    with pytest.raises(pytest.fail.Exception, match=r"no golden image .*--regenerate-images"):
        image_regression("nowhere", image)
    assert not (root / "images" / "nowhere.png").exists()
    assert (root / "failed" / "nowhere.actual.png").exists()


def test_regenerating_writes_the_golden_image_and_it_then_passes(folders) -> None:
    module, root = folders
    image = np.full((4, 4, 3), 200, np.uint8)
    module.ImageRegression(regenerate=True)("made", image)
    assert (root / "images" / "made.png").exists()
    module.ImageRegression(regenerate=False)("made", image)
    image[:2] = 0
    with pytest.raises(pytest.fail.Exception, match=r"50\.00% of pixels"):
        module.ImageRegression(regenerate=False)("made", image)
    assert (root / "failed" / "made.diff.png").exists()
