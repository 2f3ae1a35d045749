"""labkit.bumpmap: height maps, normals, Blinn's perturbed normal, tangent-space shading."""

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


def test_perturbed_normal_of_the_plane_and_the_slides_sign() -> None:
    n = bumpmap.perturb_normal([1, 0, 0], [0, 1, 0], 0.4, -0.25)
    np.testing.assert_allclose(n, np.array([-0.4, 0.25, 1]) / np.linalg.norm([-0.4, 0.25, 1]))
    # the slide's version, d_v (n × p_u), tilts the wrong way in v
    slide = np.array([0, 0, 1]) + 0.4 * np.cross([0, 0, 1], [0, 1, 0]) \
        - 0.25 * np.cross([0, 0, 1], [1, 0, 0])
    assert np.sign(slide[1]) != np.sign(n[1])


def test_perturbed_normal_matches_the_displaced_surface() -> None:
    # a sphere with a small displacement: compare with the normal of p + d n by finite
    # differences; the dropped d·n_u terms are O(d), so use a tiny amplitude
    amplitude = 1e-4

    def displaced(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        p, _, _ = bumpmap.sphere_patch(u, v)
        d = amplitude * np.sin(40 * u) * np.cos(30 * v)
        return p * (1 + d)[..., None]

    u, v, h = 0.7, 0.3, 1e-6
    p_u_true = (displaced(u + h, v) - displaced(u - h, v)) / (2 * h)
    p_v_true = (displaced(u, v + h) - displaced(u, v - h)) / (2 * h)
    truth = np.cross(p_u_true, p_v_true)
    truth /= np.linalg.norm(truth)
    _, p_u, p_v = bumpmap.sphere_patch(u, v)
    d_u = amplitude * 40 * np.cos(40 * u) * np.cos(30 * v)
    d_v = -amplitude * 30 * np.sin(40 * u) * np.sin(30 * v)
    np.testing.assert_allclose(bumpmap.perturb_normal(p_u, p_v, d_u, d_v), truth, atol=2e-4)


def test_perturbed_normal_broadcasts_and_rejects_parallel() -> None:
    p_u = np.tile([1.0, 0, 0], (4, 5, 1))
    out = bumpmap.perturb_normal(p_u, [0, 1.0, 0], np.zeros((4, 5)), 0.0)
    assert out.shape == (4, 5, 3)
    with pytest.raises(ValueError, match="parallel"):
        bumpmap.perturb_normal([1, 0, 0], [-2, 0, 0], 0, 0)
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\)"):
        bumpmap.perturb_normal([1, 0], [0, 1], 0, 0)


def test_tangent_frame_is_right_handed_and_orthonormal() -> None:
    _, p_u, p_v = bumpmap.sphere_patch(np.linspace(0, 6, 7), np.linspace(-1.2, 1.2, 7))
    frame = bumpmap.tangent_frame(p_u, p_v)
    np.testing.assert_allclose(frame @ np.swapaxes(frame, -1, -2),
                               np.broadcast_to(np.eye(3), frame.shape), atol=1e-12)
    np.testing.assert_allclose(np.cross(frame[:, 0], frame[:, 1]), frame[:, 2], atol=1e-12)


def test_sphere_normal_map_flat_and_dimpled() -> None:
    flat = bumpmap.sphere_normal_map(np.zeros((16, 32)))
    np.testing.assert_allclose(flat, np.broadcast_to([0, 0, 1.0], flat.shape), atol=1e-12)
    d = bumpmap.orange_heights((64, 128), count=40, radius=0.2, seed=3)
    n = bumpmap.sphere_normal_map(d, strength=0.05)
    np.testing.assert_allclose(np.linalg.norm(n, axis=-1), 1.0)
    assert n[..., 2].min() < 0.99 and d.min() < -0.9 and d.max() == 0.0


def test_orange_dimples_are_round_on_the_sphere() -> None:
    d = bumpmap.orange_heights((128, 256), count=1, radius=0.3, seed=5)
    u, v = np.meshgrid(2 * np.pi * (np.arange(256) + 0.5) / 256,
                       np.pi * ((np.arange(128) + 0.5) / 128 - 0.5))
    p, _, _ = bumpmap.sphere_patch(u, v)
    deepest = p[np.unravel_index(np.argmin(d), d.shape)]
    angle = np.arccos(np.clip(p @ deepest, -1, 1))
    assert np.all(d[angle > 0.31] == 0) and np.all(d[angle < 0.25] < 0)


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


def test_bumpmap_js_layout_shades_the_square_as_sunken() -> None:
    # bumpMap.js: normals[i][j] = (d_ij − d_(i+1)j, d_ij − d_i(j+1), 1), row i uploaded
    # with UNPACK_FLIP_Y (i = 0 at t = 1), texture s along +z and t along +x, frame
    # T = +x, B = N × T = −z. Our texel (row r along 1 − z, column c along x) therefore
    # reads its texel [255 − c, 255 − r]: the map of the *negated* heights.
    d = bumpmap.square_heights()
    coded = np.stack([d[:256, :256] - d[1:, :256], d[:256, :256] - d[:256, 1:],
                      np.ones((256, 256))], axis=-1)
    coded /= np.linalg.norm(coded, axis=-1, keepdims=True)
    r, c = np.mgrid[0:256, 0:256]
    sunken = bumpmap.height_to_normals(-d, difference="backward")[:256, :256]
    np.testing.assert_allclose(coded[255 - c, 255 - r], sunken)
