"""labkit.render.blending.gpu: weighted blended OIT on the GPU against its numpy twin."""

from __future__ import annotations

import numpy as np
import pytest

pytestmark = pytest.mark.render


@pytest.mark.parametrize(("geometry", "opaque_core"), [("two quads", False), ("cube", True),
                                                       ("cube", False)])
def test_weighted_blended_oit_on_the_gpu_matches_its_numpy_twin(pixels_close, translucency,
                                                                geometry: str,
                                                                opaque_core: bool) -> None:
    image = translucency.render(method="weighted blended OIT", geometry=geometry,
                                opaque_core=opaque_core, theta_x=45, theta_y=45, theta_z=45)
    assert pixels_close(image, translucency.cpu_render(mode="weighted blended OIT"), tol=2) > 0.995
    if geometry == "two quads":
        # blue (nearer, weight 0.5·3000·(1 − 0.467)³) and red (depth 0.533): the average
        # leans to blue but keeps more red than *over* does
        np.testing.assert_allclose(image[image.shape[0] // 2, image.shape[1] // 2],
                                   [140, 64, 178], atol=1)


def test_weighted_blended_oit_is_closer_than_vtks_average_but_not_exact(translucency) -> None:
    errors = {}
    for method in ("VTK default (OIT)", "weighted blended OIT", "depth peeling"):
        image = translucency.render(method=method, geometry="cube", opaque_core=True,
                                    theta_x=30, theta_y=50, theta_z=20)
        errors[method] = np.abs(image.astype(int) - translucency.cpu_render()).max(-1).mean()
    assert errors["depth peeling"] < 1.0 < errors["weighted blended OIT"]
    assert errors["weighted blended OIT"] < 0.6 * errors["VTK default (OIT)"]
    translucency.set(method="sorted")
