"""labkit.grading.exercises.fractals: each exercise passes its reference, fails wrong answers."""

from __future__ import annotations

import numpy as np
import pytest

import labkit
from labkit import fractals
from labkit.grading._guard import reference_copy
from labkit.grading.registry import get_exercise

EXERCISE_IDS = ["fractals.escape_count", "fractals.mandelbrot_numpy",
                "fractals.chaos_game_path"]


@pytest.mark.parametrize("exercise_id", EXERCISE_IDS)
def test_reference_passes_its_own_exercise(exercise_id):
    exercise = get_exercise(exercise_id)
    report = labkit.check(exercise_id, reference_copy(exercise_id))  # not refused
    assert report.status == "passed", report
    assert report.points == exercise.points


@pytest.mark.parametrize("exercise_id", EXERCISE_IDS)
def test_stub_is_not_attempted(exercise_id):
    def stub(*args, **kwargs):
        raise NotImplementedError

    assert labkit.check(exercise_id, stub).status == "not attempted"


def _wrong_escape_count(cx, cy, max_iter=100):
    zx = zy = 0.0
    for k in range(max_iter):
        zx, zy = zx * zx - zy * zy + cx, 2 * zx * zy + cy
        if zx * zx + zy * zy > 16:  # |z| > 4 where |z|² > 4 is meant
            return k
    return max_iter


def _wrong_mandelbrot(width, height, center=(-0.5, 0.0), size=3.0, max_iter=100):
    return fractals.mandelbrot(width, height, center=center, size=size, max_iter=max_iter)[::-1]


def _escape_j_squared_plus_one(cx, cy, max_iter=100):   # (x + jy)² taken as x² + y² + j2xy
    zx = zy = 0.0
    for k in range(max_iter):
        zx, zy = zx * zx + zy * zy + cx, 2 * zx * zy + cy
        if zx * zx + zy * zy > 4:
            return k
    return max_iter


def _escape_updated_in_place(cx, cy, max_iter=100):      # y computed from the new x
    zx = zy = 0.0
    for k in range(max_iter):
        zx = zx * zx - zy * zy + cx
        zy = 2 * zx * zy + cy
        if zx * zx + zy * zy > 4:
            return k
    return max_iter


def _path_every_move_from_start(start, vertices, choices):
    return 0.5 * (np.asarray(start, float) + np.asarray(vertices, float)[np.asarray(choices)])


def _path_with_start_first(start, vertices, choices):
    p, rows = np.asarray(start, float), []
    for corner in np.asarray(choices):
        rows.append(p)
        p = 0.5 * (p + np.asarray(vertices, float)[corner])
    return np.array(rows)


@pytest.mark.parametrize(("exercise_id", "wrong"), [
    ("fractals.escape_count", _wrong_escape_count),
    ("fractals.escape_count", _escape_j_squared_plus_one),
    ("fractals.escape_count", _escape_updated_in_place),
    ("fractals.mandelbrot_numpy", _wrong_mandelbrot),
    ("fractals.chaos_game_path", _path_every_move_from_start),
    ("fractals.chaos_game_path", _path_with_start_first),
])
def test_wrong_answers_fail(exercise_id, wrong):
    report = labkit.check(exercise_id, wrong)
    assert report.status != "passed"
    assert report.points < get_exercise(exercise_id).points
