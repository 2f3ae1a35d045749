"""Lecture 3's scenes, re-exported: cubet, translucency methods, fog, antialiasing.

The figures are in :mod:`~labkit.render.blending.figures`.
"""

from labkit.render.blending import antialias, cubet, fog, gpu, translucency
from labkit.render.blending.antialias import *
from labkit.render.blending.cubet import *
from labkit.render.blending.fog import *
from labkit.render.blending.gpu import *
from labkit.render.blending.translucency import *

__all__ = [*cubet.__all__, *translucency.__all__, *fog.__all__, *antialias.__all__,
           *gpu.__all__]
