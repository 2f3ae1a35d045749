"""Lecture 2's scenes: bump maps on the GPU.

The lecture's square, VTK's normal texture, the orange, per-vertex against
per-fragment lighting, heights from a photograph, and bumpMap2's terrain.

Every scene turns a light around the surface: ``theta`` (degrees) places it, and the
play control adds the lecture's 0.01 rad a frame on top, as ``bumpMap.js`` does with
``t += 1``. Updates only change uniforms, textures' contents or vertex colours. The
scenes are re-exported here; their GL helpers are in :mod:`~labkit.render.bumpmap.gpu`.
"""

from labkit.render.bumpmap import orange, photo, square, terrain
from labkit.render.bumpmap.orange import *
from labkit.render.bumpmap.photo import *
from labkit.render.bumpmap.square import *
from labkit.render.bumpmap.terrain import *

__all__ = [*square.__all__, *orange.__all__, *photo.__all__, *terrain.__all__]
