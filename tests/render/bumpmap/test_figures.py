"""labkit.render.bumpmap.figures: lecture 2's gallery figures against their golden images."""

from __future__ import annotations

import numpy as np
import pytest

pytestmark = pytest.mark.render


@pytest.mark.parametrize("name", ["bump_square.png", "bump_orange.png",
                                  "bump_baked_vs_bump.png", "bump_vertex_vs_fragment.png",
                                  "bump_normal_texture.png"])
def test_gallery_figures(name: str, image_regression) -> None:
    from labkit.render.gallery import figures

    image = figures()[name].make()
    assert image.dtype == np.uint8 and image.ndim == 3 and image.max() > image.min()
    small = image[::2, ::2]  # half size keeps the golden images small
    image_regression(f"bumpmap_{name[:-4]}", np.ascontiguousarray(small))
