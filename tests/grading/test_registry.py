"""The exercises the registry finds (labkit/grading/registry.py)."""

from __future__ import annotations


def test_points_per_lecture_stay_comparable() -> None:
    from labkit.grading import all_exercises

    totals: dict[str, float] = {}
    for exercise in all_exercises().values():
        totals[exercise.module] = totals.get(exercise.module, 0.0) + exercise.points
    lectures = {m: t for m, t in totals.items() if m != "basics"}
    # the numpy exercises (11, 8, 9, 9, 7) plus one shader exercise each (2, 2, 2, 2, 3)
    assert lectures == {"envmap": 13.0, "bumpmap": 10.0, "blending": 11.0, "imaging": 11.0,
                        "fractals": 10.0}
