"""The envmap exercises: solutions written from the formulas pass, typical mistakes fail."""

from __future__ import annotations

import numpy as np
import pytest

import labkit
from labkit import envmap
from labkit.grading.exercises.envmap import EXERCISES

IDS = ["envmap.reflect", "envmap.cube_face_uv", "envmap.sample_cube", "envmap.normal_matrix",
       "envmap.refract", "envmap.sphere_map_uv"]


def test_the_six_exercises_and_the_shader_exist():
    assert [ex.id for ex in EXERCISES] == [*IDS, "envmap.mirror_glsl"]


# Solutions written independently of labkit.envmap, one vector at a time, from the
# formulas: GLSL's reflect and refract, and the GL specification's cube-map table.
def _each(function, *arrays):
    arrays = [np.asarray(a, float) for a in arrays]
    shape = np.broadcast_shapes(*(a.shape[:-1] for a in arrays))
    flat = [np.broadcast_to(a, (*shape, a.shape[-1])).reshape(-1, a.shape[-1]) for a in arrays]
    return [function(*row) for row in zip(*flat, strict=True)], shape


def _by_hand_reflect(I, N):
    rows, shape = _each(lambda i, n: i - 2.0 * float(i @ n) * n, I, N)
    return np.array(rows).reshape(*shape, 3)


# face: (sc, tc, ma) as functions of (rx, ry, rz), GL 4.6 table 8.19
_GL_TABLE = {0: lambda x, y, z: (-z, -y, x), 1: lambda x, y, z: (z, -y, x),
             2: lambda x, y, z: (x, z, y), 3: lambda x, y, z: (x, -z, y),
             4: lambda x, y, z: (x, -y, z), 5: lambda x, y, z: (-x, -y, z)}


def _face_st(r):
    if not np.any(r):
        raise ValueError("a zero vector has no face")
    axis = int(np.argmax(np.abs(r)))                  # ties go to x, then y
    face = 2 * axis + int(r[axis] < 0)
    sc, tc, ma = _GL_TABLE[face](*r)
    return face, (sc / abs(ma) + 1) / 2, (tc / abs(ma) + 1) / 2


def _by_hand_face_uv(R):
    rows, shape = _each(_face_st, R)
    face, s, t = (np.array(column).reshape(shape) for column in zip(*rows, strict=True))
    return face.astype(int), s, t


def _by_hand_sample(faces, R):
    cube = np.asarray(faces, float)
    n = cube.shape[1]

    def texel(r):
        face, s, t = _face_st(r)
        return cube[face, min(int(t * n), n - 1), min(int(s * n), n - 1)]

    rows, shape = _each(texel, R)
    return np.array(rows).reshape(*shape, cube.shape[-1])


def _by_hand_refract(I, N, eta):
    def one(i, n, e):
        c = float(n @ i)
        k = 1.0 - e[0] ** 2 * (1.0 - c ** 2)
        return np.zeros(3) if k < 0 else e[0] * i - (e[0] * c + np.sqrt(k)) * n

    rows, shape = _each(one, I, N, np.asarray(eta, float)[..., None])
    return np.array(rows).reshape(*shape, 3)


def _by_hand_normal_matrix(M):
    # n must stay perpendicular to every tangent t → Mt: nᵀ t = 0 ⇒ (A n)ᵀ (M t) = 0 for
    # A = (M⁻¹)ᵀ; solve M₃ₓ₃ᵀ A = I column by column
    linear = np.asarray(M, float)[:3, :3]
    if np.linalg.matrix_rank(linear) < 3:
        raise ValueError("a singular matrix has no normal matrix")
    return np.linalg.solve(linear.T, np.eye(3))


def _by_hand_sphere_map_uv(R):
    def one(r):
        if not np.any(r):
            raise ValueError("a zero vector has no direction")
        r = r / np.sqrt(r @ r)
        m = 2.0 * np.sqrt(r[0] ** 2 + r[1] ** 2 + (r[2] + 1.0) ** 2)
        if m == 0.0:                                  # straight away from the eye
            return 1.0, 0.5
        return r[0] / m + 0.5, r[1] / m + 0.5

    rows, shape = _each(one, R)
    s, t = (np.array(column).reshape(shape) for column in zip(*rows, strict=True))
    return s, t


_BY_HAND = {"envmap.reflect": _by_hand_reflect, "envmap.cube_face_uv": _by_hand_face_uv,
            "envmap.sample_cube": _by_hand_sample, "envmap.refract": _by_hand_refract,
            "envmap.normal_matrix": _by_hand_normal_matrix,
            "envmap.sphere_map_uv": _by_hand_sphere_map_uv}


@pytest.mark.parametrize("exercise", [ex for ex in EXERCISES if ex.id in IDS],
                         ids=lambda ex: ex.id)
def test_solutions_written_from_the_formulas_pass(exercise):
    # The expected answers come from the reference: this fails if it is wrong.
    report = labkit.check(exercise.id, _BY_HAND[exercise.id])
    assert report.status == "passed" and report.points == exercise.points


