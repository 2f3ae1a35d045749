"""labkit.fractals.progressive: an escape run in steps gives the whole computation's numbers."""

from __future__ import annotations

import numpy as np
import pytest

from labkit import fractals
from labkit.render.fractals.scenes import DEEP_CENTER


@pytest.mark.parametrize("center, size, max_iter, step", [
    ((-0.5, 0.0), 3.0, 100, 7), (DEEP_CENTER, 3e-6, 300, 19), ((-2.0, -1.0), 8.0, 50, 1),
    ((-0.5, 0.0), 1.0, 33, 100)])
def test_an_escape_run_in_steps_gives_escape_exactly(center, size, max_iter, step) -> None:
    whole = fractals.escape(160, 120, center=center, size=size, max_iter=max_iter)
    run = fractals.EscapeRun(160, 120, center=center, size=size, max_iter=max_iter)
    while not run.done:
        run.advance(step)
    assert np.array_equal(run.result().counts, whole.counts)
    assert np.array_equal(run.result().magnitude2, whole.magnitude2)


def test_an_unfinished_escape_run_counts_live_points_as_inside() -> None:
    run = fractals.EscapeRun(40, 30, center=(-0.5, 0.0), size=3.0, max_iter=100)
    run.advance(5)
    counts = run.result().counts
    assert not run.done and run.iterations == 5
    assert set(np.unique(counts)) <= set(range(5)) | {100}
    assert (counts == 100).sum() > (fractals.escape(40, 30, max_iter=100).counts == 100).sum()
