"""Lecture 5, fractals: the Mandelbrot and Julia sets and the Sierpinski gasket.

:mod:`~labkit.fractals.escape_time` holds the escape counts,
:mod:`~labkit.fractals.colouring` their colourings, :mod:`~labkit.fractals.progressive`
the iteration a step at a time and :mod:`~labkit.fractals.gasket` the chaos game and box
counting; all are re-exported here.
"""

from labkit.fractals import colouring, escape_time, gasket, progressive
from labkit.fractals.colouring import *
from labkit.fractals.escape_time import *
from labkit.fractals.gasket import *
from labkit.fractals.progressive import *

__all__ = [*colouring.__all__, *gasket.__all__, *escape_time.__all__, *progressive.__all__]