def test_the_references_give_the_answers_worked_by_hand():
    np.testing.assert_allclose(envmap.reflect([0.3, 0.2, -0.5], [0, 0, 1]), [0.3, 0.2, 0.5])
    face, s, t = envmap.cube_face_uv([0.2, 0.5, 1.0])        # +z: s = (0.2 + 1)/2
    assert (int(face), float(s), float(t)) == (4, 0.6, 0.25)
    six = [[[[255, 0, 0]]], [[[0, 255, 0]]], [[[0, 0, 255]]], [[[0, 255, 255]]],
           [[[255, 255, 0]]], [[[255, 0, 255]]]]
    np.testing.assert_array_equal(envmap.sample_cube(six, [0.0, -1.0, 0.2]), [0, 255, 255])
    # Snell: sin 37° = 0.6 into glass (η = 1/1.5) bends to sin θt = 0.4
    bent = envmap.refract([0.6, 0.0, -0.8], [0.0, 0.0, 1.0], 1 / 1.5)
    np.testing.assert_allclose(bent, [0.4, 0.0, -np.sqrt(1 - 0.16)], atol=1e-12)
    np.testing.assert_array_equal(envmap.refract([0.8, 0.0, -0.6], [0, 0, 1], 1.5), 0.0)


def _plus_for_minus_reflect(I, N):  # R = 2(N·V)N + V with V = I
    I, N = np.asarray(I, float), np.asarray(N, float)
    return 2 * np.sum(N * I, -1, keepdims=True) * N + I


def _swapped_uv(R):
    face, s, t = envmap.cube_face_uv(R)
    return face, t, s


def _unclamped(faces, R):
    cube = np.asarray(faces, float)
    face, s, t = envmap.cube_face_uv(R)
    n = cube.shape[1]
    i = np.floor(s * n).astype(int)
    j = np.floor(t * n).astype(int)
    return cube[face, j % n, i % n]        # wraps around instead of clamping


def _rows_as_s(faces, R):
    cube = np.asarray(faces, float)
    face, s, t = envmap.cube_face_uv(R)
    n = cube.shape[1]
    return cube[face, np.minimum((s * n).astype(int), n - 1), np.minimum((t * n).astype(int),
                                                                         n - 1)]


def _no_tir(I, N, eta):
    I, N = np.asarray(I, float), np.asarray(N, float)
    c = np.sum(N * I, -1, keepdims=True)
    k = 1 - eta ** 2 * (1 - c ** 2)
    return eta * I - (eta * c + np.sqrt(np.abs(k))) * N


def _normal_matrix(M):             # a student's correct answer, written independently
    M = np.asarray(M, float)[:3, :3]
    if abs(np.linalg.det(M)) < 1e-12:
        raise ValueError("M is singular")
    return np.linalg.inv(M).T


def _sphere_map_uv(R):
    R = np.asarray(R, float)
    if np.any(np.all(R == 0, axis=-1)):
        raise ValueError("R must not be zero")
    R = R / np.linalg.norm(R, axis=-1, keepdims=True)
    m = 2 * np.sqrt(R[..., 0] ** 2 + R[..., 1] ** 2 + (R[..., 2] + 1) ** 2)
    return R[..., 0] / m + 0.5, R[..., 1] / m + 0.5


@pytest.mark.parametrize(("exercise_id", "right"), [
    ("envmap.normal_matrix", _normal_matrix),
    ("envmap.sphere_map_uv", _sphere_map_uv),
])
def test_an_independent_solution_passes(exercise_id, right):
    report = labkit.check(exercise_id, right)
    assert report.status == "passed"
    assert report.points == labkit.grading.get_exercise(exercise_id).points


def _inverse_only(M):              # reflectionMap.js: the inverse, untransposed
    return np.linalg.inv(np.asarray(M, float)[:3, :3])


def _model_matrix(M):              # normals through M like positions
    return np.asarray(M, float)[:3, :3]


def _transpose_only(M):
    return np.asarray(M, float)[:3, :3].T


def _sphere_no_factor_two(R):
    R = np.asarray(R, float)
    R = R / np.linalg.norm(R, axis=-1, keepdims=True)
    m = np.sqrt(R[..., 0] ** 2 + R[..., 1] ** 2 + (R[..., 2] + 1) ** 2)
    return R[..., 0] / m + 0.5, R[..., 1] / m + 0.5


def _sphere_unnormalised(R):
    R = np.asarray(R, float)
    m = 2 * np.sqrt(R[..., 0] ** 2 + R[..., 1] ** 2 + (R[..., 2] + 1) ** 2)
    return R[..., 0] / m + 0.5, R[..., 1] / m + 0.5


def _sphere_no_half(R):
    R = np.asarray(R, float)
    R = R / np.linalg.norm(R, axis=-1, keepdims=True)
    m = 2 * np.sqrt(R[..., 0] ** 2 + R[..., 1] ** 2 + (R[..., 2] + 1) ** 2)
    return R[..., 0] / m, R[..., 1] / m


@pytest.mark.parametrize(("exercise_id", "wrong"), [
    ("envmap.normal_matrix", _inverse_only),
    ("envmap.normal_matrix", _model_matrix),
    ("envmap.normal_matrix", _transpose_only),
    ("envmap.sphere_map_uv", _sphere_no_factor_two),
    ("envmap.sphere_map_uv", _sphere_unnormalised),
    ("envmap.sphere_map_uv", _sphere_no_half),
    ("envmap.reflect", _plus_for_minus_reflect),
    ("envmap.cube_face_uv", _swapped_uv),
    ("envmap.sample_cube", _unclamped),
    ("envmap.sample_cube", _rows_as_s),
    ("envmap.refract", _no_tir),
])
def test_typical_mistakes_fail(exercise_id, wrong):
    assert labkit.check(exercise_id, wrong).status in ("failed", "partial", "error")
    assert labkit.check(exercise_id, wrong).points < 0.9 * labkit.grading.get_exercise(
        exercise_id).points


def test_a_stub_is_not_attempted():
    def reflect(I, N):
        raise NotImplementedError

    assert labkit.check("envmap.reflect", reflect).status == "not attempted"
