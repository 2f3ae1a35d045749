"""Lecture 1's scenes: environment maps on the GPU.

The lecture's four demos, and beyond them a skybox, refraction, sphere and lat-long
maps, a dynamic cube map and the limits of environment mapping. Every scene renders
with our own GLSL (``reflect`` and a cube-map look-up, in
:mod:`~labkit.render.envmap.gpu` and ``shaders/``), never VTK's image-based lighting;
each has a CPU twin, ``scene.cpu_render()``, computed by
:func:`labkit.envmap.software_reflection`. The scenes are re-exported here:
:mod:`~labkit.render.envmap.scenes` holds the mirror scenes,
:mod:`~labkit.render.envmap.dynamic_cube_map` the scene that captures its own cube
map (with :mod:`~labkit.render.envmap.capture`), :mod:`~labkit.render.envmap.common`
what they share, :mod:`~labkit.render.envmap.figures` the gallery's figures and
:mod:`~labkit.render.envmap.exercise` the shader exercise's scene.
"""

from labkit.render.envmap import dynamic_cube_map, scenes
from labkit.render.envmap.dynamic_cube_map import *
from labkit.render.envmap.scenes import *

__all__ = [*scenes.__all__, *dynamic_cube_map.__all__]
