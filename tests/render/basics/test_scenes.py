"""labkit.render.basics.scenes: the getting-started scene against its golden image."""

from __future__ import annotations

import pytest

from labkit.render.basics import LitScene

pytestmark = pytest.mark.render


def test_getting_started_scene_matches_its_golden_image(image_regression) -> None:
    with LitScene() as scene:
        image = scene.render()
    image_regression("getting_started_scene", image)
    # probes: the background is white, the sphere's lit side is blue
    assert tuple(image[5, 5]) == (255, 255, 255)
    assert image[:, 256:].reshape(-1, 3)[:, 2].max() > 200
