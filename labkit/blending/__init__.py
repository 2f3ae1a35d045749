"""Lecture 3, compositing and blending, in numpy.

:mod:`~labkit.blending.compositing` holds the frame buffer's blending arithmetic (blend
factors and equations, the over operator, a canvas on its page),
:mod:`~labkit.blending.accumulation` the 8-bit accumulation buffer,
:mod:`~labkit.blending.fog` fixed-function fog, :mod:`~labkit.blending.raster` coverage
and a CPU ground truth for translucent polygons, :mod:`~labkit.blending.oit` weighted
blended order-independent transparency, and :mod:`~labkit.blending.cube` the lecture's
cube; all are re-exported here.
"""

from labkit.blending import accumulation, compositing, cube, fog, oit, raster
from labkit.blending.accumulation import *
from labkit.blending.compositing import *
from labkit.blending.cube import *
from labkit.blending.fog import *
from labkit.blending.oit import *
from labkit.blending.raster import *

__all__ = [*raster.__all__, *compositing.__all__, *accumulation.__all__, *fog.__all__,
           *cube.__all__, *oit.__all__]
