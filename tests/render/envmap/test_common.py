"""labkit.render.envmap.common: a mirror scene does less work a frame without changing a
pixel: the far side culled, a preview's coarse sphere, camera and uniforms set only when
they change."""

from __future__ import annotations

import numpy as np
import pytest

from labkit.render.envmap import MirrorSphere, ReflectingCube, RefractionSphere

pytestmark = pytest.mark.render


@pytest.mark.parametrize("make", [lambda: MirrorSphere(size=(160, 160)),
                                  lambda: ReflectingCube(size=(160, 160), theta=50),
                                  lambda: RefractionSphere(size=(160, 160))])
def test_culling_the_far_side_keeps_the_picture(make):
    with make() as scene:
        culled = scene.render()
        side = scene.mirror.actor.prop.culling
        assert side in ("front", "back")  # the sphere is wound clockwise, the cube not
        scene.mirror.actor.prop.culling = "none"
        assert np.array_equal(scene.render(), culled)


def test_a_preview_draws_the_coarse_sphere_and_the_exact_frame_the_lectures():
    def cells(scene):
        return scene.mirror.actor.GetMapper().GetInput().GetNumberOfCells()

    with MirrorSphere(size=(150, 150)) as scene:
        exact = scene.render()
        assert cells(scene) == 4096
        preview = scene.preview(azimuth=40)
        assert preview.shape[0] in (75, 50) and cells(scene) == 1024  # k = 2 or 3
        assert np.array_equal(scene.render(azimuth=30), exact)
        assert cells(scene) == 4096


def test_the_camera_is_placed_again_when_something_else_moved_it():
    with MirrorSphere(size=(96, 96)) as scene:
        first = scene.render()
        scene.plotter.camera.Azimuth(40)
        assert np.array_equal(scene.render(), first)


def test_a_uniform_set_twice_and_changed_back_takes_effect():
    with RefractionSphere(size=(96, 96)) as scene:
        glass = scene.render()
        water = scene.render(eta=0.752)
        assert not np.array_equal(glass, water)
        assert np.array_equal(scene.render(eta=round(1 / 1.52, 3)), glass)
        assert np.array_equal(scene.render(), glass)
