"""labkit.render.bumpmap.photo: a photograph's heights, their strength and emboss."""

from __future__ import annotations

import numpy as np
import pytest

from labkit.bumpmap import square as ref
from labkit.render import bumpmap as scenes

pytestmark = pytest.mark.render


def _agreement(image: np.ndarray, expected: np.ndarray, tolerance: int = 8) -> float:
    off = np.abs(image.astype(int) - expected.astype(int)).max(axis=-1)
    return float((off <= tolerance).mean())


def test_image_bumps_strength_and_emboss() -> None:
    with scenes.ImageBumpScene() as scene:
        flat = scene.render(strength=0.0, theta=0.0)
        bumpy = scene.render(strength=1.0)
        embossed_flat = scene.render(strength=0.0, mode="emboss")
        embossed = scene.render(strength=1.0, mode="emboss", image="moon")
    flat_square = np.full((256, 256, 3), (128, 128, 255), np.uint8)
    expected = ref.shade_square(flat_square, ref.light_position(0.0))
    assert _agreement(flat, expected, 3) >= 0.99  # strength 0 is the flat square
    inside = ref.square_hit(512)[1]
    assert bumpy[inside].std() > 5 * max(flat[inside].std(), 1)
    assert np.all(np.abs(embossed_flat[inside].astype(int) - 128) <= 1)
    assert embossed[inside].std() > 5
