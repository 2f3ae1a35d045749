"""labkit.render.bumpmap.photo: the maps kept on disk are the ones the lecture makes."""

from __future__ import annotations

import numpy as np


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
