"""Frames drawn in passes: the first comes quickly, the last is the exact frame, a newer
event ends a refinement, and the pieces that make it so (an escape run in steps, a
ping-pong that goes on from where it stopped) give the whole computation's numbers."""

from __future__ import annotations

import io
import time

import numpy as np
import pytest

from labkit import fractals
from labkit.render.catalog import scene_classes
from labkit.render.controls import Slider
from labkit.render.envmap import DynamicCubeMap
from labkit.render.fractals import MandelbrotScene, PrecisionScene
from labkit.render.fractals.scenes import DEEP_CENTER
from labkit.render.imaging import AccumulationScene, PingPongScene
from labkit.render.scene import Scene
from labkit.widgets import LiveView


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


def test_escape_rows_and_columns_are_the_whole_grids_points() -> None:
    whole = fractals.escape(64, 48, center=(-0.7, 0.1), size=0.5, max_iter=80)
    part = fractals.escape(64, 48, center=(-0.7, 0.1), size=0.5, max_iter=80,
                           rows=slice(10, 30), columns=slice(None, None, 8))
    assert np.array_equal(part.counts, whole.counts[10:30, ::8])
    with pytest.raises(TypeError, match="rows must be a slice; got int"):
        fractals.escape(8, 8, rows=3)


def _passes(scene: Scene, **params) -> tuple[list[np.ndarray], list[float]]:
    frames, steps = [], []
    start = time.perf_counter()
    for frame in scene.passes(**params):
        steps.append(time.perf_counter() - start)
        start = time.perf_counter()
        if frame is not None:
            frames.append(frame)
    return frames, steps


@pytest.mark.render
@pytest.mark.parametrize("params", [dict(size=1e-5, max_iter=300),
                                    dict(size=3e-6, max_iter=500, colouring="grey")])
def test_precision_passes_end_on_the_exact_frame(params) -> None:
    with PrecisionScene() as scene:
        frames, _ = _passes(scene, **params)
        exact = scene.render()
    assert len(frames) >= 3, "a coarse frame, refinements and the final one"
    assert frames[0].shape == exact.shape
    assert np.array_equal(frames[-1], exact)
    # the coarse shader half already shows the view, at an eighth of the resolution
    coarse = frames[0][:, :256].astype(int)
    assert coarse.std() > 20 and np.abs(coarse.mean() - exact[:, :256].mean()) < 20


@pytest.mark.render
def test_pingpong_goes_on_from_its_texture_and_ends_exact() -> None:
    with PingPongScene() as scene:
        scene.render(iterations=20)
        _passes(scene, iterations=45)  # goes on from 20
        on = scene.result()
        assert scene.pingpong.iterations == 45
        frames, _ = _passes(scene, iterations=12)  # starts over
        down = frames[-1]
        assert np.array_equal(scene.render(iterations=45), scene.render(iterations=45))
        assert np.array_equal(scene.result(), on), "run(20) + 25 passes ≠ run(45)"
        assert np.array_equal(down, scene.render(iterations=12))
        frames, _ = _passes(scene, iterations=0)
        assert np.array_equal(frames[-1], scene.render(iterations=0))


@pytest.mark.render
@pytest.mark.parametrize("effect", ["antialias", "depth of field", "motion blur"])
def test_accumulation_passes_end_on_the_exact_frame(effect) -> None:
    with AccumulationScene(effect=effect, samples=6) as scene:
        scene.preview_scale = 2  # a half-size preview, however long a render took
        frames, steps = _passes(scene)
        assert len(steps) == 7, "one step a render, then the mean"
        assert np.array_equal(frames[-1], scene.render())
        assert np.array_equal(frames[0], scene.frames()[0]), "the first pass: one render"
        frames, steps = _passes(scene, samples=5)
        assert len(steps) == 7, "the preview, one step a render, then the mean"
        assert frames[0].shape == (150, 200, 3), "the preview: half the resolution"
        assert np.array_equal(frames[-1], scene.render())
        assert np.array_equal(frames[1], scene.frames()[0])


