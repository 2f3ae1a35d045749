"""labkit.render.blending.translucency: each translucency method against numpy's ground truth."""

from __future__ import annotations

import numpy as np
import pytest

pytestmark = pytest.mark.render


OVERLAP = np.array([128, 64, 191])   # blue (α .5) over red (α .5) over white


@pytest.mark.parametrize("blue_first", [False, True])
@pytest.mark.parametrize("method", ["sorted", "depth peeling"])
def test_two_quads_overlap_is_correct(pixels_close, translucency, method: str,
                                      blue_first: bool) -> None:
    image = translucency.render(method=method, geometry="two quads", blue_first=blue_first)
    np.testing.assert_allclose(image[96, 96], OVERLAP, atol=2)
    truth = translucency.cpu_render()
    np.testing.assert_allclose(truth[96, 96], OVERLAP, atol=2)
    assert pixels_close(image, truth) > 0.99
    assert image.std() > 20   # not a blank frame: peeling with MSAA would render nothing
    assert translucency.anti_aliasing is False


@pytest.mark.parametrize("blue_first", [False, True])
def test_vtk_default_oit_is_order_independent_but_wrong(translucency, blue_first: bool) -> None:
    image = translucency.render(method="VTK default (OIT)", geometry="two quads",
                                blue_first=blue_first)
    overlap = image[96, 96].astype(int)
    np.testing.assert_allclose(overlap, [160, 64, 160], atol=3)   # a weighted average
    assert abs(overlap[0] - OVERLAP[0]) > 20 and abs(overlap[2] - OVERLAP[2]) > 20


def test_unsorted_methods_depend_on_draw_order(translucency) -> None:
    tested = translucency.render(method="depth test", geometry="two quads", blue_first=True)
    np.testing.assert_allclose(tested[96, 96], [128, 128, 255], atol=2)   # red rejected
    unsorted = translucency.render(method="depth read-only", geometry="two quads",
                                   blue_first=True)
    np.testing.assert_allclose(unsorted[96, 96], [191, 64, 128], atol=2)  # red on top
    for method in ("depth test", "depth read-only"):
        image = translucency.render(method=method, geometry="two quads", blue_first=False)
        np.testing.assert_allclose(image[96, 96], OVERLAP, atol=2)


@pytest.mark.parametrize("opaque_core", [True, False])
@pytest.mark.parametrize("method", ["sorted", "depth peeling"])
def test_cube_with_opaque_core_matches_ground_truth(pixels_close, translucency, method: str,
                                                     opaque_core: bool) -> None:
    image = translucency.render(method=method, geometry="cube", opaque_core=opaque_core,
                                theta_x=30, theta_y=50, theta_z=20)
    assert pixels_close(image, translucency.cpu_render()) > 0.99


def test_depth_test_and_oit_are_wrong_on_the_cube(pixels_close, translucency) -> None:
    for method in ("depth test", "depth read-only", "VTK default (OIT)"):
        image = translucency.render(method=method, geometry="cube", opaque_core=True,
                                    theta_x=45, theta_y=45, theta_z=45)
        assert pixels_close(image, translucency.cpu_render(), tol=8) < 0.9, method


def test_unknown_method_lists_the_methods(translucency) -> None:
    with pytest.raises(ValueError, match="method must be one of 'depth test'"):
        translucency.render(method="weighted")
    translucency.set(method="sorted")


def test_depth_peeling_with_multisampling_renders_nothing() -> None:
    """Why the translucency scene keeps anti-aliasing off (labkit/render/README.md)."""
    from labkit.render.blending import TranslucencyScene

    with TranslucencyScene(size=(128, 128), geometry="two quads", method="depth peeling") as scene:
        assert scene.render().std() > 20
        scene.plotter.ren_win.SetMultiSamples(8)
        blank = scene.render()
        assert scene.plotter.renderer.GetLastRenderingUsedDepthPeeling()
        assert blank.std() == 0   # VTK reports peeling done and draws nothing
