"""labkit.render.envmap.scenes: pixel probes, the GPU against the CPU twin, the golden
images, the lecture's buttons."""

from __future__ import annotations

import numpy as np
import pytest

from labkit import envmap
from labkit.render.controls import Button
from labkit.render.envmap import (
    ConcaveMirror,
    MirrorSphere,
    NearbyRoom,
    ReflectingCube,
    ReflectingSphere,
    ReflectionMap,
    ReflectionMap2,
    RefractionSphere,
    SphereMapScene,
)

pytestmark = pytest.mark.render


YELLOW, CYAN, MAGENTA, WHITE = [255, 255, 0], [0, 255, 255], [255, 0, 255], [255, 255, 255]


def agreement(a: np.ndarray, b: np.ndarray, tolerance: int = 8) -> float:
    return float((np.abs(a.astype(int) - b.astype(int)).max(axis=-1) <= tolerance).mean())


def agreement_on_object(a: np.ndarray, b: np.ndarray) -> float:
    """Agreement over the pixels that are not the white background in either image."""
    mask = ~(np.all(a == 255, axis=-1) & np.all(b == 255, axis=-1))
    return float((np.abs(a.astype(int) - b.astype(int)).max(axis=-1) <= 8)[mask].mean())


@pytest.fixture(scope="module")
def reflection_map():
    with ReflectionMap() as scene:
        yield scene


def test_frame0_is_the_lectures_yellow_square(reflection_map):
    image = reflection_map.render(theta_x=0, theta_y=0, theta_z=0, frame=0)
    assert image.shape == (512, 512, 3)
    yellow = np.all(image == YELLOW, axis=-1)
    rows, cols = np.nonzero(yellow)
    assert yellow.sum() == 128 * 128
    assert (rows.min(), rows.max(), cols.min(), cols.max()) == (192, 319, 192, 319)
    assert np.all(image[~yellow] == 255)


def test_errata_normal_matrix_at_30_degrees(reflection_map):
    """The centre of the front face: −Y cyan when right, +Z yellow as coded."""
    row = round(256 - (envmap.rotation_xyz([30, 0, 0]) @ [0, 0, 0.5])[1] * 128 - 0.5)
    right = reflection_map.render(theta_x=30)
    coded = reflection_map.render(theta_x=30, as_coded=True)
    reflection_map.set(theta_x=0, as_coded=False)
    assert right[row, 256].tolist() == CYAN
    assert coded[row, 256].tolist() == YELLOW


@pytest.mark.parametrize("theta", [(30, 20, 10), (35, -50, 15), (-120, 40, 200)])
@pytest.mark.parametrize("environment", ["six colours", "room"])
@pytest.mark.parametrize("as_coded", [False, True])
def test_rotated_cube_gpu_agrees_with_cpu(reflection_map, theta, environment, as_coded):
    params = dict(theta_x=theta[0], theta_y=theta[1], theta_z=theta[2],
                  environment=environment, as_coded=as_coded, frame=0)
    gpu = reflection_map.render(**params)
    cpu = reflection_map.cpu_render(**params)
    reflection_map.set(theta_x=0, theta_y=0, theta_z=0, as_coded=False,
                       environment="six colours")
    assert agreement(gpu, cpu) >= 0.99


@pytest.mark.parametrize("environment", ["six colours", "room"])
def test_sphere_gpu_agrees_with_cpu(environment):
    with ReflectionMap2() as scene:
        params = dict(theta_x=20, theta_y=30, environment=environment)
        assert agreement(scene.render(**params), scene.cpu_render(**params)) >= 0.99
        # rotating a sphere leaves its reflection unchanged, unless the normals turn
        # the wrong way (the lecture's untransposed normal matrix)
        still = scene.render(theta_x=0, theta_y=0)
        assert agreement(scene.render(**params), still) >= 0.99
        assert agreement_on_object(scene.render(**params, as_coded=True), still) < 0.8


def test_play_turns_two_degrees_a_frame():
    with ReflectionMap() as played, ReflectionMap(theta_y=30) as direct:
        played.render(frame=0, axis="y", rotating=True)
        image = played.render(frame=15)
        assert np.allclose(played.angles(**played.params), [0, 30, 0])
        assert agreement(image, direct.render()) >= 0.999
        played.render(rotating=False, frame=40)        # paused: no spin while stopped
        assert np.allclose(played.angles(**played.params), [0, 30, 0])


def test_live_view_buttons_drive_the_scene():
    from labkit.widgets import LiveView

    view = LiveView(ReflectionMap(), threaded=False)
    try:
        buttons = {b.description: b for b in view.widget.children[-2].children}
        assert set(buttons) >= {"Rotate X", "Rotate Y", "Rotate Z", "Toggle Rotation"}
        buttons["Rotate Z"].click()
        assert view.scene.params["axis"] == "z"
        buttons["Toggle Rotation"].click()
        assert view.scene.params["rotating"] is False
        view.set(theta_x=30)
        assert view.frame().shape == (512, 512, 3)
    finally:
        view.close()


@pytest.mark.parametrize("eye_space", [False, True])
@pytest.mark.parametrize(("theta", "phi"), [(30, 30), (70, -120), (0, 0)])
def test_orbiting_eye_gpu_agrees_with_cpu(eye_space, theta, phi):
    with ReflectingCube(theta=theta, phi=phi, eye_space=eye_space,
                        environment="room") as scene:
        assert agreement(scene.render(), scene.cpu_render()) >= 0.99


