"""labkit.render.envmap.figures: lecture 1's gallery figures are registered and render."""

from __future__ import annotations

import numpy as np
import pytest

pytestmark = pytest.mark.render


YELLOW, CYAN, MAGENTA, WHITE = [255, 255, 0], [0, 255, 255], [255, 0, 255], [255, 255, 255]


def test_gallery_figures_render():
    from labkit.render.gallery import figures

    found = {name for name, fig in figures().items() if fig.lecture == "01"}
    assert {"envmap_reflection_frame0.png", "envmap_sphere.png", "envmap_refraction.png",
            "envmap_dynamic_cubemap.png", "envmap_cross.png"} <= found
    image = figures()["envmap_reflection_frame0.png"].make()
    assert np.all(image[256, 256] == YELLOW)
