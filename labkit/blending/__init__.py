"""Lecture 3, compositing and blending, in numpy.

:mod:`~labkit.blending.core` holds the frame buffer's arithmetic (blend factors, the
over operator, fog), :mod:`~labkit.blending.raster` coverage and a CPU ground truth for
translucent polygons, :mod:`~labkit.blending.oit` weighted blended order-independent
transparency, and :mod:`~labkit.blending.cube` the lecture's cube; all are re-exported
here.
"""

from labkit.blending import core, cube, oit, raster
from labkit.blending.core import *
from labkit.blending.cube import *
from labkit.blending.oit import *
from labkit.blending.raster import *

__all__ = [*raster.__all__, *core.__all__, *cube.__all__, *oit.__all__]
