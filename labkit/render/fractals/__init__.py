"""Lecture 5's scenes: the Mandelbrot and Julia sets in a fragment shader, float32
against float64, and the Sierpinski gasket; the shader's quad is in
:mod:`~labkit.render.fractals.gpu`. The scenes are re-exported here."""

from labkit.render.fractals import scenes
from labkit.render.fractals.scenes import *

__all__ = [*scenes.__all__]
