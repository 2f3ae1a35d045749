"""Fog by our own fragment shader on a row of cubes, checked against numpy fog."""

from __future__ import annotations

from typing import Any

import numpy as np

from labkit.blending import FOG_MODES, apply_fog
from labkit.render.controls import Control, Dropdown, Slider, Toggle
from labkit.render.plotter import place_camera
from labkit.render.scene import Scene

__all__ = ["FOG_COLOR", "FogScene"]

#: The fog colour, also the background, so that far geometry fades into it.
FOG_COLOR = (0.78, 0.82, 0.88)
_CUBE_COLORS = ((0.85, 0.2, 0.15), (0.95, 0.6, 0.1), (0.9, 0.85, 0.2), (0.3, 0.75, 0.25),
                (0.15, 0.6, 0.8), (0.3, 0.3, 0.85), (0.65, 0.3, 0.8), (0.85, 0.35, 0.6))


class FogScene(Scene):
    """Eight cubes in a row receding from the eye, fogged in the fragment shader.

    Parameters: ``fog`` (on/off), ``mode`` ("linear", "exp", "exp2"), ``start``,
    ``end`` (linear fog, eye distances) and ``density`` (the exponential modes). The
    shader computes ``f`` from the eye-plane distance ``−z_eye`` exactly as
    :func:`labkit.blending.fog_factor` and outputs ``f·C + (1 − f)·C_fog``.
    """

    background = FOG_COLOR
    lighting = "three lights"   # cheaper per fragment than the light kit's five lights

    def controls(self) -> list[Control]:
        """Offer the fog toggle, its mode and its start, end and density."""
        return [
            Toggle("fog", True, description="fog"),
            Dropdown("mode", FOG_MODES, "linear", description="mode"),
            Slider("start", 0.0, 20.0, 4.0, step=0.5, description="start"),
            Slider("end", 0.5, 40.0, 24.0, step=0.5, description="end"),
            Slider("density", 0.0, 0.5, 0.08, step=0.005, description="density"),
        ]

    def build(self, plotter: Any) -> None:
        """Add the row of cubes and the floor, fogged by the lecture's shader, and the camera."""
        import pyvista as pv

        from labkit.render.effects import GLSLEffect

        cubes = []
        for k, color in enumerate(_CUBE_COLORS):
            cube = pv.Cube(center=(-1.0 + 1.0 * k, 0.0, -2.6 * k), x_length=1.0,
                           y_length=1.0, z_length=1.0)
            cube.cell_data["rgb"] = np.tile(np.round(np.array(color) * 255), (cube.n_cells, 1)
                                            ).astype(np.uint8)
            cubes.append(cube)
        floor = pv.Plane(center=(4.0, -0.5, -10.0), direction=(0, 1, 0), i_size=60, j_size=60)
        floor.cell_data["rgb"] = np.full((floor.n_cells, 3), 150, np.uint8)
        scene = pv.merge([*cubes, floor])
        self.actor = plotter.add_mesh(scene, scalars="rgb", rgb=True, show_scalar_bar=False,
                                      ambient=0.25, diffuse=0.75)
        self.effect = GLSLEffect(self.actor, replacements=[dict(
            stage="fragment", tag="//VTK::Light::Impl", code="blending_fog.frag")],
            uniforms={"fogColor": FOG_COLOR, "fogMode": 0, "fogStart": 4.0, "fogEnd": 24.0,
                      "fogDensity": 0.08, "fogEnabled": 1})
        place_camera(plotter, (-1.0, 2.4, 6.5), (1.2, -0.6, -8.0), view_angle=40.0,
                     clipping=(1.0, 60.0))

    def update(self, *, fog: bool, mode: str, start: float, end: float, density: float,
               **_: Any) -> None:
        """Check the mode and the linear range, then set the fog's uniforms."""
        if mode not in FOG_MODES:
            raise ValueError(f"mode must be one of {', '.join(map(repr, FOG_MODES))}; got "
                             f"{mode!r}")
        if mode == "linear" and end == start:
            raise ValueError(f"start and end must differ for linear fog; got {start} and {end}")
        self.effect.set_uniforms(fogMode=FOG_MODES.index(mode), fogStart=float(start),
                                 fogEnd=float(end), fogDensity=float(density),
                                 fogEnabled=int(bool(fog)))

    def eye_distance(self) -> np.ndarray:
        """Return each pixel's eye-plane distance ``(H, W)`` from the last frame's depth.

        NaN where only background shows.
        """
        from vtkmodules.util.numpy_support import vtk_to_numpy
        from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter

        reader = vtkWindowToImageFilter()
        reader.SetInput(self.plotter.ren_win)
        reader.SetInputBufferTypeToZBuffer()
        reader.ReadFrontBufferOff()
        reader.ShouldRerenderOff()
        reader.Update()
        width, height, _ = reader.GetOutput().GetDimensions()
        depth = vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars()).reshape(
            height, width)[::-1].astype(float)
        near, far = self.plotter.camera.clipping_range
        z_ndc = 2.0 * depth - 1.0
        distance = 2.0 * far * near / ((far + near) - z_ndc * (far - near))
        return np.where(depth < 1.0, distance, np.nan)

    def cpu_render(self, **changes: Any) -> np.ndarray:
        """Fog the frame in numpy, ``(H, W, 3)`` uint8.

        The frame is rendered without fog, then fogged with
        :func:`labkit.blending.apply_fog` from the depth buffer (whose eye distances
        :meth:`eye_distance` gives afterwards).
        """
        self.set(**changes)
        p = dict(self.params)
        plain = self.render(fog=False).astype(float) / 255
        distance = self.eye_distance()
        self.set(fog=p["fog"])
        fogged = apply_fog(plain, np.nan_to_num(distance), FOG_COLOR, p["mode"],
                           start=p["start"], end=p["end"], density=p["density"])
        fogged = np.where(np.isnan(distance)[..., None], plain, fogged)
        return np.round(fogged * 255).astype(np.uint8)
