"""Lecture 5, fractals: the Mandelbrot and Julia sets and the Sierpinski gasket.

:mod:`~labkit.fractals.core` holds the escape counts, :mod:`~labkit.fractals.colour`
their colourings, :mod:`~labkit.fractals.progressive` the iteration a step at a time
and :mod:`~labkit.fractals.gasket` the chaos game and box counting; all are
re-exported here.
"""

from labkit.fractals import colour, core, gasket, progressive
from labkit.fractals.colour import *
from labkit.fractals.core import *
from labkit.fractals.gasket import *
from labkit.fractals.progressive import *

__all__ = [*colour.__all__, *gasket.__all__, *core.__all__, *progressive.__all__]
