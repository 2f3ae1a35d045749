"""Lecture 1's scenes: the four reference demos, and beyond them a skybox, refraction,
sphere and lat-long maps, a dynamic cube map and the limits of environment mapping.

Every scene renders with our own GLSL (``reflect`` and a cube-map look-up), never VTK's
image-based lighting; each has a CPU twin, ``scene.software()``, computed by
:func:`labkit.envmap.software_reflection`.
"""

from __future__ import annotations

from labkit.render.scenes.envmap import figures as _figures  # noqa: F401 -- registers them
from labkit.render.scenes.envmap.beyond import (
    ConcaveMirror,
    MirrorSphere,
    NearbyRoom,
    RefractionSphere,
    SphereMapScene,
)
from labkit.render.scenes.envmap.dynamic import DynamicCubeMap
from labkit.render.scenes.envmap.lecture import (
    ReflectingCube,
    ReflectingSphere,
    ReflectionMap,
    ReflectionMap2,
)

__all__ = ["ConcaveMirror", "DynamicCubeMap", "MirrorSphere", "NearbyRoom", "ReflectingCube",
           "ReflectingSphere", "ReflectionMap", "ReflectionMap2", "RefractionSphere",
           "SphereMapScene"]
