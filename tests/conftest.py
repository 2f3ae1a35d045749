"""Shared fixtures: image regression against golden images, and rendering guards."""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

#: The grading tests' support modules (samples, escapes, grading_class, term_class),
#: importable by name from any test folder.
sys.path.insert(0, str(Path(__file__).parent / "grading" / "autograde"))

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
    """Grade 60 submissions with known mistakes once (tests/grading/autograde/grading_class.py)."""
    import grading_class

    return grading_class.grade_class(tmp_path_factory.mktemp("class"))


@pytest.fixture(scope="session")
def term(tmp_path_factory: pytest.TempPathFactory) -> dict:
    """Grade the instructor's term once (tests/grading/autograde/term_class.py)."""
    import term_class

    return term_class.grade_term(tmp_path_factory.mktemp("term"))


@pytest.fixture(scope="session")
def layers() -> type:
    """A scene class whose passes are known greys: ``layers(level=…)`` draws level, level+1,
    … level+3, 30 ms apiece, then its final frame level+4 (``started`` counts the passes
    begun)."""
    import time

    from labkit.render.controls import Slider
    from labkit.render.scene import Scene

    class Layers(Scene):
        """Passes of a fixed grey each (level, level+1, …, level+4), 30 ms apiece."""

        size = (32, 32)
        lighting = None

        def controls(self):
            return [Slider("level", 0, 200, 0, step=1)]

        def build(self, plotter):
            pass

        def render(self, **changes):
            self.set(**changes)
            return np.full((32, 32, 3), self.params["level"] + 4, np.uint8)

        def passes(self, **changes):
            self.set(**changes)
            self.started = getattr(self, "started", 0) + 1
            for k in range(4):
                time.sleep(0.03)
                yield np.full((32, 32, 3), self.params["level"] + k, np.uint8)
            yield self.render()

    return Layers


@pytest.fixture
def run_passes() -> Callable[..., tuple[list[np.ndarray], list[float]]]:
    """``run_passes(scene, **params)``: the frames ``scene.passes(**params)`` draws (its
    None steps left out) and the time of every step."""
    import time

    def run(scene: Any, **params: Any) -> tuple[list[np.ndarray], list[float]]:
        frames, steps = [], []
        start = time.perf_counter()
        for frame in scene.passes(**params):
            steps.append(time.perf_counter() - start)
            start = time.perf_counter()
            if frame is not None:
                frames.append(frame)
        return frames, steps

    return run
