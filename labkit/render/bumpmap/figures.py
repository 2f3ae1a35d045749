"""Lecture 2's gallery figures.

The lecture's square, per-vertex against per-fragment lighting, VTK's normal texture,
the orange and bumpMap2's terrain.
"""

from __future__ import annotations

import numpy as np

from labkit.render.bumpmap.orange import OrangeScene
from labkit.render.bumpmap.square import BumpSquareScene, NormalTextureScene, VertexFragmentScene
from labkit.render.bumpmap.terrain import EYE_PHI0, EYE_THETA0, TerrainBumpScene
from labkit.render.gallery import figure, side_by_side

__all__: list[str] = []


@figure("bump_square.png", lecture="02",
        description="bumpMap: the raised square on one polygon, light at θ = 60°")
def bump_square() -> np.ndarray:
    with BumpSquareScene() as scene:
        return scene.render(theta=60.0)


@figure("bump_vertex_vs_fragment.png", lecture="02",
        description="per-vertex (left, 16×16 cells) vs per-fragment (right) lighting")
def bump_vertex_vs_fragment() -> np.ndarray:
    with VertexFragmentScene() as scene:
        frame = scene.render(cells=16)
    return side_by_side(np.hsplit(frame, 2), ["per vertex (Gouraud), 16×16 cells",
                                              "per fragment (our bump shader)"])


@figure("bump_normal_texture.png", lecture="02",
        description="our GLSL bump shader (left) and VTK's normal texture (right)")
def bump_normal_texture() -> np.ndarray:
    with NormalTextureScene() as scene:
        frame = scene.render()
    return side_by_side(np.hsplit(frame, 2), ["our GLSL bump shader", "VTK's normal texture"])


@figure("bump_orange.png", lecture="02",
        description="the orange: dimples as a normal map on a sphere, light at θ = 40°")
def bump_orange() -> np.ndarray:
    with OrangeScene() as scene:
        return scene.render(theta=40.0)[:, :512]


@figure("bump_baked_vs_bump.png", lecture="02",
        description="bump map (left) vs a photo of the peel taken at θ = 0 on a lit sphere "
                    "(right), light moved to 90°")
def bump_baked_vs_bump() -> np.ndarray:
    with OrangeScene() as scene:
        frame = scene.render(theta=90.0, baked_at=0.0)
    return side_by_side(np.hsplit(frame, 2), ["bump map, light at 90°",
                                              "photo taken at θ = 0, lit sphere"])


@figure("bump_terrain.png", lecture="02",
        description="bumpMap2: terrain heights on the one square, ambient 0.2, light at "
                    "θ = 60°, from the lecture's eye and after θ +30°, φ +25°")
def bump_terrain() -> np.ndarray:
    with TerrainBumpScene() as scene:
        lecture = scene.render()
        moved = scene.render(eye_theta=EYE_THETA0 + 30.0, eye_phi=EYE_PHI0 + 25.0)
    return side_by_side([lecture, moved], ["bumpMap2, the lecture's eye (2, 2, 2)",
                                           "eye θ +30°, φ +25°"])
