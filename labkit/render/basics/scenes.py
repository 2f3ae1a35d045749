"""The scene of ``00_getting_started``: a lit, rotatable object under a moving light."""

from __future__ import annotations

from typing import Any

import numpy as np

from labkit.render.controls import Button, Control, Play, Slider, Toggle
from labkit.render.plotter import place_camera
from labkit.render.scene import Scene

__all__ = ["LitScene"]


class LitScene(Scene):
    """A cube and a sphere lit by one white light, seen through a perspective camera.

    Parameters: ``rotation`` (degrees about the vertical axis), ``light_angle``
    (degrees of the light around the scene), ``spinning`` and ``frame`` (the play
    control turns the objects 2° a frame while spinning).
    """

    def __init__(self, **params: Any) -> None:
        self._spin = 0.0  # degrees the played frames have turned the objects
        super().__init__(**params)

    def advance(self, before: dict[str, Any]) -> None:
        """Turn the objects 2° for every frame played while spinning."""
        if self.params["spinning"]:
            self._spin += 2.0 * max(0, int(self.params["frame"]) - int(before["frame"]))

    def controls(self) -> list[Control]:
        """Offer the rotation and light sliders, the spin toggle, its button and a play control."""
        return [
            Slider("rotation", 0, 360, 30, step=1, description="rotation (°)"),
            Slider("light_angle", -180, 180, 45, step=1, description="light angle (°)"),
            Toggle("spinning", False, description="spin while playing"),
            Play("frame", 0, 10_000, 0, interval_ms=60),
            Button("Toggle spinning", "spinning"),
        ]

    def build(self, plotter: Any) -> None:
        """Add the light, the cube and the sphere, each about its own centre, and the camera."""
        import pyvista as pv

        plotter.remove_all_lights()
        self.light = pv.Light(light_type="scene light", intensity=1.0)
        plotter.add_light(self.light)
        self.cube = plotter.add_mesh(pv.Cube(x_length=0.9, y_length=0.9, z_length=0.9),
                                     color=(0.9, 0.45, 0.2), ambient=0.15, diffuse=0.85)
        self.sphere = plotter.add_mesh(pv.Sphere(radius=0.55,
                                                 theta_resolution=48, phi_resolution=48),
                                       color=(0.25, 0.5, 0.9), ambient=0.15, diffuse=0.7,
                                       specular=0.4, specular_power=30, smooth_shading=True)
        # Each object turns about its own centre: the meshes sit at the origin and the
        # actors are moved into place.
        self.cube.position = (-0.85, 0.0, 0.0)
        self.sphere.position = (0.85, 0.0, 0.0)
        place_camera(plotter, (0.0, 2.0, 5.5), view_angle=35.0)

    def update(self, *, rotation: float, light_angle: float, **_: Any) -> None:
        """Turn both objects and move the light around the scene."""
        angle = rotation + self._spin
        self.cube.orientation = (0.0, angle, 0.0)
        self.sphere.orientation = (0.0, angle, 0.0)
        theta = np.radians(light_angle)
        self.light.position = (4.0 * np.sin(theta), 3.0, 4.0 * np.cos(theta))
        self.light.focal_point = (0.0, 0.0, 0.0)

