"""labkit.envmap.core: reflection, refraction, Fresnel, cube-face look-ups and sampling;
importing labkit.envmap stays numpy-only."""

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
