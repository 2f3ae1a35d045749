"""Lecture 1's gallery figures."""

from __future__ import annotations

import numpy as np

from labkit import envmap
from labkit.render.gallery import figure, side_by_side

__all__: list[str] = []


@figure("envmap_reflection_frame0.png", lecture="01",
        description="reflectionMap at θ = 0: a solid yellow square 128 px wide on white")
def reflection_frame0() -> np.ndarray:
    from labkit.render.envmap.scenes import ReflectionMap

    with ReflectionMap() as scene:
        return scene.render()


@figure("envmap_errata_30deg.png", lecture="01",
        description="reflectionMap at θx = 30°: correct (front face centre cyan) and as "
                    "coded in the lecture (yellow)")
def errata_30deg() -> np.ndarray:
    from labkit.render.envmap.scenes import ReflectionMap

    with ReflectionMap(theta_x=30) as scene:
        right = scene.render()
        coded = scene.render(as_coded=True)
    return side_by_side([right, coded], ["correct normal matrix: centre −Y, cyan",
                                         "as coded in the lecture: +Z, yellow"])


@figure("envmap_sphere.png", lecture="01",
        description="a mirror sphere in the labelled room, with the skybox")
def mirror_sphere() -> np.ndarray:
    from labkit.render.envmap.scenes import MirrorSphere

    with MirrorSphere() as scene:
        return scene.render()


@figure("envmap_refraction.png", lecture="01",
        description="a glass sphere (η = 1/1.52) with Schlick's Fresnel mix")
def refraction() -> np.ndarray:
    from labkit.render.envmap.scenes import RefractionSphere

    with RefractionSphere() as scene:
        return scene.render()


@figure("envmap_dynamic_cubemap.png", lecture="01",
        description="static map (left) misses the balls; the dynamic cube map shows them")
def dynamic_cubemap() -> np.ndarray:
    from labkit.render.envmap.dynamic_cube_map import DynamicCubeMap

    with DynamicCubeMap() as scene:
        static = scene.render(dynamic=False)
        dynamic = scene.render(dynamic=True)
    return side_by_side([static, dynamic], ["static map: no balls in the mirror",
                                            "dynamic cube map, six 90° cameras"])


@figure("envmap_cross.png", lecture="01",
        description="the dynamic cube map unfolded as a cross (+y above +z; -x +z +x -z)")
def cross() -> np.ndarray:
    from labkit.render.envmap.dynamic_cube_map import DynamicCubeMap

    with DynamicCubeMap() as scene:
        scene.render()
        assert scene.faces is not None  # a render sets the faces it mapped
        return envmap.cube_to_cross(scene.faces, fill=255)


@figure("envmap_parallax.png", lecture="01",
        description="a nearby room: environment at infinity (left) vs following R to the "
                    "wall (right)")
def parallax() -> np.ndarray:
    from labkit.render.envmap.scenes import NearbyRoom

    with NearbyRoom() as scene:
        return side_by_side([scene.render(at_infinity=True), scene.render(at_infinity=False)],
                            ["environment at infinity", "R followed to the nearby wall"])


@figure("envmap_concave.png", lecture="01",
        description="a corner of three mirrors: environment mapped (GPU, left) vs traced "
                    "with three bounces (CPU, right)")
def concave() -> np.ndarray:
    from labkit.render.envmap.scenes import ConcaveMirror

    with ConcaveMirror() as scene:
        return side_by_side([scene.render(), scene.cpu_render(bounces=3)],
                            ["environment mapped (GPU, one bounce)",
                             "ray traced (CPU, three bounces)"])


@figure("envmap_spheremap.png", lecture="01",
        description="OpenGL sphere map (left) and lat-long map (right) on the mirror sphere")
def sphere_map() -> np.ndarray:
    from labkit.render.envmap.scenes import SphereMapScene

    with SphereMapScene() as scene:
        return side_by_side([scene.render(), scene.render(map="lat-long", elevation=15,
                                                          azimuth=30)],
                            ["sphere map (GL_SPHERE_MAP)", "latitude–longitude map"])
