"""labkit.bumpmap.square: bumpMap.js's texture layout shades the raised square as a sunken one."""

from __future__ import annotations

import numpy as np

from labkit import bumpmap


def test_bumpmap_js_layout_shades_the_square_as_sunken() -> None:
    # bumpMap.js: normals[i][j] = (d_ij − d_(i+1)j, d_ij − d_i(j+1), 1), row i uploaded
    # with UNPACK_FLIP_Y (i = 0 at t = 1), texture s along +z and t along +x, frame
    # T = +x, B = N × T = −z. Our texel (row r along 1 − z, column c along x) therefore
    # reads its texel [255 − c, 255 − r]: the map of the *negated* heights.
    d = bumpmap.square_heights()
    coded = np.stack([d[:256, :256] - d[1:, :256], d[:256, :256] - d[:256, 1:],
                      np.ones((256, 256))], axis=-1)
    coded /= np.linalg.norm(coded, axis=-1, keepdims=True)
    r, c = np.mgrid[0:256, 0:256]
    sunken = bumpmap.height_to_normals(-d, difference="backward")[:256, :256]
    np.testing.assert_allclose(coded[255 - c, 255 - r], sunken)
