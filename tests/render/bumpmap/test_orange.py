"""labkit.render.bumpmap.orange: the bump map follows the light, the photo keeps its dimples."""

from __future__ import annotations

import numpy as np
import pytest

from labkit.render import bumpmap as scenes

pytestmark = pytest.mark.render


def test_orange_follows_the_light_the_photo_keeps_its_dimples() -> None:
    # The photo sphere sits 491 px to the right of the bump-mapped one.
    def pair(frame: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return frame[:, 20:500].astype(int), frame[:, 511:991].astype(int)

    with scenes.OrangeScene() as scene:
        front = scene.render(theta=0.0)
        side = scene.render(theta=90.0)
        rebaked = scene.render(baked_at=90.0)
    bumped, photo = pair(front)
    disc = bumped.min(-1) < 250
    # under the light it was taken in, the photo on a lit sphere is the bump-mapped orange
    assert (np.abs(bumped - photo).max(-1)[disc] <= 8).mean() > 0.9
    bumped, photo = pair(side)
    assert np.abs(pair(front)[0] - bumped).max(axis=-1).mean() > 10
    # light at +x: on both spheres the right side is lit, the terminator moved on both
    lit, dark = np.s_[200:312, 270:380], np.s_[200:312, 90:200]
    assert bumped[lit].mean() > 2 * bumped[dark].mean()
    assert photo[lit].mean() > 2 * photo[dark].mean()
    # ... but in the shadow the photo's dimples keep the light and shade of the photo
    assert photo[dark][..., 0].std() > 3 * bumped[dark][..., 0].std() + 1
    np.testing.assert_array_less(np.abs(pair(rebaked)[0] - pair(rebaked)[1]).max(-1)[disc]
                                 .mean(), 4)
