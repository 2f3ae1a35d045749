"""Lecture 3's renders: VTK against the numpy ground truth, pixel by pixel."""

from __future__ import annotations

import numpy as np
import pytest

from labkit.render.controls import Button, Play

pytestmark = pytest.mark.render

OVERLAP = np.array([128, 64, 191])   # blue (α .5) over red (α .5) over white


def _close(a: np.ndarray, b: np.ndarray, tol: int = 2) -> float:
    """The fraction of pixels whose channels all lie within `tol` of each other."""
    return float((np.abs(a.astype(int) - b.astype(int)).max(-1) <= tol).mean())


@pytest.fixture(scope="module")
def translucency():
    from labkit.render.blending import TranslucencyScene

    with TranslucencyScene(size=(192, 192)) as scene:
        yield scene


@pytest.mark.parametrize("blue_first", [False, True])
@pytest.mark.parametrize("method", ["sorted", "depth peeling"])
def test_two_quads_overlap_is_correct(translucency, method: str, blue_first: bool) -> None:
    image = translucency.render(method=method, geometry="two quads", blue_first=blue_first)
    np.testing.assert_allclose(image[96, 96], OVERLAP, atol=2)
    truth = translucency.cpu_render()
    np.testing.assert_allclose(truth[96, 96], OVERLAP, atol=2)
    assert _close(image, truth) > 0.99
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
def test_cube_with_opaque_core_matches_ground_truth(translucency, method: str,
                                                     opaque_core: bool) -> None:
    image = translucency.render(method=method, geometry="cube", opaque_core=opaque_core,
                                theta_x=30, theta_y=50, theta_z=20)
    assert _close(image, translucency.cpu_render()) > 0.99


def test_depth_test_and_oit_are_wrong_on_the_cube(translucency) -> None:
    for method in ("depth test", "depth read-only", "VTK default (OIT)"):
        image = translucency.render(method=method, geometry="cube", opaque_core=True,
                                    theta_x=45, theta_y=45, theta_z=45)
        assert _close(image, translucency.cpu_render(), tol=8) < 0.9, method


def test_unknown_method_lists_the_methods(translucency) -> None:
    with pytest.raises(ValueError, match="method must be one of 'depth test'"):
        translucency.render(method="weighted")
    translucency.set(method="sorted")


@pytest.fixture(scope="module")
def cubet():
    from labkit.render.blending import CubetScene

    with CubetScene(size=(256, 256)) as scene:
        yield scene


def test_cubet_controls_are_the_lectures(cubet) -> None:
    buttons = {c.description: (c.name, c.value) for c in cubet.controls()
               if isinstance(c, Button)}
    assert list(buttons) == ["Rotate X", "Rotate Y", "Rotate Z", "Toggle Rotation",
                             "Toggle Hidden Surface Removal"]
    assert buttons["Rotate Y"] == ("axis", "y")
    assert any(isinstance(c, Play) for c in cubet.controls())
    assert cubet.background == (0.5, 0.5, 0.5)


def test_cubet_depth_on_matches_the_draw_order_pipeline(cubet, image_regression) -> None:
    image = cubet.render(depth_test=True, rotating=False, theta_x=45, theta_y=45, theta_z=45)
    assert _close(image, cubet.cpu_render(mode="depth test")) > 0.99
    # The order-dependence artefact: far from the correct (sorted) picture.
    assert 1 - _close(image, cubet.cpu_render(mode="sorted"), tol=8) > 0.1
    image_regression("blend_cubet_depth_on", image)


def test_cubet_depth_off_blends_every_face_in_draw_order(cubet) -> None:
    image = cubet.render(depth_test=False, rotating=False)
    assert _close(image, cubet.cpu_render(mode="no depth test")) > 0.99
    cubet.set(depth_test=True)


def test_cubet_rotates_two_degrees_a_frame(cubet) -> None:
    start = cubet.theta()
    cubet.render(rotating=True, axis="y", frame=cubet.params["frame"] + 5)
    assert cubet.theta()[1] == pytest.approx(start[1] + 10)
    assert cubet.theta()[0] == start[0]
    image = cubet.render(rotating=False)
    assert _close(image, cubet.cpu_render(mode="depth test")) > 0.99


