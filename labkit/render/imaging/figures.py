"""Lecture 4's gallery figures: the image operators as GLSL passes and the accumulated renders."""

from __future__ import annotations

import numpy as np

from labkit import imaging
from labkit.render.gallery import figure, side_by_side
from labkit.render.imaging.scenes import AccumulationScene, ImageOperatorScene

__all__: list[str] = []


@figure("imaging_enhance.png", lecture="04",
        description="synthetic terrain (the Honolulu stand-in) and the lecture's enhancer, GLSL")
def _enhance_figure() -> np.ndarray:
    with ImageOperatorScene() as scene:
        return side_by_side([scene.render(operator="original"), scene.render(operator="enhance")],
                            ["terrain (the Honolulu stand-in)", "the lecture's enhancer, GLSL"])


@figure("imaging_sobel.png", lecture="04",
        description="camera: standard and lecture-weighted Sobel as GLSL fragment passes")
def _sobel_figure() -> np.ndarray:
    import skimage.data

    with ImageOperatorScene(skimage.data.camera()[::2, ::2]) as scene:
        return side_by_side([scene.render(operator="original"),
                             scene.render(operator="sobel", gain=0.5),
                             scene.render(operator="sobel", gain=0.5, sobel_weights="lecture")],
                            ["camera", "Sobel 1-2-1, GLSL", "the lecture's 1-3-1, GLSL"])


@figure("imaging_pseudocolor.png", lecture="04",
        description="the 256² sinc hat in grey and pseudo-coloured by the lecture's shader")
def _pseudocolor_figure() -> np.ndarray:
    with ImageOperatorScene(imaging.sinc_hat(256)) as scene:
        return side_by_side([scene.render(operator="original"),
                             scene.render(operator="pseudo-colour")],
                            ["sinc hat, grey", "the lecture's pseudo-colour, GLSL"])


@figure("imaging_ssaa.png", lecture="04",
        description="one render vs 16 jittered renders accumulated in float")
def _ssaa_figure() -> np.ndarray:
    with AccumulationScene() as scene:
        return side_by_side([scene.render(samples=1), scene.render(samples=16)],
                            ["one render", "16 jittered renders, accumulated"])


@figure("imaging_dof.png", lecture="04",
        description="depth of field: 24 eye positions about a fixed plane through the green box")
def _dof_figure() -> np.ndarray:
    with AccumulationScene(effect="depth of field") as scene:
        return side_by_side([scene.render(samples=1),
                             scene.render(samples=24, aperture=0.3, focus=9.0)],
                            ["one render", "24 eyes about the focal plane"])


@figure("imaging_motion_blur.png", lecture="04",
        description="motion blur: 16 renders of the moving ball over the shutter time")
def _motion_blur_figure() -> np.ndarray:
    with AccumulationScene(effect="motion blur") as scene:
        return side_by_side([scene.render(samples=1), scene.render(samples=16, shutter=0.3)],
                            ["one render", "16 renders over the shutter time"])
