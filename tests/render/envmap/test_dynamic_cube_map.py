"""labkit.render.envmap.dynamic_cube_map: the captured map shows the balls the static one misses."""

from __future__ import annotations

import numpy as np
import pytest

from labkit import envmap
from labkit.render.envmap import (
    DynamicCubeMap,
)

pytestmark = pytest.mark.render


def agreement(a: np.ndarray, b: np.ndarray, tolerance: int = 8) -> float:
    return float((np.abs(a.astype(int) - b.astype(int)).max(axis=-1) <= tolerance).mean())


def test_dynamic_map_shows_the_balls():
    with DynamicCubeMap() as scene:
        static = scene.render(dynamic=False)
        dynamic = scene.render(dynamic=True)
        faces = scene.faces
        assert faces.shape == (6, 128, 128, 3)
        assert 0.9 < agreement(static, dynamic) < 0.995
        cross = envmap.cube_to_cross(faces, fill=255)
        assert cross.shape == (384, 512, 3)