def test_eye_space_differs_from_world_space_once_the_eye_moves():
    with ReflectingCube(theta=40, phi=20) as scene:
        assert agreement_on_object(scene.render(eye_space=False),
                                   scene.render(eye_space=True)) < 0.6
        # with the eye on +z the view matrix is a translation: the two agree
        assert agreement(scene.render(theta=0, phi=0, eye_space=False),
                         scene.render(theta=0, phi=0, eye_space=True)) >= 0.999


def test_nudge_buttons_add_five_degrees():
    with ReflectingCube(theta=30, phi=30) as nudged, ReflectingCube(theta=35, phi=25) as direct:
        nudged.render()
        buttons = {c.description: c for c in nudged.controls() if isinstance(c, Button)}
        nudged.press(buttons["θ +5°"])
        nudged.render()
        nudged.press(buttons["φ −5°"])
        image = nudged.render()
        assert (nudged.params["theta"], nudged.params["phi"]) == (35, 25)
        assert agreement(image, direct.render()) >= 0.999


def test_a_drag_moves_the_eye_sliders():
    with ReflectingCube(theta=30, phi=30) as scene:
        assert scene.orbit(-10, 4) == {"theta": 35, "phi": 32}


def test_reflecting_sphere_is_phong_times_the_map():
    with ReflectingSphere(theta=0, phi=0) as scene:
        image = scene.render().astype(int)
        # the lit side toward the light (1, 1, 1) in eye space is brighter than the other
        assert image[200, 310].sum() > image[310, 200].sum()
        # the map's colour is there: the centre reflects +z (yellow) times the diffuse
        # colour (1, 0.8, 0): no blue
        assert image[256, 256, 2] < 40 and image[256, 256, 0] > 100


def test_mirror_sphere_and_skybox_agree_on_orientation():
    with MirrorSphere(azimuth=0, elevation=0, environment="six colours") as scene:
        image = scene.render()
        assert image[256, 256].tolist() == YELLOW      # the face behind the camera, +z
        assert image[5, 256].tolist() == MAGENTA       # the sky straight ahead, -z
        assert agreement(image, scene.cpu_render()) >= 0.99


@pytest.mark.parametrize(("azimuth", "elevation"), [(30, 15), (-100, 40), (170, -30)])
def test_skybox_and_sphere_gpu_agree_with_cpu(azimuth, elevation):
    with MirrorSphere(azimuth=azimuth, elevation=elevation) as scene:
        assert agreement(scene.render(), scene.cpu_render()) >= 0.99


@pytest.mark.parametrize("eta", [1 / 1.52, 1 / 1.33])
def test_refraction_gpu_agrees_with_cpu(eta):
    with RefractionSphere(eta=eta, fresnel=False) as scene:
        assert agreement(scene.render(), scene.cpu_render()) >= 0.99
        # Fresnel adds reflection at the rim, dispersion splits the colours
        assert agreement(scene.render(fresnel=True), scene.cpu_render()) < 0.999
        assert agreement(scene.render(fresnel=False, dispersion=0.04), scene.cpu_render()) < 0.99


def test_concave_mirror_misses_its_self_reflection():
    with ConcaveMirror() as scene:
        gpu = scene.render()
        assert agreement(gpu, scene.cpu_render(bounces=1)) >= 0.99
        assert agreement(gpu, scene.cpu_render(bounces=3)) < 0.95


def test_nearby_room_parallax():
    with NearbyRoom() as scene:
        infinite = scene.render(at_infinity=True)
        finite = scene.render(at_infinity=False)
        assert agreement(infinite, finite) < 0.99
        assert agreement(infinite, finite) > 0.7          # only the mirror differs


def test_sphere_map_centre_and_view_dependence():
    with SphereMapScene() as scene:
        image = scene.render(azimuth=0, elevation=0)
        centre = image[236:276, 236:276].reshape(-1, 3).mean(axis=0)
        assert centre[0] > 1.3 * centre[2] and centre[1] > 1.3 * centre[2]   # +z: yellow
        turned = scene.render(azimuth=60)
        remade = scene.render(azimuth=60, view_for_map=True)
        assert agreement(turned, remade) < 0.99
        latlong = scene.render(map="lat-long")
        assert agreement(latlong, remade) < 0.9


def test_frame0_regression(image_regression, reflection_map):
    image_regression("envmap_frame0", reflection_map.render(theta_x=0, frame=0))


def test_sphere_regression(image_regression):
    with MirrorSphere(size=(256, 256)) as scene:
        image_regression("envmap_sphere", scene.render())


def test_live_view_nudge_buttons():
    from labkit.widgets import LiveView

    view = LiveView(ReflectingCube(), threaded=False)
    try:
        buttons = {b.description: b for b in view.widget.children[-2].children}
        before = view.frame()
        buttons["θ +5°"].click()
        buttons["φ −5°"].click()
        # the sliders move with the buttons, as the lecture's angles do
        assert view.controls["theta"].value == 35 and view.controls["phi"].value == 25
        assert not np.array_equal(before, view.frame())
        view.orbit(-10, 0)  # a drag moves the eye too
        assert view.controls["theta"].value == 40
    finally:
        view.close()
