"""The image lecture 4's GPU tests run their passes on."""

from __future__ import annotations

import numpy as np
import pytest
import skimage.data


@pytest.fixture(scope="module")
def camera() -> np.ndarray:
    """scikit-image's camera at 128², as floats in [0, 1]."""
    return skimage.data.camera()[::4, ::4] / 255.0            # 128², shipped sample
