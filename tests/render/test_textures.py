"""labkit.render.textures, checked by pixels: where row 0 goes, and that edges clamp."""

from __future__ import annotations

import numpy as np
import pytest

from labkit.render.textures import cube_texture, texture

RED, GREEN, BLUE, WHITE = (255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 255)


def _draw(sampler, s_range=(0.0, 1.0), t_range=(0.0, 1.0), size=(96, 96)) -> np.ndarray:
    """A window-filling quad whose corners carry the texture coordinates given."""
    from labkit.render.meshes import polydata
    from labkit.render.plotter import grab, make_plotter, place_camera

    (s0, s1), (t0, t1) = s_range, t_range
    quad = polydata([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], [[0, 1, 2, 3]],
                    tcoords=[[s0, t0], [s1, t0], [s1, t1], [s0, t1]])
    plotter = make_plotter(size, background="black", lighting=None)
    try:
        actor = plotter.add_mesh(quad, color="white", lighting=False)
        actor.SetTexture(sampler)
        place_camera(plotter, (0.0, 0.0, 5.0), ortho=1.0, clipping=(1.0, 10.0))
        return grab(plotter)
    finally:
        plotter.close()


pytestmark = pytest.mark.render


@pytest.mark.parametrize(("origin", "bottom", "top"), [("lower", RED, BLUE),
                                                       ("upper", BLUE, RED)])
def test_origin_says_where_row_0_goes(origin, bottom, top) -> None:
    rows = np.array([[RED, RED], [BLUE, BLUE]], np.uint8)       # row 0 red
    image = _draw(texture(rows, origin=origin))
    assert image[-10, 48].tolist() == list(bottom)               # grab's last row: bottom
    assert image[10, 48].tolist() == list(top)


@pytest.mark.parametrize("interpolate", [False, True])
def test_coordinates_past_the_edge_clamp(interpolate: bool) -> None:
    # s runs from -1 to 2 across the window: its left and right thirds lie outside the
    # texture and must show the edge texels, whatever the filtering.
    halves = np.array([[RED, BLUE]], np.uint8)
    image = _draw(texture(halves, origin="lower", interpolate=interpolate), s_range=(-1, 2))
    row = image[48]
    assert all(row[i].tolist() == list(RED) for i in (2, 16, 30))
    assert all(row[i].tolist() == list(BLUE) for i in (66, 80, 93))


def test_repeat_wraps_instead() -> None:
    halves = np.array([[RED, BLUE]], np.uint8)
    image = _draw(texture(halves, origin="lower", repeat=True), s_range=(-1, 2))
    row = image[48]
    # s in [-1, 0) is the texture again: red then blue
    assert row[8].tolist() == list(RED) and row[24].tolist() == list(BLUE)
    assert row[72].tolist() == list(RED) and row[88].tolist() == list(BLUE)


def test_float_texels_reach_the_shader() -> None:
    grey = np.full((2, 2, 3), 0.5, np.float32)
    image = _draw(texture(grey, origin="lower"))
    assert np.all(np.abs(image[48, 48].astype(int) - 128) <= 1)


def test_bad_arrays_are_clear_errors() -> None:
    with pytest.raises(ValueError, match="origin must be one of 'lower', 'upper'"):
        texture(np.zeros((2, 2, 3), np.uint8), origin="top")
    with pytest.raises(ValueError, match=r"array must be uint8 or float; got int64"):
        texture(np.zeros((2, 2, 3), np.int64), origin="lower")
    with pytest.raises(ValueError, match="a float array must have 3 or 4 channels; got 1"):
        texture(np.zeros((2, 2)), origin="lower")
    with pytest.raises(ValueError, match=r"1 ≤ C ≤ 4; got shape \(2, 2, 5\)"):
        texture(np.zeros((2, 2, 5), np.uint8), origin="lower")
    with pytest.raises(ValueError, match="finite"):
        texture(np.full((2, 2, 3), np.nan), origin="lower")
    with pytest.raises(ValueError, match="faces must hold 6 faces"):
        cube_texture([np.zeros((2, 2, 3), np.uint8)] * 5)
    with pytest.raises(ValueError, match="faces must be uint8 RGB or RGBA"):
        cube_texture(np.zeros((6, 2, 2, 3)))
    with pytest.raises(ValueError, match="six square faces of one size; face 5"):
        cube_texture([np.zeros((2, 2, 3), np.uint8)] * 5 + [np.zeros((4, 4, 3), np.uint8)])


def test_cube_faces_go_where_gl_puts_them() -> None:
    # Seen from the centre looking down -z, a cube map shows face 5 (-z); its row 0 is
    # t = 0, which the GL table puts at the top of the -z face (tc = -ry).
    from labkit.render.envmap.gpu import add_skybox
    from labkit.render.plotter import grab, make_plotter, place_camera

    faces = np.zeros((6, 2, 2, 3), np.uint8)
    faces[5, 0] = GREEN
    faces[5, 1] = WHITE
    plotter = make_plotter((64, 64), background="black")  # the shader needs normalMC
    try:
        add_skybox(plotter, cube_texture(faces))
        place_camera(plotter, (0.0, 0.0, 0.0), (0.0, 0.0, -1.0), view_angle=60.0,
                     clipping=(0.1, 100.0))
        image = grab(plotter)
    finally:
        plotter.close()
    assert image[8, 32].tolist() == list(GREEN)
    assert image[-8, 32].tolist() == list(WHITE)
