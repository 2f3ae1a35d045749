"""The scenes of lecture 2, bump maps: the lecture's square, VTK's normal texture, the
orange, per-vertex against per-fragment lighting, and heights from a photograph.

Every scene turns a light around the surface: ``theta`` (degrees) places it, and the
play control adds the lecture's 0.01 rad a frame on top, as ``bumpMap.js`` does with
``t += 1``. Updates only change uniforms, textures' contents or vertex colours.
"""

from __future__ import annotations

from labkit._bumpmap_reference import SQUARE_FRAME, light_position, shade_square, square_hit
from labkit.render.scenes.bumpmap._common import (
    RADIANS_PER_FRAME,
    coded_normal_map,
    square_normal_map,
)
from labkit.render.scenes.bumpmap.orange import OrangeScene
from labkit.render.scenes.bumpmap.photo import ImageBumpScene
from labkit.render.scenes.bumpmap.square import (
    BumpSquareScene,
    NormalTextureScene,
    VertexFragmentScene,
)
from labkit.render.scenes.bumpmap.terrain import TerrainBumpScene, terrain_normal_map

__all__ = ["RADIANS_PER_FRAME", "SQUARE_FRAME", "BumpSquareScene", "ImageBumpScene",
           "NormalTextureScene", "OrangeScene", "TerrainBumpScene", "VertexFragmentScene",
           "coded_normal_map", "light_position", "shade_square", "square_hit",
           "square_normal_map", "terrain_normal_map"]
