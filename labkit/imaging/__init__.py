"""Lecture 4, imaging: the fragment shader as an image operator, in numpy.

:mod:`~labkit.imaging.images` checks and shifts images, :mod:`~labkit.imaging.operators`
holds the lecture's operators (enhance, Sobel, pseudo-colour, the 4-neighbour mean),
:mod:`~labkit.imaging.convolution` filtering by shifted copies and directly,
:mod:`~labkit.imaging.accumulation` the accumulation buffer and its jitter,
:mod:`~labkit.imaging.packing` values in RGBA and 8-bit texels, and
:mod:`~labkit.imaging.synthetic` the test images; all are re-exported here.
"""

from labkit.imaging import accumulation, convolution, images, operators, packing, synthetic
from labkit.imaging.accumulation import *
from labkit.imaging.convolution import *
from labkit.imaging.images import *
from labkit.imaging.operators import *
from labkit.imaging.packing import *
from labkit.imaging.synthetic import *

__all__ = [*images.__all__, *operators.__all__, *convolution.__all__, *accumulation.__all__,
           *packing.__all__, *synthetic.__all__]
