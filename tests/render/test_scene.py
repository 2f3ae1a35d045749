"""The one Scene contract (labkit/render/scene.py) on every lecture's scenes."""

from __future__ import annotations

import numpy as np
import pytest

from labkit.render.catalog import scene_classes
from labkit.render.scene import Scene

OLD_TWIN_NAMES = ("reference", "software", "cpu_reference", "ground_truth", "numpy_fog",
                  "numpy_frame")
SCENES = scene_classes()
#: Scenes whose size follows from what they draw: an image texel for texel, or panels.
FIXED_SIZE = ("ImageOperatorScene", "PingPongScene", "AntialiasComparison")


def test_every_lecture_has_scenes() -> None:
    names = {cls.__name__ for cls in SCENES}
    assert {"LitScene", "ReflectionMap", "BumpSquareScene", "CubetScene",
            "AccumulationScene", "MandelbrotScene"} <= names


@pytest.mark.parametrize("cls", SCENES, ids=lambda cls: cls.__name__)
def test_the_cpu_twin_has_one_name(cls: type[Scene]) -> None:
    assert not [name for name in OLD_TWIN_NAMES if hasattr(cls, name)]


@pytest.mark.parametrize("cls", SCENES, ids=lambda cls: cls.__name__)
def test_size_is_a_constructor_argument(cls: type[Scene]) -> None:
    if cls.__name__ in FIXED_SIZE:
        scene = cls()
        assert cls(size=scene.size).size == scene.size
        with pytest.raises(ValueError, match="size must be the"):
            cls(size=(scene.size[0] + 1, scene.size[1]))
        return
    scene = cls(size=(48, 32))
    assert scene.size == (48, 32) and cls.size != (48, 32)
    assert cls().size == cls.size                     # the class keeps its default


def test_a_bad_size_is_a_clear_error() -> None:
    from labkit.render.basics import LitScene

    with pytest.raises(ValueError, match=r"size must be a pair \(width, height\); got 5"):
        LitScene(size=5)
    with pytest.raises(ValueError, match="width must be >= 1; got 0"):
        LitScene(size=(0, 10))


def _played(cls: type[Scene], draw: bool, **params: object) -> np.ndarray:
    """The twin after frames 0 → 10 → 25 were played, drawing each frame or not."""
    with cls(size=(96, 96), **params) as scene:
        for frame in (10, 25):
            scene.set(frame=frame)
            if draw:
                scene.render()
        return scene.cpu_render()


@pytest.mark.render
@pytest.mark.parametrize(("name", "params"), [
    ("ReflectionMap", {"axis": "y"}), ("BumpSquareScene", {}), ("CubetScene", {"axis": "z"})])
def test_played_frames_are_model_state_not_render_state(name: str, params: dict) -> None:
    cls = next(c for c in SCENES if c.__name__ == name)
    never_drawn = _played(cls, False, **params)
    drawn = _played(cls, True, **params)
    np.testing.assert_array_equal(never_drawn, drawn)
    with cls(size=(96, 96), **params) as still:
        assert not np.array_equal(still.cpu_render(), never_drawn)   # the frames did turn it
