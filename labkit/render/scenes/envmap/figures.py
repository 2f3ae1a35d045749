"""Lecture 1's gallery figures."""

from __future__ import annotations

import numpy as np

from labkit import envmap
from labkit.render.gallery import figure

__all__: list[str] = []


def _side_by_side(*images: np.ndarray, gap: int = 8) -> np.ndarray:
    height = max(i.shape[0] for i in images)
    parts = []
    for index, image in enumerate(images):
        if index:
            parts.append(np.full((height, gap, 3), 255, np.uint8))
        parts.append(image)
    return np.hstack(parts)


@figure("envmap_reflection_frame0.png", lecture="01",
        description="reflectionMap at θ = 0: a solid yellow square 128 px wide on white")
def reflection_frame0() -> np.ndarray:
    from labkit.render.scenes.envmap.lecture import ReflectionMap

    with ReflectionMap() as scene:
        return scene.render()


@figure("envmap_errata_30deg.png", lecture="01",
        description="reflectionMap at θx = 30°: correct (front face centre cyan) and as "
                    "coded in the lecture (yellow)")
def errata_30deg() -> np.ndarray:
    from labkit.render.scenes.envmap.lecture import ReflectionMap

    with ReflectionMap(theta_x=30) as scene:
        right = scene.render()
        coded = scene.render(as_coded=True)
    return _side_by_side(right, coded)


@figure("envmap_sphere.png", lecture="01",
        description="a mirror sphere in the labelled room, with the skybox")
def mirror_sphere() -> np.ndarray:
    from labkit.render.scenes.envmap.beyond import MirrorSphere

    with MirrorSphere() as scene:
        return scene.render()


@figure("envmap_refraction.png", lecture="01",
        description="a glass sphere (η = 1/1.52) with Schlick's Fresnel mix")
def refraction() -> np.ndarray:
    from labkit.render.scenes.envmap.beyond import RefractionSphere

    with RefractionSphere() as scene:
        return scene.render()


@figure("envmap_dynamic_cubemap.png", lecture="01",
        description="static map (left) misses the balls; the dynamic cube map shows them")
def dynamic_cubemap() -> np.ndarray:
    from labkit.render.scenes.envmap.dynamic import DynamicCubeMap

    with DynamicCubeMap() as scene:
        static = scene.render(dynamic=False)
        dynamic = scene.render(dynamic=True)
    return _side_by_side(static, dynamic)


@figure("envmap_cross.png", lecture="01",
        description="the dynamic cube map unfolded as a cross (+y above +z; -x +z +x -z)")
def cross() -> np.ndarray:
    from labkit.render.scenes.envmap.dynamic import DynamicCubeMap

    with DynamicCubeMap() as scene:
        scene.render()
        return envmap.cube_to_cross(scene.faces, fill=255)


@figure("envmap_parallax.png", lecture="01",
        description="a nearby room: environment at infinity (left) vs following R to the "
                    "wall (right)")
def parallax() -> np.ndarray:
    from labkit.render.scenes.envmap.beyond import NearbyRoom

    with NearbyRoom() as scene:
        return _side_by_side(scene.render(at_infinity=True), scene.render(at_infinity=False))


@figure("envmap_concave.png", lecture="01",
        description="a corner of three mirrors: environment mapped (GPU, left) vs traced "
                    "with three bounces (CPU, right)")
def concave() -> np.ndarray:
    from labkit.render.scenes.envmap.beyond import ConcaveMirror

    with ConcaveMirror() as scene:
        return _side_by_side(scene.render(), scene.software(bounces=3))


@figure("envmap_spheremap.png", lecture="01",
        description="OpenGL sphere map (left) and lat-long map (right) on the mirror sphere")
def sphere_map() -> np.ndarray:
    from labkit.render.scenes.envmap.beyond import SphereMapScene

    with SphereMapScene() as scene:
        return _side_by_side(scene.render(), scene.render(map="lat-long", elevation=15,
                                                           azimuth=30))
