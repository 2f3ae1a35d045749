"""labkit.render.gallery: every figure registered once and named by lecture, blank figures
refused, an unknown name lists the figures."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from labkit.render import gallery

pytestmark = pytest.mark.render


def test_every_figure_is_registered_once_and_named_by_lecture() -> None:
    found = gallery.figures()
    assert "getting_started_scene.png" in found
    for name, fig in found.items():
        assert name.endswith(".png") and fig.lecture.isdigit() and len(fig.lecture) == 2


def test_every_figure_is_made_in_its_lectures_figures_module() -> None:
    for name, fig in gallery.figures().items():
        module = fig.make.__module__
        assert module.startswith("labkit.render.") and module.endswith(".figures"), (name, module)


def test_blank_figures_are_an_error() -> None:
    with pytest.raises(ValueError, match="is blank"):
        gallery._check_image("white.png", np.full((8, 8, 3), 255, np.uint8))
    with pytest.raises(ValueError, match=r"must be an \(H, W, 3\|4\) uint8 array"):
        gallery._check_image("float.png", np.zeros((8, 8, 3)))


def test_unknown_only_lists_figures(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match=r"getting_started_scene\.png"):
        gallery.render_gallery(tmp_path, only=["nope.png"], log=None)
