"""labkit.render.scene's passes: a preview first, then the exact frame; the preview's factor."""

from __future__ import annotations

import numpy as np
import pytest

from labkit.render.catalog import scene_classes
from labkit.render.controls import Slider
from labkit.render.envmap import DynamicCubeMap
from labkit.render.fractals import MandelbrotScene
from labkit.render.scene import Scene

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
def test_a_quarter_resolution_preview_comes_first_then_the_exact_frame(run_passes, cls) -> None:
    slider = next((c for c in cls().controls() if isinstance(c, Slider)), None)
    with _live(cls) as scene:
        scene.render()
        scene.preview_over_s, scene.preview_scale = 0.0, 2  # always, at half size
        change = {} if slider is None else {
            slider.name: type(slider.value)((slider.min + slider.max) / 2)}
        frames, _ = run_passes(scene, **change)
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
def test_a_cheap_exact_frame_is_shown_at_once_without_a_preview(run_passes) -> None:
    from labkit.render.basics import LitScene

    with LitScene(size=(64, 48)) as scene:
        scene.render()
        scene.preview_over_s = 10.0  # 2.5 s at this size
        assert not scene.refines
        frames, _ = run_passes(scene, rotation=30)
        assert len(frames) == 1 and np.array_equal(frames[0], scene.render())


def test_a_slower_frame_gets_a_coarser_preview_up_to_the_scenes_limit(layers) -> None:
    scene = layers(size=(512, 512))  # preview_over_s unscaled
    scene.preview_scale, scene.preview_over_s = 4, 0.010
    factors = []
    for exact_s in (0.005, 0.030, 0.080, 0.150, 5.0):
        scene._exact_s = exact_s
        factors.append(scene.preview_factor())
    assert factors == [2, 2, 3, 4, 4]
    scene.preview_scale = 1
    assert scene.preview_factor() == 1


def test_a_preview_that_stays_slow_gets_coarser_and_one_well_within_finer(layers) -> None:
    scene = layers(size=(512, 512))  # preview_over_s unscaled
    scene.preview_scale, scene.preview_over_s, scene._exact_s = 4, 0.010, 0.020  # k = 2
    scene._last_preview = (2, 0.015)
    assert scene.preview_factor() == 3, "the last one at 2 took 15 ms: coarser"
    scene._last_preview = (3, 0.007)
    assert scene.preview_factor() == 3, "7 ms at 3: within, kept"
    scene._last_preview = (3, 0.004)
    assert scene.preview_factor() == 2, "4 ms at 3: well within, back to the model's 2"
    scene._last_preview = (4, 0.030)
    assert scene.preview_factor() == 4, "never past preview_scale"
