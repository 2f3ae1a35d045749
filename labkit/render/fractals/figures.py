"""Lecture 5's gallery figures: the lecture's view, a zoom, the float32 limit, the gasket."""

from __future__ import annotations

import numpy as np

from labkit.render.fractals.scenes import GasketScene, MandelbrotScene, PrecisionScene
from labkit.render.gallery import figure, side_by_side

__all__: list[str] = []


@figure("fractal_mandelbrot_lecture.png", lecture="05",
        description="mandelbrot2 as in the lecture: size 8 around (-2, -1), its colouring")
def _lecture_figure() -> np.ndarray:
    with MandelbrotScene() as scene:
        return scene.render()


@figure("fractal_mandelbrot_zoom.png", lecture="05",
        description="a zoom into the seahorse valley, smooth escape-time colouring")
def _zoom_figure() -> np.ndarray:
    with MandelbrotScene() as scene:
        return scene.render(cx=-0.7453, cy=0.1127, size=0.01, max_iter=400,
                            colouring="smooth")


@figure("fractal_precision.png", lecture="05",
        description="size 3e-6: float32 shader (left) turns to blocks, float64 numpy (right)")
def _precision_figure() -> np.ndarray:
    with PrecisionScene() as scene:
        frame = scene.render()
    panel = PrecisionScene.panel
    return side_by_side([frame[:, :panel], frame[:, -panel:]],
                        ["float32 shader", "float64 numpy"])


@figure("fractal_gasket.png", lecture="05",
        description="Sierpinski gasket: 5000 chaos-game points over depth-4 subdivision")
def _gasket_figure() -> np.ndarray:
    with GasketScene() as scene:
        return scene.render(mode="both")
