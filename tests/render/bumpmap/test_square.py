"""labkit.render.bumpmap.square: the GPU bump shader against its numpy twin, pixel probes,
VTK's own normal texture, per-vertex against per-fragment lighting."""

from __future__ import annotations

import numpy as np
import pytest

from labkit import bumpmap
from labkit.bumpmap import square as ref
from labkit.render import bumpmap as scenes

pytestmark = pytest.mark.render


def _agreement(image: np.ndarray, expected: np.ndarray, tolerance: int = 8) -> float:
    off = np.abs(image.astype(int) - expected.astype(int)).max(axis=-1)
    return float((off <= tolerance).mean())


@pytest.fixture(scope="module")
def square() -> scenes.BumpSquareScene:
    scene = scenes.BumpSquareScene()
    yield scene
    scene.close()


@pytest.mark.parametrize("difference", ["forward", "backward"])
@pytest.mark.parametrize("theta", [0.0, 50.0, 120.0, 200.0, 305.0])
def test_gpu_square_agrees_with_the_cpu(square: scenes.BumpSquareScene, theta: float,
                                        difference: str) -> None:
    image = square.render(theta=theta, difference=difference)
    expected = ref.shade_square(ref.square_normal_map(difference),
                                ref.light_position(np.radians(theta)))
    assert image.shape == (512, 512, 3)
    assert _agreement(image, expected) >= 0.99


def _edge_pixels(row: int | None = None, col: int | None = None) -> np.ndarray:
    """Pixels whose nearest texel lies on texture row `row` (or column `col`) of the bump's
    edge, away from its corners."""
    points, inside = ref.square_hit(512)
    s, t = points[..., 0], 1 - points[..., 2]
    rows, cols = (t * 256).astype(int), (s * 256).astype(int)
    if row is not None:
        return inside & (rows == row) & (cols > 70) & (cols < 185)
    return inside & (cols == col) & (rows > 70) & (rows < 185)


def _flat_pixels() -> np.ndarray:
    points, inside = ref.square_hit(512)
    s, t = points[..., 0], 1 - points[..., 2]
    return inside & (np.abs(s - 0.5) < 0.15) & (np.abs(t - 0.5) < 0.15)


@pytest.mark.parametrize("theta, near, far", [
    (0.0, dict(row=63), dict(row=191)),     # light at +z: the edge at z ≈ 0.75 is near
    (180.0, dict(row=191), dict(row=63)),   # light at −z
    (90.0, dict(col=191), dict(col=63)),    # light at +x
])
def test_probe_near_edge_brighter_far_edge_darker(square: scenes.BumpSquareScene,
                                                  theta: float, near: dict, far: dict) -> None:
    image = square.render(theta=theta, difference="forward")[..., 0].astype(float)
    flat = image[_flat_pixels()].mean()
    near_mask, far_mask = _edge_pixels(**near), _edge_pixels(**far)
    assert near_mask.sum() > 100 and far_mask.sum() > 100
    assert image[near_mask].mean() > flat + 20
    assert image[far_mask].mean() < flat - 20
    assert image[0, 0] == 255  # white clear colour outside the square


def test_play_advances_the_light_by_the_lectures_step() -> None:
    with scenes.BumpSquareScene() as scene:
        played = scene.render(frame=100)  # t = 100: angle 1 rad
    expected = ref.shade_square(ref.square_normal_map("forward"), ref.light_position(1.0))
    assert _agreement(played, expected) >= 0.99


@pytest.mark.parametrize("theta", [30.0, 200.0])
def test_vtk_normal_texture_matches_our_shader(theta: float) -> None:
    with scenes.NormalTextureScene() as scene:
        image = scene.render(theta=theta)
    expected = ref.shade_square(ref.square_normal_map("forward"),
                                ref.light_position(np.radians(theta)))
    assert _agreement(image[:, :512], expected) >= 0.99  # ours
    assert _agreement(image[:, 512:], expected) >= 0.99  # VTK's normal texture + tangents
    edges = _edge_pixels(row=63) | _edge_pixels(row=191)
    assert np.abs(image[:, 512:][edges].astype(int) - 64).max() > 20  # VTK drew the bump


def test_per_vertex_misses_the_bump_per_fragment_does_not() -> None:
    light = ref.light_position(0.0)
    expected = ref.shade_square(ref.square_normal_map("forward"), light)
    near = _edge_pixels(row=63)
    with scenes.VertexFragmentScene() as scene:
        one = scene.render(theta=0.0, cells=1)
        fine = scene.render(cells=256)
    vertex, fragment = one[:, :512, 0].astype(int), one[:, 512:, 0].astype(int)
    assert _agreement(one[:, 512:], expected) >= 0.99
    flat = vertex[_flat_pixels()].mean()
    assert abs(vertex[near].mean() - flat) < 3  # one polygon: the edge is not there
    assert fragment[near].mean() > fragment[_flat_pixels()].mean() + 20
    assert _agreement(fine[:, :512], expected) >= 0.98  # texel-sized triangles catch up


def test_heights_module_is_what_the_scenes_use() -> None:
    n = bumpmap.height_to_normals(bumpmap.square_heights(), difference="forward")
    np.testing.assert_array_equal(ref.square_normal_map("forward"),
                                  bumpmap.encode_normals(n[:256, :256]))


def test_live_view_play_and_slider() -> None:
    from labkit.render.controls import Play, Slider
    from labkit.widgets import LiveView

    scene = scenes.BumpSquareScene()
    kinds = {c.name: type(c) for c in scene.controls()}
    assert kinds["frame"] is Play and kinds["theta"] is Slider
    view = LiveView(scene, threaded=False)
    try:
        view.set(theta=20.0)
        for frame in (25, 50, 100):  # the play control ticking: 100 frames = 1 rad
            view.set(frame=frame)
        expected = ref.shade_square(ref.square_normal_map("forward"),
                                    ref.light_position(np.radians(20.0) + 1.0))
        assert _agreement(view.frame(), expected) >= 0.99
        assert _agreement(scene.cpu_render(), expected, 0) == 1.0
    finally:
        view.close()


def test_bumpmap_as_coded_shades_the_square_sunken() -> None:
    from labkit import bumpmap
    from labkit.bumpmap import light_position, shade_square
    from labkit.render.bumpmap import BumpSquareScene

    with BumpSquareScene() as scene:
        raised = scene.render(theta=60.0)
        coded = scene.render(as_coded=True)
        twin = scene.cpu_render()
        assert (np.abs(coded.astype(int) - twin).max(-1) <= 8).mean() > 0.999
        scene.set(as_coded=False)
    sunken = bumpmap.encode_normals(
        bumpmap.height_to_normals(-bumpmap.square_heights(), difference="backward")[:256, :256])
    expected = shade_square(sunken, light_position(np.radians(60.0)), size=512)
    assert (np.abs(coded.astype(int) - expected).max(-1) <= 8).mean() > 0.999
    rim = np.abs(raised.astype(int) - coded).max(-1) > 40
    assert rim.mean() > 0.002, "the rims facing the light and away from it swap"
