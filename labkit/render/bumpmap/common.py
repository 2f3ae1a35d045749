"""What the bump-map scenes share: the bump shader on a square, and the turning light.

Every scene has the light, and the square scenes the lecture's camera and uniforms.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from labkit.bumpmap.square import (
    KD,
    RADIANS_PER_FRAME,
    SQUARE_FRAME,
    light_position,
)
from labkit.render.controls import Control, Play, Slider
from labkit.render.effects import read_shader
from labkit.render.scene import Scene

__all__: list[str] = []

_DIFFERENCES = (("forward (bumpMap.js)", "forward"), ("backward (slides)", "backward"),
                ("central", "central"))
#: Where the two squares of a side-by-side scene sit, ∓ along the screen's x: 256 px of a
#: 1024-px-wide window whose half-height is 0.75, so each half is the lecture's view.
_SIDE = 0.75 * np.array([1.0, 0.0, -1.0]) / np.sqrt(2.0)


def _square_effect(actor: Any, normal_texture: Any, height_texture: Any = None) -> Any:
    """Our bump shader on a square; without heights the emboss branch reads a flat map."""
    from labkit.render.bumpmap.gpu import attach_bump_shader, grey_texture

    if height_texture is None:
        height_texture = grey_texture(np.zeros((2, 2)))
    return attach_bump_shader(actor, read_shader("bumpmap_square.frag"),
                              _square_uniforms(light_position(0.0)),
                              {"normalMap": normal_texture, "heightMap": height_texture})


def _square_uniforms(light: np.ndarray) -> dict[str, Any]:
    T, B, N = SQUARE_FRAME
    return dict(lightPositionMC=light, frameT=T, frameB=B, frameN=N, diffuseProduct=KD,
                ambientProduct=0.0, normalScale=1.0, embossMode=0, texelSize=1.0 / 256)


class _TurningLight(Scene):
    """Shared controls and the light angle: ``theta`` plus 0.01 rad a played frame."""

    lighting = None

    def _light_controls(self, theta: float = 0.0) -> list[Control]:
        return [Play("frame", 0, 100_000, 0, interval_ms=40, description="play"),
                Slider("theta", 0.0, 360.0, theta, step=0.5, description="light angle θ (°)")]

    def __init__(self, **params: Any) -> None:
        self._spin = 0.0  # radians the played frames have turned the light
        super().__init__(**params)

    def advance(self, before: dict[str, Any]) -> None:
        self._spin += RADIANS_PER_FRAME * max(0, int(self.params["frame"]) - int(before["frame"]))

    def _angle(self, theta: float, **_: Any) -> float:
        """Return the light's angle in radians: the slider plus the played frames' turn."""
        return float(np.radians(theta)) + self._spin
