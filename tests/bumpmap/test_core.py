"""labkit.bumpmap.core: height fields, their normals and differences, packing, tangent-space
shading, emboss, photographs' heights; importing labkit.bumpmap stays numpy-only."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from labkit import bumpmap


def test_import_is_numpy_only() -> None:
    code = ("import sys, labkit.bumpmap, labkit.bumpmap.square; "
            "bad = [m for m in ('vtk', 'vtkmodules', 'pyvista', 'ipywidgets') "
            "if m in sys.modules]; print(bad)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]"


def test_square_heights_matches_the_lecture() -> None:
    d = bumpmap.square_heights()
    assert d.shape == (257, 257)
    inside = np.zeros((257, 257), bool)
    inside[64:192, 64:192] = True
    assert np.all(d[inside] == 1.0) and np.all(d[~inside] == 0.0)


@pytest.mark.parametrize("difference", bumpmap.DIFFERENCES)
@pytest.mark.parametrize("shape", [(2, 2), (5, 7), (64, 33)])
def test_normals_are_unit_and_point_up(difference: str, shape: tuple[int, int]) -> None:
    d = np.random.default_rng(1).normal(size=shape)
    n = bumpmap.height_to_normals(d, 0.7, difference=difference)
    assert n.shape == (*shape, 3)
    np.testing.assert_allclose(np.linalg.norm(n, axis=-1), 1.0)
    assert np.all(n[..., 2] > 0)


@pytest.mark.parametrize("difference", bumpmap.DIFFERENCES)
def test_plane_gives_its_exact_normal(difference: str) -> None:
    # z = 0.3 x − 0.2 y sampled with step 0.5: every interior normal is unit(−0.3, 0.2, 1)
    y, x = np.mgrid[0:6, 0:8] * 0.5
    n = bumpmap.height_to_normals(0.3 * x - 0.2 * y, 0.5, difference=difference)
    expected = np.array([-0.3, 0.2, 1.0]) / np.linalg.norm([-0.3, 0.2, 1.0])
    np.testing.assert_allclose(n[1:-1, 1:-1], np.broadcast_to(expected, (4, 6, 3)))


def test_differences_are_the_slides_and_the_codes() -> None:
    d = bumpmap.square_heights()
    dx_back, dy_back = bumpmap.height_gradient(d, difference="backward")
    dx_fwd, dy_fwd = bumpmap.height_gradient(d, difference="forward")
    # backward d[i] − d[i−1] is 1 on the square's first column; forward d[i+1] − d[i] is
    # 1 one column earlier (bumpMap.js: d_ij − d_i(j+1) = −1 there, the normal's x)
    assert dx_back[100, 64] == 1 and dx_back[100, 63] == 0
    assert dx_fwd[100, 63] == 1 and dx_fwd[100, 64] == 0
    assert dy_back[64, 100] == 1 and dy_fwd[63, 100] == 1
    n = bumpmap.height_to_normals(d, difference="forward")
    np.testing.assert_allclose(n[100, 63], [-np.sqrt(0.5), 0, np.sqrt(0.5)])


@pytest.mark.parametrize("bad, message", [
    (np.zeros(5), "2-D"),
    (np.zeros((2, 2, 2)), "2-D"),
    ([[0.0, np.inf], [0.0, 0.0]], "finite"),
    ([[0.0, np.nan], [0.0, 0.0]], "finite"),
    (np.zeros((1, 5)), "at least 2 rows"),
])
def test_bad_height_maps_are_rejected(bad: object, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        bumpmap.height_to_normals(bad)


@pytest.mark.parametrize("spacing", [0, -1.0, float("nan"), float("inf")])
def test_bad_spacing_is_rejected(spacing: float) -> None:
    with pytest.raises(ValueError, match="spacing must be > 0"):
        bumpmap.height_to_normals(np.zeros((3, 3)), spacing)


def test_unknown_difference_lists_the_choices() -> None:
    with pytest.raises(ValueError, match="'backward', 'forward', 'central'"):
        bumpmap.height_to_normals(np.zeros((3, 3)), difference="sideways")


@pytest.mark.parametrize("n", [[0, 0, 1], [1, 0, 0], [-0.6, 0.0, 0.8], [0, -1, 0]])
def test_encode_decode_round_trip(n: list[float]) -> None:
    rgb = bumpmap.encode_normals(n)
    assert rgb.dtype == np.uint8
    np.testing.assert_allclose(bumpmap.decode_normals(rgb), n, atol=0.01)


def test_encode_matches_the_lecture_packing() -> None:
    np.testing.assert_array_equal(bumpmap.encode_normals([[0, 0, 1], [-1, 0, 0]]),
                                  [[128, 128, 255], [0, 128, 128]])
    with pytest.raises(ValueError, match=r"\[0, 255\]"):
        bumpmap.decode_normals([300.0, 0, 0])


def test_diffuse_tangent_space() -> None:
    assert bumpmap.diffuse_tangent_space([0, 0, 1], [0, 0, 5]) == pytest.approx(0.7)
    assert bumpmap.diffuse_tangent_space([0, 0, 1], [1, 0, -1]) == 0.0
    out = bumpmap.diffuse_tangent_space(np.tile([0, 0, 1.0], (3, 4, 1)), [1, 0, 1], kd=1)
    np.testing.assert_allclose(out, np.sqrt(0.5))
    with pytest.raises(ValueError, match="unit vectors"):
        bumpmap.diffuse_tangent_space([0, 0, 2], [0, 0, 1])
    with pytest.raises(ValueError, match="zero vectors"):
        bumpmap.diffuse_tangent_space([0, 0, 1], [0, 0, 0])


def test_emboss_brightens_slopes_facing_the_light() -> None:
    d = bumpmap.square_heights(33)
    out = bumpmap.emboss(d, toward=(0, 1))
    assert out[16, 7] == 0.0  # left edge rises towards a light at +x: faces away
    assert out[16, 23] == 1.0  # right edge falls towards the light: faces it
    assert out[16, 16] == 0.5 and out[2, 2] == 0.5
    with pytest.raises(ValueError, match="2-D"):
        bumpmap.emboss(np.zeros(4))


@pytest.mark.parametrize("name", bumpmap.IMAGE_NAMES)
def test_image_heights_ship_with_scikit_image(name: str) -> None:
    d = bumpmap.image_heights(name, size=32)
    assert d.shape == (32, 32) and 0 <= d.min() < d.max() <= 1


def test_image_heights_bad_name() -> None:
    with pytest.raises(ValueError, match="name must be one of"):
        bumpmap.image_heights("astronaut_cat")
