"""labkit.render.plotter: pixels read back top row first, anti-aliasing when asked, bad
arguments refused."""

from __future__ import annotations

import numpy as np
import pytest

import labkit

pytestmark = pytest.mark.render


@pytest.fixture
def plotter():
    p = labkit.render.make_plotter((64, 64), background="black", lighting=None)
    yield p
    p.close()


def test_grab_reads_pixels_top_row_first(plotter) -> None:
    import pyvista as pv

    plotter.add_mesh(pv.Plane(center=(0, 1, 0), i_size=4, j_size=2), color="red", lighting=False)
    plotter.camera_position = [(0, 0, 5), (0, 0, 0), (0, 1, 0)]
    plotter.enable_parallel_projection()
    plotter.camera.parallel_scale = 2
    image = labkit.render.grab(plotter)
    assert image.shape == (64, 64, 3) and image.dtype == np.uint8
    assert tuple(image[5, 32]) == (255, 0, 0)   # the plane is in the upper half
    assert tuple(image[60, 32]) == (0, 0, 0)
    rgba = labkit.render.grab(plotter, alpha=True)
    assert rgba.shape == (64, 64, 4)


def test_anti_aliasing_is_off_by_default(plotter) -> None:
    assert plotter.ren_win.GetMultiSamples() == 0


def test_make_plotter_rejects_bad_arguments() -> None:
    with pytest.raises(ValueError, match="anti_aliasing must be one of"):
        labkit.render.make_plotter(anti_aliasing="super")
    with pytest.raises(ValueError, match="size must be two positive integers"):
        labkit.render.make_plotter((0, 10))


def _edge_levels(anti_aliasing) -> tuple[int, float]:
    import pyvista as pv

    plotter = labkit.render.make_plotter((96, 96), anti_aliasing=anti_aliasing)
    try:
        plotter.add_mesh(pv.Plane(i_size=1, j_size=1, direction=(0.3, 0.2, 1)), color="black",
                         lighting=False)
        plotter.camera_position = [(0, 0, 3), (0, 0, 0), (0, 1, 0)]
        image = labkit.render.grab(plotter)
        return len(np.unique(image[..., 0])), float(image.mean())
    finally:
        plotter.close()


@pytest.mark.parametrize(("anti_aliasing", "at_least"), [("msaa", 5), ("ssaa", 5), ("fxaa", 5)])
def test_anti_aliasing_softens_edges_when_asked(anti_aliasing: str, at_least: int) -> None:
    levels, mean = _edge_levels(anti_aliasing)
    plain_levels, plain_mean = _edge_levels(False)
    assert plain_levels == 2  # black and white only: aliased
    assert levels >= at_least, f"{anti_aliasing}: only {levels} grey levels on the edge"
    assert abs(mean - plain_mean) < 5  # the same picture, not a blank one


def test_raw_grab_is_gl_order_rgba(plotter) -> None:
    import pyvista as pv

    plotter.add_mesh(pv.Plane(center=(0, 1, 0), i_size=4, j_size=2), color="red", lighting=False)
    plotter.camera_position = [(0, 0, 5), (0, 0, 0), (0, 1, 0)]
    plotter.enable_parallel_projection()
    plotter.camera.parallel_scale = 2
    top_first = labkit.render.grab(plotter, alpha=True)
    raw = labkit.render.grab(plotter, raw=True)
    assert raw.shape == (64, 64, 4)
    assert np.array_equal(raw[::-1], top_first)
    assert tuple(raw[60, 32, :3]) == (255, 0, 0)  # the plane is up: the end of GL's rows
