"""Shared fixtures: image regression against golden images, and rendering guards."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

IMAGES = Path(__file__).parent / "golden" / "images"
FAILED = Path(__file__).with_name("_failed_images")


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--regenerate-images", action="store_true", default=False,
                     help="rewrite the golden images under tests/golden/images from this run")


class ImageRegression:
    """Compare a render with its golden image, ``tests/golden/images/<name>.png``.

    A pixel matches when every channel is within `tolerance` (0–255); the image passes
    when at least `fraction` of its pixels match. On failure the render, the golden image
    and a difference picture (red where off) go to ``tests/_failed_images/``.
    """

    def __init__(self, regenerate: bool) -> None:
        self.regenerate = regenerate

    def __call__(self, name: str, image: np.ndarray, *, tolerance: int = 8,
                 fraction: float = 0.99) -> None:
        from PIL import Image

        image = np.asarray(image)
        assert image.dtype == np.uint8 and image.ndim == 3, (image.dtype, image.shape)
        golden_path = IMAGES / f"{name}.png"
        if self.regenerate:
            IMAGES.mkdir(exist_ok=True)
            Image.fromarray(image).save(golden_path)
            return
        if not golden_path.exists():
            self._save_failure(name, image, None, None)
            pytest.fail(f"no golden image {golden_path}; look at {FAILED / name}"
                        ".actual.png, and if it is right run pytest with "
                        "--regenerate-images and commit the new golden image")
        golden = np.asarray(Image.open(golden_path).convert(
            "RGBA" if image.shape[2] == 4 else "RGB"))
        if golden.shape != image.shape:
            self._save_failure(name, image, golden, None)
            pytest.fail(f"{name}: render is {image.shape}, golden image {golden.shape}")
        difference = np.abs(image.astype(int) - golden.astype(int)).max(axis=-1)
        matching = float((difference <= tolerance).mean())
        if matching < fraction:
            self._save_failure(name, image, golden, difference > tolerance)
            pytest.fail(f"{name}: {100 * matching:.2f}% of pixels within {tolerance}/255 of "
                        f"the golden image, need {100 * fraction:.1f}%; see {FAILED}")

    @staticmethod
    def _save_failure(name: str, image: np.ndarray, golden: np.ndarray | None,
                      off: np.ndarray | None) -> None:
        from PIL import Image

        FAILED.mkdir(exist_ok=True)
        Image.fromarray(image).save(FAILED / f"{name}.actual.png")
        if golden is not None:
            Image.fromarray(golden).save(FAILED / f"{name}.expected.png")
        if off is not None:
            picture = np.zeros((*off.shape, 3), np.uint8)
            picture[off] = (255, 0, 0)
            Image.fromarray(picture).save(FAILED / f"{name}.diff.png")


@pytest.fixture
def image_regression(request: pytest.FixtureRequest) -> ImageRegression:
    return ImageRegression(request.config.getoption("--regenerate-images"))


@pytest.fixture(scope="session")
def graded_class(tmp_path_factory: pytest.TempPathFactory) -> dict:
    """60 submissions with known mistakes, graded once (see tests/grading_class.py)."""
    import sys

    sys.path.insert(0, str(Path(__file__).parent))
    import grading_class

    return grading_class.grade_class(tmp_path_factory.mktemp("class"))
