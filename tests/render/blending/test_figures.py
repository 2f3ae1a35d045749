"""labkit.render.blending.figures: lecture 3's gallery figures and the factor grid."""

from __future__ import annotations

import numpy as np
import pytest

pytestmark = pytest.mark.render


def test_gallery_figures_are_registered_and_render() -> None:
    from labkit.render.gallery import _check_image, figures

    names = {"blend_factor_grid.png", "blend_cubet_depth_on.png", "blend_cubet_sorted.png",
             "blend_peeling.png", "blend_fog.png", "blend_antialias.png",
             "blend_cubet_page.png"}
    found = {name: fig for name, fig in figures().items() if fig.lecture == "03"}
    assert set(found) == names
    for name in ("blend_cubet_sorted.png", "blend_factor_grid.png", "blend_cubet_page.png"):
        _check_image(name, found[name].make())


def test_factor_grid_cells_are_blend_results() -> None:
    from labkit.blending import FACTORS, blend
    from labkit.render.blending.figures import _grid_swatches, factor_grid

    sheet = factor_grid(cell=20, gap=2)
    src, dst = _grid_swatches(20)
    r, c = FACTORS.index("SRC_ALPHA"), FACTORS.index("ONE_MINUS_SRC_ALPHA")
    cell = sheet[190 + r * 22:190 + r * 22 + 20, 190 + c * 22:190 + c * 22 + 20]
    expected = np.round(blend(src, dst, "SRC_ALPHA", "ONE_MINUS_SRC_ALPHA")[..., :3] * 255)
    np.testing.assert_allclose(cell, expected, atol=1)
