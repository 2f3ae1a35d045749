"""Lecture 1's scenes: the four reference demos, and beyond them a skybox, refraction,
sphere and lat-long maps, a dynamic cube map and the limits of environment mapping.

Every scene renders with our own GLSL (``reflect`` and a cube-map look-up, in
:mod:`~labkit.render.envmap.gpu` and ``shaders/``), never VTK's image-based lighting;
each has a CPU twin, ``scene.reference()``, computed by
:func:`labkit.envmap.software_reflection`. The scenes are re-exported here.
"""

from labkit.render.envmap import beyond, dynamic, lecture
from labkit.render.envmap.beyond import *
from labkit.render.envmap.dynamic import *
from labkit.render.envmap.lecture import *

__all__ = [*lecture.__all__, *beyond.__all__, *dynamic.__all__]
