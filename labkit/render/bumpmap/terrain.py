"""bumpMap2: the lecture's second bump demo, terrain elevations as the heights."""

from __future__ import annotations

from typing import Any

import numpy as np

from labkit import bumpmap
from labkit.bumpmap.meshes import square_arrays
from labkit.bumpmap.square import EYE, FOCAL_POINT, HALF_HEIGHT, UP, light_position
from labkit.bumpmap.square import shade_square as _shade_square
from labkit.bumpmap.terrain import terrain_normal_map
from labkit.render.bumpmap.common import _square_effect, _TurningLight
from labkit.render.controls import Button, Control, Slider
from labkit.render.plotter import place_camera
from labkit.render.textures import texture

__all__ = ["EYE_PHI0", "EYE_THETA0", "TERRAIN_AMBIENT", "TerrainBumpScene"]

#: bumpMap2's ambient term, added to the diffuse grey.
TERRAIN_AMBIENT = 0.2
_OFFSET = np.subtract(EYE, FOCAL_POINT)
_RADIUS = float(np.linalg.norm(_OFFSET))
#: The lecture's view, (2, 2, 2) looking at (0.5, 0, 0.5), as the orbit's angles.
EYE_THETA0 = float(np.degrees(np.arctan2(_OFFSET[0], _OFFSET[2])))
EYE_PHI0 = float(np.degrees(np.arcsin(_OFFSET[1] / _RADIUS)))


def _nudge(step: float) -> Any:
    return lambda value: value + step


class TerrainBumpScene(_TurningLight):
    """``bumpMap2``: the lecture's square with terrain elevations as heights.

    The same single polygon, tangent frame and per-fragment diffuse as ``bumpMap``
    (:class:`BumpSquareScene`), the heights an island's elevations
    (:func:`labkit.bumpmap.terrain_heights`), an ambient term of 0.2, and the eye moved
    round the square by θ/φ buttons (5° a press). Parameters: ``theta`` (the light's
    angle, degrees), ``frame`` (the play control), ``eye_theta`` (azimuth about the
    square's normal, from +z) and ``eye_phi`` (elevation above the square). Diffuse
    light does not depend on the eye, so every texel keeps its grey as the eye moves:
    :meth:`cpu_render` is the frame at the lecture's view.
    """

    def controls(self) -> list[Control]:
        """Return the turning light, the eye's two angles and their ±5° buttons."""
        return [*self._light_controls(theta=60.0),
                Slider("eye_theta", -180.0, 180.0, round(EYE_THETA0, 1), step=0.5,
                       description="eye θ (°)"),
                Slider("eye_phi", 5.0, 90.0, round(EYE_PHI0, 1), step=0.5, description="eye φ (°)"),
                Button("θ +5°", "eye_theta", _nudge(5.0)),
                Button("θ −5°", "eye_theta", _nudge(-5.0)),
                Button("φ +5°", "eye_phi", _nudge(5.0)),
                Button("φ −5°", "eye_phi", _nudge(-5.0))]

    def eye(self) -> np.ndarray:
        """Return the eye's position for the current ``eye_theta`` and ``eye_phi``."""
        theta, phi = np.radians(self.params["eye_theta"]), np.radians(self.params["eye_phi"])
        direction = np.array([np.cos(phi) * np.sin(theta), np.sin(phi),
                              np.cos(phi) * np.cos(theta)])
        return np.asarray(FOCAL_POINT) + _RADIUS * direction

    def build(self, plotter: Any) -> None:
        """Add the square with the terrain's normal map and bumpMap2's ambient term."""
        from labkit.render.bumpmap.gpu import triangle_mesh

        actor = plotter.add_mesh(triangle_mesh(square_arrays()), color="white")
        self.effect = _square_effect(actor, texture(terrain_normal_map(), origin="lower"))
        self.effect.set_uniforms(ambientProduct=TERRAIN_AMBIENT)

    def update(self, *, theta: float, **_: Any) -> None:
        """Move the light, and the camera to the eye's angles."""
        self.light = light_position(self._angle(theta))
        self.effect.set_uniforms(lightPositionMC=self.light)
        far = 5.5 + _RADIUS
        # looking straight down, the lecture's up (+y) is the view direction: use −z
        up = UP if self.params["eye_phi"] < 89.0 else (0.0, 0.0, -1.0)
        place_camera(self.plotter, self.eye(), FOCAL_POINT, up, ortho=HALF_HEIGHT,
                     clipping=(0.01, far))

    def cpu_render(self, **changes: Any) -> np.ndarray:
        """Return the frame at the lecture's view for the current light, in numpy.

        The view is the lecture's eye (2, 2, 2); the frame ``(H, W, 3)`` uint8.
        """
        self.set(**changes)
        angle = self._angle(**self.params)
        return _shade_square(terrain_normal_map(), light_position(angle), size=self.size[1],
                             ambient=TERRAIN_AMBIENT)

    def texel_grey(self, s: float, t: float) -> int:
        """Return the grey (0..255) of the texel at (s, t) for the current light.

        Every view shows that grey there, wherever the eye is: diffuse light does not
        depend on it.
        """
        angle = self._angle(**self.params)
        normals = bumpmap.decode_normals(terrain_normal_map())
        row, col = min(int(t * 256), 255), min(int(s * 256), 255)
        point = np.array([s, 0.0, 1.0 - t])
        from labkit.bumpmap.square import KD, SQUARE_FRAME

        L = SQUARE_FRAME @ (light_position(angle) - point)
        grey = TERRAIN_AMBIENT + bumpmap.diffuse_tangent_space(normals[row, col], L, kd=KD)
        return int(np.round(255 * min(float(grey), 1.0)))
