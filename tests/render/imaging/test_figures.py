"""labkit.render.imaging.figures: lecture 4's gallery figures, against the golden images."""

from __future__ import annotations

import pytest

pytestmark = pytest.mark.render


def test_gallery_figures_are_registered():
    from labkit.render.gallery import figures

    names = {n for n in figures() if n.startswith("imaging_")}
    assert names == {"imaging_enhance.png", "imaging_sobel.png", "imaging_pseudocolor.png",
                     "imaging_ssaa.png", "imaging_dof.png", "imaging_motion_blur.png"}


def test_enhance_figure(image_regression):
    from labkit.render.gallery import figures

    image_regression("imaging_enhance", figures()["imaging_enhance.png"].make())
