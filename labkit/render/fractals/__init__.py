"""Lecture 5's scenes, re-exported: Mandelbrot and Julia sets, float32 limits, the gasket.

The sets are drawn in a fragment shader (its quad in :mod:`~labkit.render.fractals.gpu`),
float32 beside float64, and the Sierpinski gasket as points and triangles.
"""

from labkit.render.fractals import scenes
from labkit.render.fractals.scenes import *

__all__ = [*scenes.__all__]
