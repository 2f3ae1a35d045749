"""The exercises that make the student do the lecture's step: an independent solution
passes, typical mistakes lose points (lectures 2 and 5)."""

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
    report = labkit.check("bumpmap.light_to_tangent_space", _to_tangent)
    assert report.status == "passed"
    assert report.points == get_exercise("bumpmap.light_to_tangent_space").points == 2.0


@pytest.mark.parametrize("wrong", [
    lambda p_u, p_v, L: _to_tangent(p_u, p_v, L, b_from_p_v=True),
    lambda p_u, p_v, L: _to_tangent(p_u, p_v, L, normalise=False),
    lambda p_u, p_v, L: _to_tangent(p_u, p_v, L, n_sign=-1.0),
    _transposed,
], ids=["B = unit(p_v)", "no normalising", "N = p_v × p_u", "frame transposed"])
def test_tangent_space_mistakes_lose_points(wrong) -> None:
    report = labkit.check("bumpmap.light_to_tangent_space", wrong)
    assert report.points < 0.9 * get_exercise("bumpmap.light_to_tangent_space").points


def _digits(x, *, base=256.0, rnd=np.floor, check=True):
    x = np.asarray(x, float)
    if check and np.any((x < 0) | (x >= 1)):
        raise ValueError("x must lie in [0, 1)")
    return np.stack([rnd(x * base ** (k + 1)) % 256 for k in range(4)], -1).astype(np.uint8)


def test_an_independent_float_packing_passes_and_round_trips() -> None:
    report = labkit.check("imaging.float_to_rgba8", _digits)
    assert report.status == "passed" and report.points == 2.0
    values = np.float32(np.linspace(2 ** -8, 1 - 2 ** -24, 1001)).astype(np.float64)
    assert np.array_equal(labkit.imaging.rgba8_to_float(_digits(values)), values)


@pytest.mark.parametrize("wrong", [
    lambda x: _digits(x, rnd=np.round),
    lambda x: _digits(x, base=255.0),
    lambda x: _digits(x)[..., ::-1],
    lambda x: _digits(x, check=False),
], ids=["rounding", "powers of 255", "least significant first", "no range check"])
def test_float_packing_mistakes_lose_points(wrong) -> None:
    assert labkit.check("imaging.float_to_rgba8", wrong).points < 0.9 * 2.0


def test_float_packing_rejects_what_it_cannot_hold() -> None:
    with pytest.raises(ValueError, match=r"x must lie in \[0, 1\)"):
        labkit.imaging.float_to_rgba8([0.5, 1.0])
    with pytest.raises(ValueError, match="rgba must hold bytes"):
        labkit.imaging.rgba8_to_float([[0, 0, 0, 256]])
    with pytest.raises(ValueError, match=r"\(\.\.\., 4\)"):
        labkit.imaging.rgba8_to_float([1, 2, 3])


def _over(src, dst, *, divide=True):
    s, d = np.asarray(src, float), np.asarray(dst, float)
    if np.any((s < 0) | (s > 1)) or np.any((d < 0) | (d > 1)):
        raise ValueError("src and dst must lie in [0, 1]")
    alpha = s[..., 3:] + d[..., 3:] * (1 - s[..., 3:])
    rgb = s[..., :3] * s[..., 3:] + d[..., :3] * d[..., 3:] * (1 - s[..., 3:])
    if divide:
        rgb = np.where(alpha > 0, rgb / np.where(alpha > 0, alpha, 1), 0)
    return np.concatenate([rgb, alpha], -1)


def _slide_over_everywhere(src, dst):  # α₁R₁ + (1 − α₁)R₀ on all four components
    s, d = np.asarray(src, float), np.asarray(dst, float)
    if np.any((s < 0) | (s > 1)) or np.any((d < 0) | (d > 1)):
        raise ValueError("src and dst must lie in [0, 1]")
    return s[..., 3:] * s + (1 - s[..., 3:]) * d


def test_an_independent_straight_over_passes() -> None:
    report = labkit.check("blending.over", _over)
    assert report.status == "passed" and report.points == 2.0
    # its alpha is the coverage union of the antialiasing section
    assert _over([0, 0, 0, 0.3], [0, 0, 0, 0.6])[3] == pytest.approx(
        float(labkit.blending.coverage_union(0.3, 0.6)))


@pytest.mark.parametrize("wrong", [
    lambda s, d: _over(s, d, divide=False),
    _slide_over_everywhere,
    lambda s, d: labkit.blending.over_premultiplied(s, d),
], ids=["not divided by α", "the opaque-dst formula", "the premultiplied formula"])
def test_straight_over_mistakes_lose_points(wrong) -> None:
    assert labkit.check("blending.over", wrong).points < 0.9 * 2.0


def test_points_per_lecture_stay_comparable() -> None:
    from labkit.grading import all_exercises

    totals: dict[str, float] = {}
    for exercise in all_exercises().values():
        totals[exercise.module] = totals.get(exercise.module, 0.0) + exercise.points
    lectures = {m: t for m, t in totals.items() if m != "basics"}
    # the numpy exercises (11, 8, 9, 9, 7) plus one shader exercise each (2, 2, 2, 2, 3)
    assert lectures == {"envmap": 13.0, "bumpmap": 10.0, "blending": 11.0, "imaging": 11.0,
                        "fractals": 10.0}
