"""labkit.render._cache: what lecture 1's and 2's scenes start from, made once and kept.

Kept arrays come back exactly as made, from memory and from disk (``LABKIT_CACHE``), and
the lectures' kept data equal what the lecture's own functions make; single arrays kept
on disk come back exactly, and no cache only means computing again.
"""

from __future__ import annotations

import numpy as np
import pytest


def test_kept_arrays_come_back_exactly_from_memory_and_from_disk(tmp_path, monkeypatch) -> None:
    from labkit.render import _cache

    monkeypatch.setenv("LABKIT_CACHE", str(tmp_path))
    monkeypatch.setattr(_cache, "_KEPT", {})
    calls = []

    def make() -> tuple[np.ndarray, np.ndarray]:
        calls.append(1)
        rng = np.random.default_rng(5)
        return rng.random((5, 7)), rng.integers(0, 255, (3, 4, 3), dtype=np.uint8)

    first = _cache.kept_arrays("test: kept pair", make, code=(make,))
    first[0][:] = -1  # a caller's write changes neither memory nor disk
    again = _cache.kept_arrays("test: kept pair", make, code=(make,))
    monkeypatch.setattr(_cache, "_KEPT", {})  # as a new process: from disk
    stored = _cache.kept_arrays("test: kept pair", make, code=(make,))
    assert len(calls) == 1 and [p.suffix for p in tmp_path.iterdir()] == [".npz"]
    for got in (again, stored):
        for a, b in zip(got, make(), strict=True):
            assert a.dtype == b.dtype and np.array_equal(a, b)


def test_kept_arrays_with_the_cache_off_keep_them_in_memory_only(tmp_path, monkeypatch) -> None:
    from labkit.render import _cache

    monkeypatch.setenv("LABKIT_CACHE", "off")
    monkeypatch.setenv("HOME", str(tmp_path))
    monkeypatch.setattr(_cache, "_KEPT", {})
    calls = []

    def make() -> tuple[np.ndarray]:
        calls.append(1)
        return (np.arange(3),)

    assert np.array_equal(_cache.kept_arrays("test: off", make)[0], np.arange(3))
    assert np.array_equal(_cache.kept_arrays("test: off", make)[0], np.arange(3))
    assert len(calls) == 1 and not any(tmp_path.rglob("*.np?"))


@pytest.mark.parametrize("warm", [False, True], ids=["made", "read back"])
def test_lecture_1s_kept_data_equal_what_the_lecture_makes(tmp_path, monkeypatch, warm) -> None:
    from labkit import envmap
    from labkit.envmap.textures import latlong_sky, room_faces
    from labkit.render import _cache
    from labkit.render.envmap import common, scenes

    monkeypatch.setenv("LABKIT_CACHE", str(tmp_path))
    monkeypatch.setattr(_cache, "_KEPT", {})
    if warm:
        common.environment_faces("room"), common.sphere_geometry(), scenes._sky()
        scenes._front_sphere_map()
        assert len(list(tmp_path.glob("*.npz"))) == 4
        monkeypatch.setattr(_cache, "_KEPT", {})
    pairs = [(common.environment_faces("room"), room_faces(128)),
             (scenes._sky(), latlong_sky(256)),
             (scenes._front_sphere_map(), scenes._sphere_map(room_faces(128), np.eye(4))),
             *zip(common.sphere_geometry(), envmap.tetrahedron_sphere(5), strict=True)]
    for kept, made in pairs:
        assert kept.dtype == made.dtype and np.array_equal(kept, made)


@pytest.mark.parametrize("warm", [False, True], ids=["made", "read back"])
def test_the_kept_orange_maps_equal_what_the_lecture_makes(tmp_path, monkeypatch, warm) -> None:
    from labkit import bumpmap
    from labkit.render import _cache
    from labkit.render.bumpmap import orange

    monkeypatch.setenv("LABKIT_CACHE", str(tmp_path))
    monkeypatch.setattr(_cache, "_KEPT", {})
    strength = orange._ORANGE_STRENGTH
    if warm:
        orange._orange_maps.__wrapped__(strength)
        assert len(list(tmp_path.glob("*.npz"))) == 1
        monkeypatch.setattr(_cache, "_KEPT", {})
    normals, encoded = orange._orange_maps.__wrapped__(strength)
    heights = bumpmap.orange_heights((256, 512), count=900, radius=0.055, seed=2)
    made = bumpmap.sphere_normal_map(heights, strength=strength)
    assert normals.dtype == made.dtype and np.array_equal(normals, made)
    assert np.array_equal(encoded, bumpmap.encode_normals(made))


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