class Layers(Scene):
    """Passes of a fixed grey each (level, level+1, …, level+4), 30 ms apiece."""

    size = (32, 32)
    lighting = None

    def controls(self):
        return [Slider("level", 0, 200, 0, step=1)]

    def build(self, plotter):
        pass

    def render(self, **changes):
        self.set(**changes)
        return np.full((32, 32, 3), self.params["level"] + 4, np.uint8)

    def passes(self, **changes):
        self.set(**changes)
        self.started = getattr(self, "started", 0) + 1
        for k in range(4):
            time.sleep(0.03)
            yield np.full((32, 32, 3), self.params["level"] + k, np.uint8)
        yield self.render()


def test_a_live_view_refines_while_resting_and_a_new_event_ends_the_refinement() -> None:
    scene = Layers()
    view = LiveView(scene, threaded=True)
    try:
        assert view.frame()[0, 0, 0] == 4  # frame() waits for the final pass
        view.set(level=10)
        deadline = time.monotonic() + 5
        while view.image.value and view._shown < 1 and time.monotonic() < deadline:
            time.sleep(0.005)
        started = scene.started
        view.set(level=20)  # arrives while level 10 refines
        assert view.frame()[0, 0, 0] == 24
        assert scene.started <= started + 1, "the stale refinement was not dropped"
        assert view.first_pass_s <= view.last_render_s
    finally:
        view.close()


def _grey(png: bytes) -> int:
    from PIL import Image

    return int(np.asarray(Image.open(io.BytesIO(png)))[0, 0, 0])


def test_during_a_drag_only_first_passes_are_drawn_then_the_resting_view_refines() -> None:
    scene = Layers()
    view = LiveView(scene, threaded=True, format="png")
    view.rest_s = 0.5  # far above the 20 ms between events, even on a busy machine
    shown: list[tuple[float, int]] = []
    view.image.observe(lambda change: shown.append((time.perf_counter(), _grey(change["new"]))),
                       "value")
    try:
        for level in range(10, 100, 10):
            view.set(level=level)
            time.sleep(0.02)
        released = time.perf_counter()
        deadline = time.monotonic() + 10
        while not (view._refined and view._shown == view._wanted) \
                and time.monotonic() < deadline:
            time.sleep(0.01)
        during = [grey for when, grey in shown if when < released]
        assert during and all(grey % 10 == 0 for grey in during), during  # first passes only
        after = [(when - released, grey) for when, grey in shown if when >= released]
        assert after[-1][1] == 94, after  # the last value's exact frame, once resting
        refined = [when for when, grey in after if grey % 10]
        assert refined and min(refined) >= 0.4, after  # no refinement before the rest
    finally:
        view.close()


def test_an_unthreaded_view_shows_the_final_frame_of_each_change() -> None:
    view = LiveView(Layers(), threaded=False)
    try:
        view.set(level=7)
        assert view.frame()[0, 0, 0] == 11 and view.renders == 2
    finally:
        view.close()


@pytest.mark.render
def test_dynamic_cube_map_shows_the_moved_balls_first_then_the_exact_frame() -> None:
    from labkit.render.envmap import DynamicCubeMap

    with DynamicCubeMap(map_size=64) as scene:
        scene.preview_scale = 2  # a half-size preview, however long the frame took
        before = scene.render()
        frames, _ = _passes(scene, orbit=160)
        assert len(frames) == 2 and frames[0].shape == (256, 256, 3)  # a half-size preview
        assert np.abs(frames[0].astype(int) - before[::2, ::2]).max() > 50, "the balls moved"
        assert np.array_equal(frames[-1], scene.render())
        assert not np.array_equal(frames[0], frames[-1][::2, ::2]), "the reflection caught up"


def test_the_disk_cache_gives_back_the_array_exactly(tmp_path, monkeypatch) -> None:
    from labkit.render._cache import cached_array

    monkeypatch.setenv("LABKIT_CACHE", str(tmp_path / "cache"))
    made = []

    def make():
        made.append(1)
        return np.random.default_rng(4).random((5, 7))

    first = cached_array("test: random 5×7", make, code=(make,))
    again = cached_array("test: random 5×7", make, code=(make,))
    assert np.array_equal(first, again) and again.dtype == first.dtype and len(made) == 1
    cached_array("test: another recipe", make)
    assert len(made) == 2 and len(list((tmp_path / "cache").glob("*.npy"))) == 2
    assert not list((tmp_path / "cache").glob("*.tmp")), "a temporary file was left"
    monkeypatch.setenv("LABKIT_CACHE", "off")
    cached_array("test: random 5×7", make)
    assert len(made) == 3


