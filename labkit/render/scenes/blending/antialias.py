"""Antialiasing of a thin line and a polygon edge: VTK's methods beside exact coverage."""

from __future__ import annotations

from typing import Any

import numpy as np

from labkit._validation import check_choice
from labkit.blending import coverage_union, line_coverage, polygon_coverage
from labkit.render.controls import Control, Slider
from labkit.render.plotter import place_camera
from labkit.render.scene import Scene

__all__ = ["AA_METHODS", "AntialiasScene"]

#: Method name → what VTK does.
AA_METHODS = {"none": "one sample per pixel",
              "supersampling": "render at 3× size, average down (vtkSSAAPass)",
              "MSAA": "8 coverage samples per pixel (llvmpipe caps at 4)",
              "FXAA": "fast approximate antialiasing, a post-process on edges"}


class AntialiasScene(Scene):
    """A black line and a black triangle on white, in pixel coordinates.

    ``AntialiasScene(method="MSAA")`` picks how VTK antialiases (one plotter per method,
    since the setting is fixed when the window is made). Parameters: ``angle`` of the
    line in degrees and its ``width`` in pixels. :meth:`coverage` is the same picture
    from exact per-pixel coverage (what ``GL_POLYGON_SMOOTH`` aims at).
    """

    size = (160, 160)
    lighting = None

    def __init__(self, method: str = "none", **params: Any) -> None:
        check_choice("method", method, AA_METHODS)
        self.method = method
        self.anti_aliasing = {"MSAA": "msaa", "supersampling": "ssaa", "FXAA": "fxaa"}.get(
            method, False)
        super().__init__(**params)

    def controls(self) -> list[Control]:
        return [Slider("angle", 0.0, 60.0, 14.0, step=0.5, description="line angle (°)"),
                Slider("width", 0.25, 4.0, 1.0, step=0.25, description="line width (px)")]

    # Geometry in pixel coordinates: x to the right, y down, pixel (i, j) = [j, j+1]×[i, i+1].
    def line_ends(self) -> tuple[np.ndarray, np.ndarray]:
        t = np.radians(self.params["angle"])
        start = np.array([12.0, 20.0])
        return start, start + 136.0 * np.array([np.cos(t), np.sin(t)])

    def triangle(self) -> np.ndarray:
        return np.array([[14.0, 150.0], [150.0, 96.5], [150.0, 150.0]])

    def _line_polygon(self) -> np.ndarray:
        a, b = self.line_ends()
        d = (b - a) / np.hypot(*(b - a))
        n = np.array([-d[1], d[0]]) * self.params["width"] / 2
        return np.array([a + n, b + n, b - n, a - n])

    def _world(self, xy: np.ndarray) -> np.ndarray:
        height = self.size[1]
        return np.column_stack([xy[:, 0], height - xy[:, 1], np.zeros(len(xy))])

    def build(self, plotter: Any) -> None:
        import pyvista as pv

        self.line = pv.PolyData(self._world(self._line_polygon()), [4, 0, 1, 2, 3])
        triangle = pv.PolyData(self._world(self.triangle()), [3, 0, 1, 2])
        for mesh in (self.line, triangle):
            plotter.add_mesh(mesh, color="black", show_scalar_bar=False)
        width, height = self.size
        place_camera(plotter, (width / 2, height / 2, 10.0), (width / 2, height / 2, 0.0),
                     ortho=height / 2, clipping=(1.0, 20.0))

    def update(self, **_: Any) -> None:
        self.line.points[:] = self._world(self._line_polygon())
        self.line.Modified()

    def coverage(self) -> np.ndarray:
        """The ideal antialiased picture ``(H, W, 3)`` uint8 from exact pixel coverage."""
        shape = self.size[::-1]
        a, b = self.line_ends()
        covered = coverage_union(line_coverage(a, b, shape, width=self.params["width"]),
                                 polygon_coverage(self.triangle(), shape))
        grey = np.round((1.0 - covered) * 255).astype(np.uint8)
        return np.repeat(grey[..., None], 3, axis=-1)
