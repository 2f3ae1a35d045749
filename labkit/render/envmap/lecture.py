"""The lecture's four reference demos as scenes, with the demos' own parameters (sizes,
clear colours, projections, eyes, spin rates), each given in its class's docstring."""

from __future__ import annotations

from typing import Any

import numpy as np

from labkit import envmap
from labkit.render.controls import Button, Control, Dropdown, Play, Slider, Toggle
from labkit.render.envmap.base import (
    ENVIRONMENTS,
    MirrorScene,
    lecture_toggles,
    orbit_eye,
)

__all__ = ["ReflectingCube", "ReflectingSphere", "ReflectionMap", "ReflectionMap2"]


def _nudge(step: float) -> Any:
    """The lecture's ±5° buttons: each press moves its slider by `step` degrees."""
    return lambda value: value + step


class ReflectionMap(MirrorScene):
    """``reflectionMap``: a cube (corners ±0.5, flat normals) turning in the six-colour
    room, 512², white clear, ``ortho(-2, 2, -2, 2, -10, 10)``, eye (0, 0, 1).

    Parameters: ``theta_x``, ``theta_y``, ``theta_z`` (degrees, added to the spin),
    ``axis`` and ``rotating`` (the Rotate X/Y/Z and Toggle Rotation buttons: while
    rotating, the chosen axis turns 2° a frame of the Play control), ``frame``,
    ``eye_space``, ``as_coded``, ``environment``.
    """

    mesh = "cube"
    eye = (0.0, 0.0, 1.0)

    def controls(self) -> list[Control]:
        return [
            Slider("theta_x", -180, 180, 0, step=1, description="θx (°)"),
            Slider("theta_y", -180, 180, 0, step=1, description="θy (°)"),
            Slider("theta_z", -180, 180, 0, step=1, description="θz (°)"),
            Dropdown("axis", ("x", "y", "z"), "x", "spin axis"),
            Toggle("rotating", True, "rotating (2° a frame while playing)"),
            Play("frame", 0, 100_000, 0, interval_ms=50),
            *lecture_toggles(),
            Dropdown("environment", ENVIRONMENTS, "six colours", "environment"),
            Button("Rotate X", "axis", "x"), Button("Rotate Y", "axis", "y"),
            Button("Rotate Z", "axis", "z"), Button("Toggle Rotation", "rotating"),
        ]

    def __init__(self, **params: Any) -> None:
        self._spin = np.zeros(3)  # degrees the played frames have turned each axis
        super().__init__(**params)

    def advance(self, before: dict[str, Any]) -> None:
        p = self.params
        played = int(p["frame"]) - int(before["frame"])
        if p["rotating"] and played > 0:
            self._spin["xyz".index(p["axis"])] += 2.0 * played

    def angles(self, *, theta_x: float, theta_y: float, theta_z: float, **_: Any
               ) -> np.ndarray:
        """θ = the sliders + the spin the played frames added."""
        return np.array([theta_x, theta_y, theta_z], dtype=float) + self._spin

    def update(self, *, eye_space: bool, as_coded: bool, environment: str,
               **params: Any) -> None:
        self.set_environment(environment)
        self.set_model(envmap.rotation_xyz(self.angles(**params)), as_coded=as_coded)
        self.look(*self.camera(**params), eye_space=eye_space)

    def reference(self, **changes: Any) -> np.ndarray:
        """The frame computed on the CPU with :func:`labkit.envmap.software_reflection`."""
        self.set(**changes)
        model = envmap.rotation_xyz(self.angles(**self.params))
        return self.mirror_reference(model=model, normal_matrix=model.T
                                     if self.params["as_coded"] else None)


class ReflectionMap2(ReflectionMap):
    """``reflectionMap2``: the same on a sphere (a tetrahedron subdivided 5 times), eye
    (0, 0, 2). A turning sphere looks the same — unless the normals are turned the
    wrong way ("as coded")."""

    mesh = "sphere"
    eye = (0.0, 0.0, 2.0)


class ReflectingCube(MirrorScene):
    """``reflectingCube``: a static cube, the eye orbiting at radius 3.

    Parameters: ``theta`` (from +z) and ``phi`` (around z) in degrees, the eye at
    ``3(sin θ cos φ, sin θ sin φ, cos θ)``; the ±5° buttons of the lecture add to them.
    With ``eye_space`` on, the map turns with the viewer, as the lecture's code does.
    """

    mesh = "cube"
    radius = 3.0
    orbit_params = ("theta", "phi")  # a drag on the picture moves the eye, as θ/φ do

    def controls(self) -> list[Control]:
        return [
            Slider("theta", -180, 180, 30, step=1, description="θ (°)"),
            Slider("phi", -180, 180, 30, step=1, description="φ (°)"),
            *self.surface_controls(),
            *lecture_toggles(),
            Dropdown("environment", ENVIRONMENTS, "six colours", "environment"),
            *(Button(f"{symbol} {sign}5°", name, _nudge(step))
              for symbol, name in (("θ", "theta"), ("φ", "phi"))
              for sign, step in (("+", 5), ("−", -5))),
        ]

    def surface_controls(self) -> list[Control]:
        """Controls of the mirror's material (none: a perfect mirror)."""
        return []

    def camera(self, *, theta: float, phi: float, **_: Any
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        eye, up = orbit_eye(self.radius, theta, phi)
        return eye, np.zeros(3), up

    def update(self, *, eye_space: bool, as_coded: bool, environment: str,
               **params: Any) -> None:
        self.set_environment(environment)
        self.set_model(np.eye(3), as_coded=as_coded)
        self.look(*self.camera(**params), eye_space=eye_space)

    def reference(self, **changes: Any) -> np.ndarray:
        """The frame computed on the CPU with :func:`labkit.envmap.software_reflection`."""
        self.set(**changes)
        return self.mirror_reference()


class ReflectingSphere(ReflectingCube):
    """``reflectingSphere``: Blinn–Phong times the cube-map colour on a sphere.

    The light is the lecture's (1, 1, 1, 0), a direction fixed to the eye; ambient
    0.2·(1, 0, 1), diffuse (1, 0.8, 0), specular white, shininess 20 (a slider).
    """

    mesh = "sphere"
    mirror_mode = "phong"

    def surface_controls(self) -> list[Control]:
        return [Slider("shininess", 1, 200, 20, step=1, description="shininess")]

    def update(self, *, shininess: float, **params: Any) -> None:
        super().update(**params)
        # The light direction is given in eye coordinates; the shader works in world ones.
        light = self.view_matrix[:3, :3].T @ np.array([1.0, 1.0, 1.0])
        self.mirror.set(light=tuple(light), shininess=float(shininess))

    def reference(self, **changes: Any) -> np.ndarray:
        raise NotImplementedError("the Blinn–Phong sphere has no CPU twin; "
                                  "ReflectingCube's reference() is the pure mirror")
