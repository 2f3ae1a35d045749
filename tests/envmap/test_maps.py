"""labkit.envmap.maps: the cube cross, sphere and latitude-longitude maps."""

from __future__ import annotations

import numpy as np
import pytest

from labkit import envmap as E

rng = np.random.default_rng(1)


def unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _numbered(n):
    """Six n×n faces whose texel (f, j, i) holds (f, j, i)."""
    f, j, i = np.meshgrid(np.arange(6), np.arange(n), np.arange(n), indexing="ij")
    return np.stack([f, j, i], -1).astype(float)


def test_cross_roundtrip_and_layout():
    faces = _numbered(3)
    cross = E.cube_to_cross(faces, fill=-1)
    assert cross.shape == (9, 12, 3)
    assert np.array_equal(E.cross_to_cube(cross), faces)
    assert cross[4, 4, 0] == 4 and cross[1, 4, 0] == 2 and cross[7, 4, 0] == 3
    assert cross[4, 1, 0] == 1 and cross[4, 7, 0] == 0 and cross[4, 10, 0] == 5
    assert cross[0, 0, 0] == -1
    with pytest.raises(ValueError, match=r"cross must have shape \(3n, 4n"):
        E.cross_to_cube(np.zeros((4, 4, 3)))


def test_cross_is_seamless():
    """Across each internal edge of the cross the directions of the texels meet."""
    n = 8
    centres = (np.arange(n) + 0.5) / n
    t, s = np.meshgrid(centres, centres, indexing="ij")
    directions = unit(E.cube_face_direction(np.arange(6)[:, None, None], s, t))
    cross = E.cube_to_cross(directions)
    for row in (n - 1, 2 * n - 1):            # +y|+z and +z|-y
        assert np.all(np.sum(cross[row, n:2 * n] * cross[row + 1, n:2 * n], -1) > 0.95)
    for column in (n - 1, 2 * n - 1, 3 * n - 1):
        assert np.all(np.sum(cross[n:2 * n, column] * cross[n:2 * n, column + 1], -1) > 0.95)


# -- sphere and lat-long maps ------------------------------------------------------------
def test_sphere_map_uv_formula():
    R = unit(rng.normal(size=(100, 3)))
    s, t = E.sphere_map_uv(R)
    m = 2 * np.sqrt(R[:, 0] ** 2 + R[:, 1] ** 2 + (R[:, 2] + 1) ** 2)
    assert np.allclose(s, R[:, 0] / m + 0.5) and np.allclose(t, R[:, 1] / m + 0.5)
    assert np.all((s - 0.5) ** 2 + (t - 0.5) ** 2 <= 0.25 + 1e-12)
    assert [float(v) for v in E.sphere_map_uv([0, 0, -1])] == [1.0, 0.5]
    assert np.allclose(unit(E.sphere_map_direction(s, t)), R)
    assert np.all(np.isnan(E.sphere_map_direction(0.0, 0.0)))


def test_latlong_roundtrip_and_orientation():
    R = unit(rng.normal(size=(100, 3)))
    u, v = E.latlong_uv(R)
    assert np.allclose(E.latlong_direction(u, v), R)
    assert np.allclose(E.latlong_uv([0, 1, 0])[1], 0.0)
    assert np.allclose(E.latlong_uv([0, 0, -1]), (0.5, 0.5))


def test_cube_latlong_roundtrip():
    faces = E.latlong_to_cube(np.linspace(0, 1, 32)[:, None] * np.ones((32, 64)), 16)
    back = E.cube_to_latlong(faces, 32)
    assert back.shape == (32, 64, 1)
    assert np.abs(back[4:-4, :, 0] - np.linspace(0, 1, 32)[4:-4, None]).max() < 0.05
