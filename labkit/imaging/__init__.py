"""Lecture 4, imaging: the fragment shader as an image operator, in numpy.

Everything lives in :mod:`~labkit.imaging.core` and is re-exported here.
"""

from labkit.imaging import core
from labkit.imaging.core import *

__all__ = [*core.__all__]
