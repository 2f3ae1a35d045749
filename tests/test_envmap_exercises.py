"""The envmap exercises: the references pass, typical mistakes fail."""

from __future__ import annotations

import numpy as np
import pytest

import labkit
from labkit import envmap
from labkit.grading._guard import reference_copy
from labkit.grading.exercises.envmap import EXERCISES

IDS = ["envmap.reflect", "envmap.cube_face_uv", "envmap.sample_cube", "envmap.refract"]


def test_the_four_exercises_exist():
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


@pytest.mark.parametrize(("exercise_id", "wrong"), [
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
