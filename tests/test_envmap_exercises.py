"""The envmap exercises: the references pass, typical mistakes fail."""

from __future__ import annotations

import numpy as np
import pytest

import labkit
from labkit import envmap
from labkit.grading._guard import reference_copy
from labkit.grading.exercises.envmap import EXERCISES

IDS = ["envmap.reflect", "envmap.cube_face_uv", "envmap.sample_cube", "envmap.normal_matrix",
       "envmap.refract", "envmap.sphere_map_uv"]


def test_the_six_exercises_exist():
    assert [ex.id for ex in EXERCISES] == IDS


@pytest.mark.parametrize("exercise", EXERCISES, ids=lambda ex: ex.id)
def test_reference_passes(exercise):
    report = labkit.check(exercise.id, reference_copy(exercise.id))  # not refused
    assert report.status == "passed" and report.points == exercise.points


def _slide_reflect(I, N):          # R = 2(N·V)N V with the minus lost, V = I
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
    ("envmap.reflect", _slide_reflect),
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
