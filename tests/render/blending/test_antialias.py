"""labkit.render.blending.antialias: VTK's antialiasing methods beside the exact coverage."""

from __future__ import annotations

import numpy as np
import pytest

pytestmark = pytest.mark.render


def test_antialiasing_methods() -> None:
    from labkit.render.blending import AntialiasScene

    errors, levels = {}, {}
    for method in ("none", "supersampling", "MSAA", "FXAA"):
        with AntialiasScene(method) as scene:
            image = scene.render()
            coverage = scene.coverage()
        errors[method] = float(np.abs(image.astype(int) - coverage).mean())
        levels[method] = len(np.unique(image[..., 0]))
    assert levels["none"] == 2
    assert all(levels[m] > 4 for m in ("supersampling", "MSAA", "FXAA"))
    assert errors["MSAA"] < errors["none"] and errors["FXAA"] < errors["none"]
    with pytest.raises(ValueError, match="method must be one of 'none'"):
        AntialiasScene("TAA")


def test_antialias_comparison_moves_every_method_with_the_sliders() -> None:
    from labkit.render.blending import AntialiasComparison, AntialiasScene

    with AntialiasComparison() as view:
        first = view.render(angle=10.0, width=1.0)
        assert first.shape[:2] == view.size[::-1]
        turned = view.render(angle=40.0)
        assert np.abs(first.astype(int) - turned).max() > 100
        with AntialiasScene("none") as alone:
            single = alone.render(angle=40.0, width=1.0)
            exact = alone.coverage()
        np.testing.assert_array_equal(view.cpu_render(), exact)
        # the first panel (under its caption) is the one-sample frame itself
        top = turned.shape[0] // 2 - single.shape[0] - 3
        panel = turned[top:top + single.shape[0], :single.shape[1]]
        assert (np.abs(panel.astype(int) - single) <= 1).mean() > 0.999
        assert view.orbit(-20, 0) == {"angle": 50.0}


def test_antialias_comparison_draws_every_method_as_its_own_window_does() -> None:
    """One window draws all four methods in turn (its antialiasing switched between
    frames); each panel must be the picture of that method's own window, and the frame
    the gallery's layout of those pictures, for any angle and width and in any order."""
    from labkit.render.blending import AA_METHODS, AntialiasComparison, AntialiasScene
    from labkit.render.gallery import labelled_row, stack_rows

    settings = [dict(angle=14.0, width=1.0), dict(angle=52.5, width=0.25),
                dict(angle=3.0, width=3.75)]
    alone: dict[str, list[np.ndarray]] = {m: [] for m in [*AA_METHODS, "exact coverage"]}
    for method in AA_METHODS:
        with AntialiasScene(method) as scene:
            for changes in settings:
                alone[method].append(scene.render(**changes))
                if method == "none":
                    alone["exact coverage"].append(scene.coverage())
    with AntialiasComparison(zoom=4) as view:
        for k in (2, 0, 1):
            frame = view.render(**settings[k])
            panels = [images[k] for images in alone.values()]
            a, b = view._window.line_ends()
            x0, y0 = (int(np.clip(round(c) - 16, 0, 128)) for c in (a + b) / 2)
            crops = [np.kron(p[y0:y0 + 32, x0:x0 + 32], np.ones((4, 4, 1), np.uint8))
                     for p in panels]
            expected = stack_rows([labelled_row(panels, list(alone)),
                                   labelled_row(crops, [f"{m}, 4×" for m in alone])])
            np.testing.assert_array_equal(frame, expected)
    with pytest.raises(ValueError, match="zoom must be"):
        AntialiasComparison(zoom=6)
