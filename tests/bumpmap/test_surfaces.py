"""labkit.bumpmap.surfaces: Blinn's perturbed normal, the tangent frame, the sphere's
normal map and the orange's dimples."""

from __future__ import annotations

import numpy as np
import pytest

from labkit import bumpmap


def test_perturbed_normal_of_the_plane_and_the_slides_sign() -> None:
    n = bumpmap.perturb_normal([1, 0, 0], [0, 1, 0], 0.4, -0.25)
    np.testing.assert_allclose(n, np.array([-0.4, 0.25, 1]) / np.linalg.norm([-0.4, 0.25, 1]))
    # the slide's version, d_v (n × p_u), tilts the wrong way in v
    slide = np.array([0, 0, 1]) + 0.4 * np.cross([0, 0, 1], [0, 1, 0]) \
        - 0.25 * np.cross([0, 0, 1], [1, 0, 0])
    assert np.sign(slide[1]) != np.sign(n[1])


def test_perturbed_normal_matches_the_displaced_surface() -> None:
    # a sphere with a small displacement: compare with the normal of p + d n by finite
    # differences; the dropped d·n_u terms are O(d), so use a tiny amplitude
    amplitude = 1e-4

    def displaced(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        p, _, _ = bumpmap.sphere_patch(u, v)
        d = amplitude * np.sin(40 * u) * np.cos(30 * v)
        return p * (1 + d)[..., None]

    u, v, h = 0.7, 0.3, 1e-6
    p_u_true = (displaced(u + h, v) - displaced(u - h, v)) / (2 * h)
    p_v_true = (displaced(u, v + h) - displaced(u, v - h)) / (2 * h)
    truth = np.cross(p_u_true, p_v_true)
    truth /= np.linalg.norm(truth)
    _, p_u, p_v = bumpmap.sphere_patch(u, v)
    d_u = amplitude * 40 * np.cos(40 * u) * np.cos(30 * v)
    d_v = -amplitude * 30 * np.sin(40 * u) * np.sin(30 * v)
    np.testing.assert_allclose(bumpmap.perturb_normal(p_u, p_v, d_u, d_v), truth, atol=2e-4)


def test_perturbed_normal_broadcasts_and_rejects_parallel() -> None:
    p_u = np.tile([1.0, 0, 0], (4, 5, 1))
    out = bumpmap.perturb_normal(p_u, [0, 1.0, 0], np.zeros((4, 5)), 0.0)
    assert out.shape == (4, 5, 3)
    with pytest.raises(ValueError, match="parallel"):
        bumpmap.perturb_normal([1, 0, 0], [-2, 0, 0], 0, 0)
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\)"):
        bumpmap.perturb_normal([1, 0], [0, 1], 0, 0)


def test_tangent_frame_is_right_handed_and_orthonormal() -> None:
    _, p_u, p_v = bumpmap.sphere_patch(np.linspace(0, 6, 7), np.linspace(-1.2, 1.2, 7))
    frame = bumpmap.tangent_frame(p_u, p_v)
    np.testing.assert_allclose(frame @ np.swapaxes(frame, -1, -2),
                               np.broadcast_to(np.eye(3), frame.shape), atol=1e-12)
    np.testing.assert_allclose(np.cross(frame[:, 0], frame[:, 1]), frame[:, 2], atol=1e-12)


def test_sphere_normal_map_flat_and_dimpled() -> None:
    flat = bumpmap.sphere_normal_map(np.zeros((16, 32)))
    np.testing.assert_allclose(flat, np.broadcast_to([0, 0, 1.0], flat.shape), atol=1e-12)
    d = bumpmap.orange_heights((64, 128), count=40, radius=0.2, seed=3)
    n = bumpmap.sphere_normal_map(d, strength=0.05)
    np.testing.assert_allclose(np.linalg.norm(n, axis=-1), 1.0)
    assert n[..., 2].min() < 0.99 and d.min() < -0.9 and d.max() == 0.0


def test_orange_dimples_are_round_on_the_sphere() -> None:
    d = bumpmap.orange_heights((128, 256), count=1, radius=0.3, seed=5)
    u, v = np.meshgrid(2 * np.pi * (np.arange(256) + 0.5) / 256,
                       np.pi * ((np.arange(128) + 0.5) / 128 - 0.5))
    p, _, _ = bumpmap.sphere_patch(u, v)
    deepest = p[np.unravel_index(np.argmin(d), d.shape)]
    angle = np.arccos(np.clip(p @ deepest, -1, 1))
    assert np.all(d[angle > 0.31] == 0) and np.all(d[angle < 0.25] < 0)
