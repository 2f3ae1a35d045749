"""labkit gallery: it writes non-blank PNGs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from labkit.cli import main

pytestmark = pytest.mark.render


def test_gallery_writes_non_blank_pngs(tmp_path: Path) -> None:
    from PIL import Image

    assert main(["gallery", str(tmp_path), "--only", "00"]) == 0
    image = np.asarray(Image.open(tmp_path / "getting_started_scene.png"))
    assert image.shape == (512, 512, 3) and image.std() > 10