def test_an_unwritable_cache_only_means_computing_again(tmp_path, monkeypatch) -> None:
    from labkit.render._cache import cached_array

    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    monkeypatch.setenv("LABKIT_CACHE", str(blocker / "cache"))
    assert np.array_equal(cached_array("test: x", lambda: np.arange(4)), np.arange(4))


def test_no_home_folder_only_means_computing_again(monkeypatch) -> None:
    from labkit.render import _cache

    def nowhere() -> object:
        raise RuntimeError("Could not determine home directory.")

    for name in ("LABKIT_CACHE", "XDG_CACHE_HOME"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setattr(_cache.Path, "home", staticmethod(nowhere))
    assert _cache.cache_folder() is None
    made = []
    for _ in range(2):
        assert np.array_equal(_cache.cached_array("test: y", lambda: made.append(1) or
                                                  np.arange(3)), np.arange(3))
    assert len(made) == 2


# the base passes, or their own that fall back on them (MandelbrotScene's shader method)
PREVIEWED = [cls for cls in scene_classes() if cls.preview_scale > 1 and cls.passes in (
    Scene.passes, DynamicCubeMap.passes, MandelbrotScene.passes)]


def test_every_scene_that_draws_the_base_way_previews() -> None:
    assert len(PREVIEWED) >= 25
    assert {"LitScene", "MirrorSphere", "MandelbrotScene", "JuliaScene", "CubetScene",
            "MandelbrotShaderScene"} <= {cls.__name__ for cls in PREVIEWED}


def _live(cls: type[Scene]) -> Scene:
    """`cls` as a live view makes it: a shader exercise's scene runs the reference shader
    (made without one it draws 'not yet' stripes, which a preview draws coarser)."""
    from labkit.grading.registry import all_exercises

    for exercise in all_exercises().values():
        if exercise.glsl is not None:
            scene = exercise.glsl.scene(exercise.glsl.solution)
            if type(scene).__mro__[1] is cls:  # the declaration's scene of host cls
                return scene
            scene.close()
    return cls()


@pytest.mark.render
@pytest.mark.parametrize("cls", PREVIEWED, ids=lambda cls: cls.__name__)
def test_a_quarter_resolution_preview_comes_first_then_the_exact_frame(cls) -> None:
    slider = next((c for c in cls().controls() if isinstance(c, Slider)), None)
    with _live(cls) as scene:
        scene.render()
        scene.preview_over_s, scene.preview_scale = 0.0, 2  # always, at half size
        change = {} if slider is None else {
            slider.name: type(slider.value)((slider.min + slider.max) / 2)}
        frames, _ = _passes(scene, **change)
        exact = scene.render()
    assert len(frames) == 2 and np.array_equal(frames[-1], exact)
    height, width = exact.shape[:2]
    preview = frames[0].astype(int)
    assert preview.shape == (height // 2, width // 2, 3), "half the resolution"
    # a sub-grid of the exact frame, whichever of the four (a texel-for-texel pass
    # samples texel centres: odd columns, rows odd from the bottom)
    differences = [np.mean(np.abs(preview - exact[dy:height // 2 * 2:2, dx:width // 2 * 2:2]))
                   for dy in (0, 1) for dx in (0, 1)]
    assert min(differences) < 12, "the preview shows the same picture"


@pytest.mark.render
def test_a_cheap_exact_frame_is_shown_at_once_without_a_preview() -> None:
    from labkit.render.basics import LitScene

    with LitScene(size=(64, 48)) as scene:
        scene.render()
        scene.preview_over_s = 10.0  # 2.5 s at this size
        assert not scene.refines
        frames, _ = _passes(scene, rotation=30)
        assert len(frames) == 1 and np.array_equal(frames[0], scene.render())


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
def test_the_antialias_comparison_estimates_first_then_shows_the_exact_coverage() -> None:
    from labkit.render.blending import AntialiasComparison

    with AntialiasComparison() as scene:
        frames, _ = _passes(scene, angle=33.0, width=2.0)  # nothing drawn before
        assert len(frames) == 2 and np.array_equal(frames[-1], scene.render())
        assert np.abs(frames[0].astype(int) - frames[1]).max() <= 64  # 255 / 4
        assert np.abs(frames[0].astype(int) - frames[1]).mean() < 0.5
        frames, _ = _passes(scene, angle=20.0)  # one method's new frame at a time
        assert len(frames) == 5 and np.array_equal(frames[-1], scene.render())
        changed = [np.abs(a.astype(int) - frames[-1]).sum() for a in frames]
        assert changed[0] > changed[1] > changed[2] > changed[3] > changed[4] == 0


@pytest.mark.render
@pytest.mark.parametrize("as_coded", [False, True])
def test_the_numpy_mandelbrot_comes_coarse_first_and_ends_exact(as_coded) -> None:
    from labkit.render.fractals import MandelbrotScene

    with MandelbrotScene(size=(96, 64), method="numpy", as_coded=as_coded) as scene:
        frames, steps = _passes(scene, cx=-0.6, size=2.5, max_iter=300)
        assert frames[0].shape == (8, 12, 3), "every 8th point first"
        assert np.array_equal(frames[-1], scene.render())
        assert len(steps) > 2


@pytest.mark.render
def test_turning_the_dynamic_map_on_shows_the_static_map_first_then_the_capture() -> None:
    with DynamicCubeMap(map_size=64, dynamic=False) as scene:
        scene.render()
        scene.preview_scale = 2
        static_preview = scene.preview()
        steps = scene.passes(dynamic=True)
        first = next(steps)
        assert scene._captured_for is None, "no capture before the first frame"
        assert np.array_equal(first, static_preview)
        last = list(steps)[-1]
        assert scene._captured_for is not None
        assert np.array_equal(last, scene.render())
        assert not np.array_equal(last[::2, ::2], first)


def test_a_slower_frame_gets_a_coarser_preview_up_to_the_scenes_limit() -> None:
    scene = Layers(size=(512, 512))  # preview_over_s unscaled
    scene.preview_scale, scene.preview_over_s = 4, 0.010
    factors = []
    for exact_s in (0.005, 0.030, 0.080, 0.150, 5.0):
        scene._exact_s = exact_s
        factors.append(scene.preview_factor())
    assert factors == [2, 2, 3, 4, 4]
    scene.preview_scale = 1
    assert scene.preview_factor() == 1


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


def test_a_photos_kept_maps_are_the_ones_the_lecture_makes(tmp_path, monkeypatch) -> None:
    from labkit import bumpmap
    from labkit.render.bumpmap.photo import _image_heights, _image_maps

    monkeypatch.setenv("LABKIT_CACHE", str(tmp_path))
    encoded, heights = _image_maps("coins", 3.0)
    assert len(list(tmp_path.glob("*.npz"))) == 1
    again = _image_maps("coins", 3.0)
    made = bumpmap.encode_normals(bumpmap.height_to_normals(3.0 * _image_heights("coins"),
                                                            1.0, difference="central"))
    assert np.array_equal(encoded, made) and np.array_equal(again[0], made)
    assert np.array_equal(heights, _image_heights("coins"))


def test_a_preview_that_stays_slow_gets_coarser_and_one_well_within_finer() -> None:
    scene = Layers(size=(512, 512))  # preview_over_s unscaled
    scene.preview_scale, scene.preview_over_s, scene._exact_s = 4, 0.010, 0.020  # k = 2
    scene._last_preview = (2, 0.015)
    assert scene.preview_factor() == 3, "the last one at 2 took 15 ms: coarser"
    scene._last_preview = (3, 0.007)
    assert scene.preview_factor() == 3, "7 ms at 3: within, kept"
    scene._last_preview = (3, 0.004)
    assert scene.preview_factor() == 2, "4 ms at 3: well within, back to the model's 2"
    scene._last_preview = (4, 0.030)
    assert scene.preview_factor() == 4, "never past preview_scale"
