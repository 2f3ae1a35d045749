"""Lecture 0's gallery figure: the getting-started scene as the notebook first shows it."""

from __future__ import annotations

import numpy as np

from labkit.render.basics.scenes import LitScene
from labkit.render.gallery import figure

__all__: list[str] = []


@figure("getting_started_scene.png", lecture="00",
        description="the 00 notebook's lit scene at its default sliders")
def _getting_started_scene() -> np.ndarray:
    with LitScene() as scene:
        return scene.render()
