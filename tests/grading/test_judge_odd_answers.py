"""The judge on odd answers: each is judged or failed case by case, never the submission."""

from __future__ import annotations

import numpy as np
import pytest

from labkit.grading import all_exercises
from labkit.grading.judge import compare_with_expected, expected_answer

ODD = [10**40, -10**400, (10**40, 0.5, 0.5), [10**40, 1], np.array([10**40, 1], dtype=object),
       np.array([1, "a"], dtype=object), float("nan"), (float("nan"),) * 3, [[1, 2], [3]],
       {"a": 1}, np.zeros((0,)), np.full((3, 3), np.inf), True, "x", None, [None, 1.0],
       (1, (2, (3, (4, (5, (6,)))))), np.array([1 + 2j]), [1e308, -1e308],
       np.array([2**63], dtype=np.uint64), ((),), [[]], np.ones((2,) * 10), 2**63]


@pytest.mark.parametrize("exercise_id", sorted(all_exercises()))
def test_the_judge_fails_odd_answers_case_by_case(exercise_id: str) -> None:
    exercise = all_exercises()[exercise_id]
    for index, case in enumerate(exercise.cases):
        expected = expected_answer(exercise, case)
        for value in ODD:
            outcome = compare_with_expected(exercise, case, index, got=value, expected=expected)
            assert outcome.status in ("passed", "failed"), (index, value)
