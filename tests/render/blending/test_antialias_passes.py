"""labkit.render.blending.antialias in passes: sampled coverage first, exact last."""

from __future__ import annotations

import numpy as np
import pytest


def test_sampled_line_coverage_is_within_a_quarter_of_the_exact_one() -> None:
    from labkit.blending import line_coverage
    from labkit.render.blending.antialias import AntialiasScene, sampled_coverage

    scene = AntialiasScene()
    for angle, width in ((14.0, 1.0), (37.5, 0.25), (60.0, 4.0)):
        scene.set(angle=angle, width=width)
        exact = line_coverage(*scene.line_ends(), (160, 160), width=width)
        sampled = sampled_coverage(scene._line_polygon(), (160, 160), 4)
        assert np.abs(sampled - exact).max() <= 1 / 4 + 1e-9
        assert np.abs(sampled.sum() - exact.sum()) < 0.02 * exact.sum()


@pytest.mark.render
def test_the_antialias_comparison_estimates_first_then_shows_the_exact_coverage(run_passes) -> None:
    from labkit.render.blending import AntialiasComparison

    with AntialiasComparison() as scene:
        frames, _ = run_passes(scene, angle=33.0, width=2.0)  # nothing drawn before
        assert len(frames) == 2 and np.array_equal(frames[-1], scene.render())
        assert np.abs(frames[0].astype(int) - frames[1]).max() <= 64  # 255 / 4
        assert np.abs(frames[0].astype(int) - frames[1]).mean() < 0.5
        frames, _ = run_passes(scene, angle=20.0)  # one method's new frame at a time
        assert len(frames) == 5 and np.array_equal(frames[-1], scene.render())
        changed = [np.abs(a.astype(int) - frames[-1]).sum() for a in frames]
        assert changed[0] > changed[1] > changed[2] > changed[3] > changed[4] == 0
