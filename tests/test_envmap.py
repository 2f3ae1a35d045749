"""Tests of labkit.envmap: reflection, refraction, Fresnel, cube, sphere and lat-long maps."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from labkit import envmap as E

rng = np.random.default_rng(1)


def unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def test_import_is_numpy_only():
    code = ("import sys, labkit.envmap; bad = [m for m in ('vtk', 'vtkmodules', 'pyvista', "
            "'ipywidgets') if m in sys.modules]; print(bad); sys.exit(bool(bad))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


# -- reflect -----------------------------------------------------------------------------
@pytest.mark.parametrize(("I", "N", "R"), [
    ([0, 0, -1], [0, 0, 1], [0, 0, 1]),
    ([1, -1, 0], [0, 1, 0], [1, 1, 0]),
    ([0.3, 0.2, -0.5], [0, 0, 1], [0.3, 0.2, 0.5]),
    ([0, 0, 1], [0, 0, 1], [0, 0, -1]),           # from behind: GLSL does not care
    ([2, 0, 0], [1, 0, 0], [-2, 0, 0]),           # length is kept
])
def test_reflect_values(I, N, R):
    assert np.allclose(E.reflect(I, N), R)


@pytest.mark.parametrize("shape", [(3,), (5, 3), (4, 2, 3)])
def test_reflect_broadcasts_and_keeps_length(shape):
    I = rng.normal(size=shape)
    N = unit(rng.normal(size=shape))
    R = E.reflect(I, N)
    assert R.shape == shape
    assert np.allclose(np.linalg.norm(R, axis=-1), np.linalg.norm(I, axis=-1))
    # the angle with N flips sign, the tangential part stays
    assert np.allclose(np.sum(R * N, -1), -np.sum(I * N, -1))
    assert np.allclose(E.reflect(R, N), I)


def test_reflect_broadcasts_one_normal_over_many():
    I = rng.normal(size=(7, 3))
    assert E.reflect(I, [0, 1, 0]).shape == (7, 3)


def test_lecture_form_is_reflect_of_minus_v():
    V = rng.normal(size=(10, 3))
    N = unit(rng.normal(size=(10, 3)))
    assert np.allclose(E.reflect_toward_viewer(V, N), E.reflect(-V, N))
    # the slide's R = 2(N.V)N V (no minus) would not be a reflection: check ours is
    assert np.allclose(np.linalg.norm(E.reflect_toward_viewer(V, N), axis=-1),
                       np.linalg.norm(V, axis=-1))


@pytest.mark.parametrize(("func", "args", "match"), [
    (E.reflect, ([0, 0, -1], [0, 0, 2]), "N must contain unit vectors"),
    (E.reflect, ([0, 0, -1], [0, 0, 0]), "N must not contain zero vectors"),
    (E.reflect, ([0, 0], [0, 0, 1]), r"I must have shape \(\.\.\., 3\)"),
    (E.reflect, ([0, np.nan, 1], [0, 0, 1]), "I must contain only finite"),
    (E.reflect, ([[0, 0, 1]] * 2, [[0, 0, 1]] * 3), "broadcast"),
    (E.reflect_toward_viewer, ([0, 0, 1], [0, 0, 3]), "N must contain unit"),
    (E.refract, ([0, 0, -1], [0, 0, 1], 0.0), "eta must be > 0"),
    (E.refract, ([0, 0, -2], [0, 0, 1], 0.5), "I must contain unit"),
    (E.refract, ([0, 0, -1], [0, 0, 1], np.nan), "eta must contain only finite"),
    (E.fresnel_schlick, ([0, 0, -1], [0, 0, 1], -1.0), "eta must be > 0"),
])
def test_bad_input_names_the_argument(func, args, match):
    with pytest.raises(ValueError, match=match):
        func(*args)


# -- refract and Fresnel -----------------------------------------------------------------
@pytest.mark.parametrize("eta", [1 / 1.52, 1 / 1.33, 1.0, 1.33])
@pytest.mark.parametrize("angle", [0, 20, 45, 70])
def test_refract_obeys_snell(eta, angle):
    a = np.radians(angle)
    I = np.array([np.sin(a), 0.0, -np.cos(a)])
    T = E.refract(I, [0, 0, 1], eta)
    sin_t = eta * np.sin(a)
    if sin_t > 1:
        assert np.array_equal(T, np.zeros(3))
        return
    assert np.isclose(np.linalg.norm(T), 1.0)
    assert np.isclose(T[0], sin_t) and T[2] < 0 and T[1] == 0


def test_refract_total_internal_reflection_is_zero_vector_per_element():
    I = unit([[0.8, 0, -0.6], [0.1, 0, -0.99]])
    T = E.refract(I, [0, 0, 1], 1.5)
    assert np.array_equal(T[0], [0, 0, 0]) and np.linalg.norm(T[1]) > 0.99


def test_refract_eta_array_broadcasts():
    T = E.refract([[0.6, 0, -0.8]] * 3, [0, 0, 1], np.array([0.5, 1.0, 2.0]))
    assert T.shape == (3, 3)
    assert np.allclose(T[1], [0.6, 0, -0.8]) and np.array_equal(T[2], np.zeros(3))


def test_fresnel_schlick_limits():
    assert np.isclose(E.fresnel_schlick([0, 0, -1], [0, 0, 1], 1 / 1.5), 0.04)
    assert np.isclose(E.fresnel_schlick([1, 0, 0], [0, 0, 1], 1 / 1.5), 1.0)
    assert E.fresnel_schlick(unit([0.8, 0, -0.6]), [0, 0, 1], 1.5) == 1.0   # past critical
    angles = np.radians(np.linspace(0, 89, 30))
    I = np.stack([np.sin(angles), 0 * angles, -np.cos(angles)], -1)
    F = E.fresnel_schlick(I, [0, 0, 1], 1 / 1.33)
    assert np.all(np.diff(F) >= 0) and F.min() >= 0 and F.max() <= 1


# -- cube maps ---------------------------------------------------------------------------
# GL 4.6 Table 8.19, written out face by face: R -> (face, sc, tc, ma)
GL_TABLE = [
    (lambda r: (0, -r[2], -r[1], r[0]), lambda r: r[0] > 0),
    (lambda r: (1, r[2], -r[1], r[0]), lambda r: r[0] < 0),
    (lambda r: (2, r[0], r[2], r[1]), lambda r: r[1] > 0),
    (lambda r: (3, r[0], -r[2], r[1]), lambda r: r[1] < 0),
    (lambda r: (4, r[0], -r[1], r[2]), lambda r: r[2] > 0),
    (lambda r: (5, -r[0], -r[1], r[2]), lambda r: r[2] < 0),
]


@pytest.mark.parametrize("face", range(6))
def test_cube_face_uv_matches_the_gl_table(face):
    axis, sign = divmod(face, 2)
    R = rng.uniform(-0.9, 0.9, size=(200, 3))
    R[:, axis] = (-1) ** sign * rng.uniform(1.0, 3.0, size=200)
    got_face, s, t = E.cube_face_uv(R)
    assert np.all(got_face == face)
    for r, gs, gt in zip(R, s, t, strict=True):
        _, sc, tc, ma = GL_TABLE[face][0](r)
        assert np.isclose(gs, (sc / abs(ma) + 1) / 2) and np.isclose(gt, (tc / abs(ma) + 1) / 2)


@pytest.mark.parametrize(("R", "expected"), [
    ([1, 0, 0], (0, 0.5, 0.5)), ([-1, 0, 0], (1, 0.5, 0.5)), ([0, 1, 0], (2, 0.5, 0.5)),
    ([0, -1, 0], (3, 0.5, 0.5)), ([0, 0, 1], (4, 0.5, 0.5)), ([0, 0, -1], (5, 0.5, 0.5)),
    ([1, 1, 0], (0, 0.5, 0.0)),            # tie: x wins
    ([0, -1, -1], (3, 0.5, 1.0)),          # tie: y wins over z
    ([0.5, 0.5, 0.5], (0, 0.0, 0.0)),      # the corner
    ([0.2, 0.5, 1.0], (4, 0.6, 0.25)),
])
def test_cube_face_uv_cases(R, expected):
    face, s, t = E.cube_face_uv(R)
    assert (int(face), float(s), float(t)) == pytest.approx(expected)


def test_cube_face_uv_shapes_and_errors():
    face, s, t = E.cube_face_uv(np.ones((4, 5, 3)))
    assert face.shape == s.shape == t.shape == (4, 5) and face.dtype == np.int64
    with pytest.raises(ValueError, match="R must not contain zero vectors"):
        E.cube_face_uv([[1, 0, 0], [0, 0, 0]])
    with pytest.raises(ValueError, match=r"R must have shape"):
        E.cube_face_uv([1, 2])


def test_cube_face_direction_inverts_cube_face_uv():
    R = rng.normal(size=(500, 3))
    face, s, t = E.cube_face_uv(R)
    back = E.cube_face_direction(face, s, t)
    assert np.allclose(unit(back), unit(R))
    with pytest.raises(ValueError, match=r"face must be integers 0\.\.5"):
        E.cube_face_direction(6, 0.5, 0.5)


def _numbered(n):
    """Six n×n faces whose texel (f, j, i) holds (f, j, i)."""
    f, j, i = np.meshgrid(np.arange(6), np.arange(n), np.arange(n), indexing="ij")
    return np.stack([f, j, i], -1).astype(float)


@pytest.mark.parametrize("n", [1, 2, 5])
def test_sample_cube_nearest_picks_the_texel(n):
    faces = _numbered(n)
    R = rng.normal(size=(300, 3))
    got = E.sample_cube(faces, R)
    face, s, t = E.cube_face_uv(R)
    assert np.array_equal(got[:, 0], face)
    assert np.array_equal(got[:, 1], np.minimum(np.floor(t * n), n - 1))
    assert np.array_equal(got[:, 2], np.minimum(np.floor(s * n), n - 1))


def test_sample_cube_linear_at_texel_centres_and_between():
    faces = _numbered(4)
    R = E.cube_face_direction(4, (1 + 0.5) / 4, (2 + 0.5) / 4)
    assert np.allclose(E.sample_cube(faces, R, filter="linear"), [4, 2, 1])
    mid = E.cube_face_direction(4, 2 / 4, 2 / 4)            # between texels 1 and 2
    assert np.allclose(E.sample_cube(faces, mid, filter="linear"), [4, 1.5, 1.5])
    edge = E.cube_face_direction(4, 0.01, 0.01)             # clamped near the corner
    assert np.allclose(E.sample_cube(faces, edge, filter="linear"), [4, 0, 0])


def test_sample_cube_accepts_lists_and_gray_faces():
    gray = [np.full((2, 2), k, np.uint8) for k in range(6)]
    assert E.sample_cube(gray, [0, 0, -1]).tolist() == [5.0]


@pytest.mark.parametrize(("faces", "match"), [
    ([np.zeros((2, 2, 3))] * 5, "faces must hold 6 faces"),
    ([np.zeros((2, 2, 3))] * 5 + [np.zeros((3, 3, 3))], "six square faces of one size"),
    ([np.zeros((2, 3, 3))] * 6, r"\(n, n\) or \(n, n, C\)"),
    ([np.full((1, 1, 3), np.nan)] * 6, "finite"),
])
def test_bad_cube_maps(faces, match):
    with pytest.raises(ValueError, match=match):
        E.sample_cube(faces, [0, 0, 1])


def test_sample_cube_bad_filter():
    with pytest.raises(ValueError, match="filter must be one of"):
        E.sample_cube(_numbered(1), [0, 0, 1], filter="cubic")


def test_cross_roundtrip_and_layout():
    faces = _numbered(3)
    cross = E.cube_to_cross(faces, fill=-1)
    assert cross.shape == (9, 12, 3)
    assert np.array_equal(E.cross_to_cube(cross), faces)
    assert cross[4, 4, 0] == 4 and cross[1, 4, 0] == 2 and cross[7, 4, 0] == 3
    assert cross[4, 1, 0] == 1 and cross[4, 7, 0] == 0 and cross[4, 10, 0] == 5
    assert cross[0, 0, 0] == -1
    with pytest.raises(ValueError, match=r"cross must have shape \(3n, 4n"):
        E.cross_to_cube(np.zeros((4, 4, 3)))


def test_cross_is_seamless():
    """Across each internal edge of the cross the directions of the texels meet."""
    n = 8
    centres = (np.arange(n) + 0.5) / n
    t, s = np.meshgrid(centres, centres, indexing="ij")
    directions = unit(E.cube_face_direction(np.arange(6)[:, None, None], s, t))
    cross = E.cube_to_cross(directions)
    for row in (n - 1, 2 * n - 1):            # +y|+z and +z|-y
        assert np.all(np.sum(cross[row, n:2 * n] * cross[row + 1, n:2 * n], -1) > 0.95)
    for column in (n - 1, 2 * n - 1, 3 * n - 1):
        assert np.all(np.sum(cross[n:2 * n, column] * cross[n:2 * n, column + 1], -1) > 0.95)


# -- sphere and lat-long maps ------------------------------------------------------------
def test_sphere_map_uv_formula():
    R = unit(rng.normal(size=(100, 3)))
    s, t = E.sphere_map_uv(R)
    m = 2 * np.sqrt(R[:, 0] ** 2 + R[:, 1] ** 2 + (R[:, 2] + 1) ** 2)
    assert np.allclose(s, R[:, 0] / m + 0.5) and np.allclose(t, R[:, 1] / m + 0.5)
    assert np.all((s - 0.5) ** 2 + (t - 0.5) ** 2 <= 0.25 + 1e-12)
    assert [float(v) for v in E.sphere_map_uv([0, 0, -1])] == [1.0, 0.5]
    assert np.allclose(unit(E.sphere_map_direction(s, t)), R)
    assert np.all(np.isnan(E.sphere_map_direction(0.0, 0.0)))


def test_latlong_roundtrip_and_orientation():
    R = unit(rng.normal(size=(100, 3)))
    u, v = E.latlong_uv(R)
    assert np.allclose(E.latlong_direction(u, v), R)
    assert np.allclose(E.latlong_uv([0, 1, 0])[1], 0.0)
    assert np.allclose(E.latlong_uv([0, 0, -1]), (0.5, 0.5))


def test_cube_latlong_roundtrip():
    faces = E.latlong_to_cube(np.linspace(0, 1, 32)[:, None] * np.ones((32, 64)), 16)
    back = E.cube_to_latlong(faces, 32)
    assert back.shape == (32, 64, 1)
    assert np.abs(back[4:-4, :, 0] - np.linspace(0, 1, 32)[4:-4, None]).max() < 0.05


# -- meshes, matrices and the software reflection ----------------------------------------
def test_rotation_and_look_at():
    R = E.rotation_xyz([10, 20, 30])
    assert np.allclose(R @ R.T, np.eye(3)) and np.isclose(np.linalg.det(R), 1)
    V = E.look_at([1, 2, 3], [0, 0, 0])
    assert np.allclose(V @ [1, 2, 3, 1], [0, 0, 0, 1])
    with pytest.raises(ValueError, match="up must not be parallel"):
        E.look_at([0, 1, 0], [0, 0, 0], [0, 1, 0])
    with pytest.raises(ValueError, match="theta must be three angles"):
        E.rotation_xyz([1, 2])


def test_meshes():
    v, f, n = E.unit_cube()
    assert np.allclose(np.abs(v).max(), 0.5) and np.allclose(np.linalg.norm(n, axis=1), 1)
    # every triangle's normal agrees with the flat normal (outward winding)
    cross = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    assert np.all(np.sum(cross * n[f[:, 0]], axis=1) > 0)
    v, f, n = E.tetrahedron_sphere(3)
    assert f.shape == (256, 3) and np.allclose(v, n)
    with pytest.raises(ValueError, match="subdivisions must be an integer"):
        E.tetrahedron_sphere(9)


SIX = np.array([(255, 0, 0), (0, 255, 0), (0, 0, 255), (0, 255, 255), (255, 255, 0),
                (255, 0, 255)], np.uint8).reshape(6, 1, 1, 3)


def test_software_reflection_frame0_is_a_yellow_square():
    image = E.software_reflection(*E.unit_cube(), SIX)
    yellow = np.all(image == (255, 255, 0), axis=-1)
    rows, cols = np.nonzero(yellow)
    assert yellow.sum() == 128 * 128
    assert (rows.min(), rows.max(), cols.min(), cols.max()) == (192, 319, 192, 319)
    assert np.all(image[~yellow] == 255)


def test_software_reflection_errata_at_30_degrees():
    """The lecture's erratum: at θx = 30° the centre of the front face reflects −Y (cyan);
    the lecture's untransposed normal matrix makes it +Z (yellow)."""
    model = E.rotation_xyz([30, 0, 0])
    centre = model @ [0, 0, 0.5]
    row = round(256 - centre[1] * 128 - 0.5)
    right = E.software_reflection(*E.unit_cube(), SIX, model=model)
    coded = E.software_reflection(*E.unit_cube(), SIX, model=model, normal_matrix=model.T)
    assert right[row, 256].tolist() == [0, 255, 255]
    assert coded[row, 256].tolist() == [255, 255, 0]


