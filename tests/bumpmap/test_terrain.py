"""labkit.bumpmap.terrain: the terrain's heights are an island."""

from __future__ import annotations

import pytest

from labkit import bumpmap


def test_terrain_heights_are_an_island() -> None:
    d = bumpmap.terrain_heights(129, relief=10.0)
    assert d.shape == (129, 129) and d.max() == 10.0 and d.min() == 0.0
    assert d[0].max() == 0.0 and d[64, 64] > 0, "sea at the border, land in the middle"
    with pytest.raises(ValueError, match="relief must be > 0"):
        bumpmap.terrain_heights(relief=0.0)
