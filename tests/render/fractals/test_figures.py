"""labkit.render.fractals.figures: lecture 5's gallery figures, against the golden images."""

from __future__ import annotations

import numpy as np
import pytest

pytestmark = pytest.mark.render


# Float32 orbits near the boundary depend on how the driver compiles the shader (fused
# multiply-adds or not), so the GLSL-heavy figures are compared coarsely, and of the
# precision figure only its float64 (numpy) panel pixel by pixel.
@pytest.mark.parametrize(("filename", "shrink", "tolerance"), [
    ("fractal_mandelbrot_lecture.png", 2, 12),
    ("fractal_mandelbrot_zoom.png", 8, 24),
    ("fractal_precision.png", 2, 12),
    ("fractal_gasket.png", 2, 12),
])
def test_gallery_figures(filename, shrink, tolerance, image_regression):
    from PIL import Image

    from labkit.render.gallery import figures

    image = figures()[filename].make()
    assert image.dtype == np.uint8 and image.ndim == 3
    assert image.max() > image.min()
    if filename == "fractal_precision.png":
        image = np.ascontiguousarray(image[:, -image.shape[0]:])
    small = np.asarray(Image.fromarray(image).resize(
        (image.shape[1] // shrink, image.shape[0] // shrink), Image.Resampling.BOX))
    image_regression(f"fractals_{filename[:-4]}", small, tolerance=tolerance, fraction=0.97)