def test_cubet_as_the_page_shows_it_turns_the_orange_overlap_pale_yellow(cubet) -> None:
    frame = cubet.render(rotating=False, view="frame buffer")
    page = cubet.render(view="as the page shows it")
    try:
        # red then yellow over grey: frame buffer (0.875, 0.625, 0.125), canvas α 0.625
        orange = np.abs(frame.astype(int) - (223, 159, 32)).max(-1) <= 2
        assert orange.mean() > 0.05
        assert (np.abs(page[orange].astype(int) - (255, 255, 128)).max(-1) <= 1).all()
        alpha = cubet.canvas_alpha()
        clear = alpha == 1.0
        # (a few pixels on the cube's outline are covered in one rasteriser, not the other)
        assert clear.mean() > 0.3 and (page[clear] == 128).all(-1).mean() > 0.99, (
            "the opaque clear colour shows as it is")
        assert _close(page, cubet.cpu_render(mode="depth test")) > 0.99
        assert set(np.round(np.unique(alpha), 4)) <= {1.0, 0.75, 0.625, 0.5625, 0.5312,
                                                       0.5156, 0.5078}
    finally:
        cubet.set(view="frame buffer")


@pytest.mark.parametrize("alpha", [0.2, 0.8, 1.0])
def test_cubet_alpha_slider_sets_every_face(cubet, alpha: float) -> None:
    try:
        for depth_test, mode in ((True, "depth test"), (False, "no depth test")):
            image = cubet.render(rotating=False, alpha=alpha, depth_test=depth_test)
            assert _close(image, cubet.cpu_render(mode=mode)) > 0.99, (alpha, mode)
    finally:
        cubet.set(alpha=0.5, depth_test=True)


def test_cubet_canvas_on_a_white_page() -> None:
    from labkit.blending import blend, canvas_on_page

    canvas = blend([1, 0, 0, 0.5], [0.5, 0.5, 0.5, 1.0])
    np.testing.assert_allclose(canvas, [0.75, 0.25, 0.25, 0.75])
    np.testing.assert_allclose(canvas_on_page(canvas), [1.0, 0.5, 0.5])


@pytest.fixture(scope="module")
def fog():
    from labkit.render.blending import FogScene

    with FogScene(size=(256, 256)) as scene:
        yield scene


@pytest.mark.parametrize(("mode", "settings"), [
    ("linear", {"start": 4.0, "end": 24.0}),
    ("linear", {"start": 8.0, "end": 12.0}),
    ("exp", {"density": 0.08}),
    ("exp2", {"density": 0.06}),
])
def test_shader_fog_matches_numpy_fog_on_the_depth_buffer(fog, mode: str, settings: dict
                                                           ) -> None:
    image = fog.render(fog=True, mode=mode, **settings)
    reference = fog.cpu_render()
    distance = fog.eye_distance()
    assert np.nanmin(distance) > 2 and np.nanmax(distance) > 30
    assert _close(image, reference, tol=2) > 0.995
    plain = fog.render(fog=False)
    assert 1 - _close(image, plain, tol=8) > 0.3   # the fog does show


def test_fog_bad_input(fog) -> None:
    with pytest.raises(ValueError, match="start and end must differ"):
        fog.render(mode="linear", start=5.0, end=5.0)
    with pytest.raises(ValueError, match="mode must be one of 'linear'"):
        fog.render(mode="haze", start=4.0, end=24.0)
    fog.set(mode="linear")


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


def test_gallery_figures_are_registered_and_render() -> None:
    from labkit.render.gallery import _check_image, figures

    names = {"blend_factor_grid.png", "blend_cubet_depth_on.png", "blend_cubet_sorted.png",
             "blend_peeling.png", "blend_fog.png", "blend_antialias.png",
             "blend_cubet_page.png"}
    found = {name: fig for name, fig in figures().items() if fig.lecture == "03"}
    assert set(found) == names
    for name in ("blend_cubet_sorted.png", "blend_factor_grid.png", "blend_cubet_page.png"):
        _check_image(name, found[name].make())


