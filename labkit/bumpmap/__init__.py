"""Lecture 2, bump maps, in numpy.

:mod:`~labkit.bumpmap.surfaces` holds Blinn's perturbed normal on parametric surfaces,
:mod:`~labkit.bumpmap.core` height fields, normal maps and tangent-space shading,
:mod:`~labkit.bumpmap.square` the lecture's demo square traced on the CPU,
:mod:`~labkit.bumpmap.terrain` bumpMap2's terrain, and :mod:`~labkit.bumpmap.meshes`
the square and sphere as arrays; all are re-exported here.
"""

from labkit.bumpmap import core, meshes, square, surfaces, terrain
from labkit.bumpmap.core import *
from labkit.bumpmap.meshes import *
from labkit.bumpmap.square import *
from labkit.bumpmap.surfaces import *
from labkit.bumpmap.terrain import *

__all__ = [*surfaces.__all__, *core.__all__, *square.__all__, *terrain.__all__,
           *meshes.__all__]
