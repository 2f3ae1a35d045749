"""labkit.render.envmap.capture: six 90° cameras capture the room's cube map."""

from __future__ import annotations

import numpy as np
import pytest

pytestmark = pytest.mark.render


def agreement(a: np.ndarray, b: np.ndarray, tolerance: int = 8) -> float:
    return float((np.abs(a.astype(int) - b.astype(int)).max(axis=-1) <= tolerance).mean())


def test_capture_of_a_static_room_is_the_room_map():
    from labkit.envmap.textures import room_faces
    from labkit.render.envmap import gpu as envmap_gl
    from labkit.render.envmap.capture import capture_cube
    from labkit.render.plotter import make_plotter
    from labkit.render.textures import cube_texture

    faces = room_faces(128)
    plotter = make_plotter((128, 128))
    try:
        sky = envmap_gl.add_skybox(plotter, cube_texture(faces))
        captured = capture_cube(plotter, shaded=(sky,))
    finally:
        plotter.close()
    assert captured.shape == faces.shape
    for face in range(6):
        assert agreement(captured[face], faces[face]) >= 0.97, face
