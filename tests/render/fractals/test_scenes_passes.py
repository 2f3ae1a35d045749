"""labkit.render.fractals.scenes in passes: coarse first, the exact frame last."""

from __future__ import annotations

import numpy as np
import pytest

from labkit.render.fractals import MandelbrotScene, PrecisionScene
from labkit.render.fractals.scenes import DEEP_CENTER


@pytest.mark.render
@pytest.mark.parametrize("params", [dict(size=1e-5, max_iter=300),
                                    dict(size=3e-6, max_iter=500, colouring="grey")])
def test_precision_passes_end_on_the_exact_frame(run_passes, params) -> None:
    with PrecisionScene() as scene:
        frames, _ = run_passes(scene, **params)
        exact = scene.render()
    assert len(frames) >= 3, "a coarse frame, refinements and the final one"
    assert frames[0].shape == exact.shape
    assert np.array_equal(frames[-1], exact)
    # the coarse shader half already shows the view, at an eighth of the resolution
    coarse = frames[0][:, :256].astype(int)
    assert coarse.std() > 20 and np.abs(coarse.mean() - exact[:, :256].mean()) < 20


@pytest.mark.render
@pytest.mark.parametrize("as_coded", [False, True])
def test_the_numpy_mandelbrot_comes_coarse_first_and_ends_exact(run_passes, as_coded) -> None:

    with MandelbrotScene(size=(96, 64), method="numpy", as_coded=as_coded) as scene:
        frames, steps = run_passes(scene, cx=-0.6, size=2.5, max_iter=300)
        assert frames[0].shape == (8, 12, 3), "every 8th point first"
        assert np.array_equal(frames[-1], scene.render())
        assert len(steps) > 2


@pytest.mark.render
def test_the_precision_zooms_first_view_kept_on_disk_is_the_computed_one(tmp_path,
                                                                         monkeypatch) -> None:
    from labkit.render.fractals.scenes import _cpu_frame

    monkeypatch.setenv("LABKIT_CACHE", str(tmp_path))
    with PrecisionScene() as scene:
        made = scene.render()
        assert len(list(tmp_path.glob("*.npy"))) == 1
        kept = scene.render()
        p = scene.params
        computed = _cpu_frame(256, 256, center=DEEP_CENTER, size=p["size"],
                              max_iter=int(p["max_iter"]), colouring=p["colouring"])
        assert np.array_equal(made, kept) and np.array_equal(kept[:, -256:], computed)
        scene.render(max_iter=850)  # another view: computed, not kept
        assert len(list(tmp_path.glob("*.npy"))) == 1


@pytest.mark.render
def test_a_gasket_preview_lights_the_texels_of_the_chosen_points_only() -> None:
    from labkit.render.fractals import GasketScene

    with GasketScene(size=(128, 96)) as scene:
        scene.render()
        scene.preview_over_s, scene.preview_scale = 0.0, 2
        for points in (500, 4000):
            frame = scene.preview(points=points)
            first = scene._first_points((48, 64))
            xy = scene.all_points[:points, :2]
            column = np.floor((xy[:, 0] / scene._half[0] + 1) / 2 * 64).astype(int)
            row = np.floor((xy[:, 1] / scene._half[1] + 1) / 2 * 48).astype(int)
            lit = np.zeros((48, 64), bool)
            lit[row, column] = True
            assert np.array_equal(first < points, lit)
            blue = (frame[..., 2] > 100) & (frame[..., 0] < 80)
            assert np.array_equal(blue, lit[::-1]), "the picture shows exactly those texels"
        exact = scene.render(points=4000)
        assert not scene.texels.GetVisibility() and scene.dots.GetVisibility()
        assert np.array_equal(exact, GasketScene(size=(128, 96), points=4000).render())
