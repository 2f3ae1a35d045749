"""The tangent-space exercise (labkit/grading/exercises/bumpmap.py): an independent
solution passes, typical mistakes lose points."""

from __future__ import annotations

import numpy as np
import pytest

import labkit
from labkit.grading import get_exercise


def _frame(p_u, p_v, *, b_from_p_v=False, normalise=True, n_sign=1.0):
    p_u, p_v = np.asarray(p_u, float), np.asarray(p_v, float)
    n = n_sign * np.cross(p_u, p_v)
    length = np.linalg.norm(n, axis=-1, keepdims=True)
    if np.any(length < 1e-12):
        raise ValueError("p_u and p_v must not be parallel")
    T = p_u / np.linalg.norm(p_u, axis=-1, keepdims=True) if normalise else p_u
    N = n / length if normalise else n
    B = p_v / np.linalg.norm(p_v, axis=-1, keepdims=True) if b_from_p_v else np.cross(N, T)
    return T, B, N


def _to_tangent(p_u, p_v, L, **mistake):
    T, B, N = _frame(p_u, p_v, **mistake)
    L = np.asarray(L, float)
    return np.stack([np.sum(T * L, -1), np.sum(B * L, -1), np.sum(N * L, -1)], -1)


def _transposed(p_u, p_v, L):       # the frame's columns instead of its rows
    T, B, N = _frame(p_u, p_v)
    frame = np.stack([T, B, N], axis=-2)
    return np.einsum("...ji,...j->...i", frame, np.asarray(L, float))


def test_an_independent_tangent_space_solution_passes() -> None:
    feedback = labkit.check("bumpmap.light_to_tangent_space", _to_tangent)
    assert feedback.status == "passed"
    assert feedback.points == get_exercise("bumpmap.light_to_tangent_space").points == 2.0


@pytest.mark.parametrize("wrong", [
    lambda p_u, p_v, L: _to_tangent(p_u, p_v, L, b_from_p_v=True),
    lambda p_u, p_v, L: _to_tangent(p_u, p_v, L, normalise=False),
    lambda p_u, p_v, L: _to_tangent(p_u, p_v, L, n_sign=-1.0),
    _transposed,
], ids=["B = unit(p_v)", "no normalising", "N = p_v × p_u", "frame transposed"])
def test_tangent_space_mistakes_lose_points(wrong) -> None:
    feedback = labkit.check("bumpmap.light_to_tangent_space", wrong)
    assert feedback.points < 0.9 * get_exercise("bumpmap.light_to_tangent_space").points