def test_software_reflection_sphere_centre_shows_the_face_behind_the_camera():
    v, f, n = E.tetrahedron_sphere(3)
    image = E.software_reflection(v, f, n, SIX, eye=(0, 0, 3), ortho=None, view_angle=40,
                                  size=(64, 64), background="skybox")
    assert image[32, 32].tolist() == [255, 255, 0]      # +z, behind the camera
    assert image[1, 1].tolist() == [255, 0, 255]        # the sky straight ahead: -z


def test_software_reflection_student_functions_plug_in():
    calls = []

    def my_reflect(I, N):
        calls.append(I.shape)
        return E.reflect(I, N)

    image = E.software_reflection(*E.unit_cube(), SIX, size=(32, 32), reflect=my_reflect,
                                  sample=lambda faces, R: E.sample_cube(faces, R))
    assert calls and image[16, 16].tolist() == [255, 255, 0]


@pytest.mark.parametrize(("kwargs", "match"), [
    (dict(space="object"), "space must be one of"),
    (dict(ortho=0.0), "ortho must be > 0"),
    (dict(model=np.eye(2)), "model must be 3×3 or 4×4"),
    (dict(background="sky"), "background must be one of"),
])
def test_software_reflection_bad_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        E.software_reflection(*E.unit_cube(), SIX, size=(8, 8), **kwargs)


def test_software_reflection_bad_mesh():
    v, f, n = E.unit_cube()
    with pytest.raises(ValueError, match="triangles must index vertices"):
        E.software_reflection(v, f + 100, n, SIX, size=(8, 8))
    with pytest.raises(ValueError, match="normals must contain unit vectors"):
        E.software_reflection(v, f, 2 * n, SIX, size=(8, 8))
