"""Lecture 1's live views do less work a frame without changing a pixel: the far side
culled, a preview's coarse meshes, the cube captured in the scene's own window, camera
and uniforms set only when they change."""

from __future__ import annotations

import numpy as np
import pytest

from labkit.render.envmap import DynamicCubeMap, MirrorSphere, ReflectingCube, RefractionSphere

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


def test_the_cube_captured_in_the_scenes_window_is_a_window_of_its_own():
    with DynamicCubeMap(size=(160, 128), map_size=64, orbit=40) as scene:
        scene.render()
        in_window = scene.faces
        assert in_window.shape == (6, 64, 64, 3)
        positions = scene.ball_positions(40)
        scene.size = (32, 32)  # smaller than a face: captured in a window of its own
        own = np.stack(list(scene._capture_faces(64, "room", positions)))
        assert scene._captures  # that window was made
        assert np.array_equal(own, in_window)


def test_a_capture_leaves_the_mirror_and_the_viewport_as_they_were():
    with DynamicCubeMap(size=(128, 128), map_size=64) as scene:
        first = scene.render()
        assert scene.mirror.actor.GetVisibility()
        assert scene.plotter.renderer.GetViewport() == (0.0, 0.0, 1.0, 1.0)
        scene.render(orbit=200)
        assert not np.array_equal(scene.render(), first)
        assert np.array_equal(scene.render(orbit=100), first)  # the default orbit again


def test_a_live_view_captures_a_face_a_step_and_may_stop_between_them():
    with DynamicCubeMap(size=(128, 128), map_size=64) as scene:
        scene.render()
        steps = list(scene.passes(orbit=150))
        assert steps[0].shape[0] < 128 and steps[1:7] == [None] * 6
        assert np.array_equal(steps[-1], scene.render())
        with DynamicCubeMap(size=(128, 128), map_size=64, orbit=150) as fresh:
            fresh.render()
            assert np.array_equal(scene.faces, fresh.faces)
        passes = scene.passes(orbit=250)
        next(passes), next(passes), next(passes)  # the preview and two faces
        passes.close()  # a newer event: the mirror and the whole window are back
        assert scene.mirror.actor.GetVisibility()
        assert scene.plotter.renderer.GetViewport() == (0.0, 0.0, 1.0, 1.0)
        with DynamicCubeMap(size=(128, 128), map_size=64, orbit=250) as fresh:
            assert np.array_equal(scene.render(), fresh.render())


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