def test_factor_grid_cells_are_blend_results() -> None:
    from labkit.blending import FACTORS, blend
    from labkit.render.blending.figures import _grid_swatches, factor_grid

    sheet = factor_grid(cell=20, gap=2)
    src, dst = _grid_swatches(20)
    r, c = FACTORS.index("SRC_ALPHA"), FACTORS.index("ONE_MINUS_SRC_ALPHA")
    cell = sheet[190 + r * 22:190 + r * 22 + 20, 190 + c * 22:190 + c * 22 + 20]
    expected = np.round(blend(src, dst, "SRC_ALPHA", "ONE_MINUS_SRC_ALPHA")[..., :3] * 255)
    np.testing.assert_allclose(cell, expected, atol=1)


def test_cubet_buttons_in_a_live_view() -> None:
    from labkit.render.blending import CubetScene
    from labkit.widgets import LiveView

    view = LiveView(CubetScene(size=(128, 128)), threaded=False, orbit=False)
    try:
        buttons = {b.description: b for b in view.widget.children[-2].children}
        start = view.scene.theta()
        buttons["Rotate Z"].click()
        view.set(frame=3)                      # three frames of play: 6° about z
        assert view.scene.theta()[2] == pytest.approx(start[2] + 6)
        buttons["Toggle Rotation"].click()     # stop
        view.set(frame=10)
        assert view.scene.theta()[2] == pytest.approx(start[2] + 6)
        with_depth = view.frame()
        buttons["Toggle Hidden Surface Removal"].click()
        assert view.scene.params["depth_test"] is False
        without = view.frame()
        assert _close(with_depth, without, tol=8) < 0.95   # the picture changes
        assert _close(without, view.scene.cpu_render(mode="no depth test")) > 0.98
    finally:
        view.close()


def test_depth_peeling_with_multisampling_renders_nothing() -> None:
    """Why the translucency scene keeps anti-aliasing off (labkit/render/README.md)."""
    from labkit.render.blending import TranslucencyScene

    with TranslucencyScene(size=(128, 128), geometry="two quads", method="depth peeling") as scene:
        assert scene.render().std() > 20
        scene.plotter.ren_win.SetMultiSamples(8)
        blank = scene.render()
        assert scene.plotter.renderer.GetLastRenderingUsedDepthPeeling()
        assert blank.std() == 0   # VTK reports peeling done and draws nothing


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


@pytest.mark.parametrize(("geometry", "opaque_core"), [("two quads", False), ("cube", True),
                                                       ("cube", False)])
def test_weighted_blended_oit_on_the_gpu_matches_its_numpy_twin(translucency, geometry: str,
                                                                opaque_core: bool) -> None:
    image = translucency.render(method="weighted blended OIT", geometry=geometry,
                                opaque_core=opaque_core, theta_x=45, theta_y=45, theta_z=45)
    assert _close(image, translucency.cpu_render(mode="weighted blended OIT"), tol=2) > 0.995
    if geometry == "two quads":
        # blue (nearer, weight 0.5·3000·(1 − 0.467)³) and red (depth 0.533): the average
        # leans to blue but keeps more red than *over* does
        np.testing.assert_allclose(image[image.shape[0] // 2, image.shape[1] // 2],
                                   [140, 64, 178], atol=1)


def test_weighted_blended_oit_is_closer_than_vtks_average_but_not_exact(translucency) -> None:
    errors = {}
    for method in ("VTK default (OIT)", "weighted blended OIT", "depth peeling"):
        image = translucency.render(method=method, geometry="cube", opaque_core=True,
                                    theta_x=30, theta_y=50, theta_z=20)
        errors[method] = np.abs(image.astype(int) - translucency.cpu_render()).max(-1).mean()
    assert errors["depth peeling"] < 1.0 < errors["weighted blended OIT"]
    assert errors["weighted blended OIT"] < 0.6 * errors["VTK default (OIT)"]
    translucency.set(method="sorted")
