"""labkit.render.blending.fog: the shader's fog against numpy's on the depth buffer."""

from __future__ import annotations

import numpy as np
import pytest

pytestmark = pytest.mark.render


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
def test_shader_fog_matches_numpy_fog_on_the_depth_buffer(pixels_close, fog, mode: str,
                                                           settings: dict) -> None:
    image = fog.render(fog=True, mode=mode, **settings)
    numpy_fog = fog.cpu_render()
    distance = fog.eye_distance()
    assert np.nanmin(distance) > 2 and np.nanmax(distance) > 30
    assert pixels_close(image, numpy_fog, tol=2) > 0.995
    plain = fog.render(fog=False)
    assert 1 - pixels_close(image, plain, tol=8) > 0.3   # the fog does show


def test_fog_bad_input(fog) -> None:
    with pytest.raises(ValueError, match="start and end must differ"):
        fog.render(mode="linear", start=5.0, end=5.0)
    with pytest.raises(ValueError, match="mode must be one of 'linear'"):
        fog.render(mode="haze", start=4.0, end=24.0)
    fog.set(mode="linear")
