"""Lecture 1, reflection and environment maps, in numpy.

:mod:`~labkit.envmap.core` holds the vectors and cube maps, :mod:`~labkit.envmap.maps`
sphere and lat-long maps, :mod:`~labkit.envmap.software` the CPU mirror renderer and
:mod:`~labkit.envmap.textures` the lecture's generated maps; all are re-exported here.
"""

from labkit.envmap import core, maps, software, textures
from labkit.envmap.core import *
from labkit.envmap.maps import *
from labkit.envmap.software import *
from labkit.envmap.textures import *

__all__ = [*core.__all__, *maps.__all__, *software.__all__, *textures.__all__]
