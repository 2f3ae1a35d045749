"""Declaring an exercise (labkit/grading/exercise.py)."""

from __future__ import annotations

import numpy as np
import pytest

from labkit.grading import Case, Exercise


def right(N, L):
    return np.maximum(np.sum(np.asarray(N, float) * np.asarray(L, float), axis=-1), 0.0)


@pytest.mark.parametrize("bad_id", ["reflect", "envmap.", ".reflect", "env map.reflect"])
def test_exercise_ids_must_be_module_dot_function(bad_id: str) -> None:
    with pytest.raises(ValueError, match=r"<module>\.<function>"):
        Exercise(bad_id, reference=right, cases=(Case(),))
