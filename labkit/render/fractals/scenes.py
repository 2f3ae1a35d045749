"""Lecture 5's scenes: the Mandelbrot explorer, the float32 zoom limit, the Sierpinski gasket.

The Mandelbrot scenes draw one window-filling quad whose fragment shader iterates each
pixel itself (:class:`labkit.render.fractals.gpu.EscapeQuad`); sliders only change
uniforms. The "numpy" method renders the same view on the CPU in float64.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from labkit import fractals
from labkit.render.controls import Control, Dropdown, Slider, Toggle
from labkit.render.fractals.gpu import EscapeQuad
from labkit.render.gallery import figure, side_by_side
from labkit.render.plotter import place_camera
from labkit.render.scene import Scene

__all__ = ["LECTURE_VIEW", "GasketScene", "JuliaScene", "MandelbrotScene", "PrecisionScene"]

#: mandelbrot2's defaults: scale 0.125 (size 8) around (cx, cy) = (−2, −1).
LECTURE_VIEW = {"cx": -2.0, "cy": -1.0, "size": 8.0}
#: A spot in the seahorse valley where float32 runs out of digits around size 1e-5.
DEEP_CENTER = (-0.743643887037151, 0.131825904205330)


def _cpu_frame(width: int, height: int, *, center: tuple[float, float], size: float,
               max_iter: int, colouring: str, julia_c: Any = None) -> np.ndarray:
    """The CPU (float64) picture of a view, top row first, ``(height, width, 3)`` uint8."""
    result = fractals.escape(width, height, center=center, size=size, max_iter=max_iter,
                             julia_c=julia_c)
    return fractals.colorize(result.counts, result.magnitude2, colouring=colouring,
                             max_iter=max_iter)[::-1]


class MandelbrotScene(Scene):
    """mandelbrot2: the set computed per fragment, explored with the lecture's sliders.

    Parameters: ``cx``, ``cy`` (the view's centre), ``size`` (its width; the lecture's
    ``scale`` is ``1/size``), ``max_iter``, ``colouring`` (one of
    :data:`labkit.fractals.COLOURINGS`) and ``method`` (``"glsl"`` float32 shader or
    ``"numpy"`` float64 on the CPU), ``as_coded``.

    ``as_coded=True`` draws the quad where the lecture's code puts it: its corners
    (0, 0), (1, 0), (1, 1), (0, 1) in clip coordinates cover the top-right quarter of
    the canvas only, and the rest keeps the white clear colour. The shader reads
    ``gl_FragCoord``, so the quarter shows exactly that part of the full-canvas picture.
    """

    size = (512, 512)
    lighting = None
    background = "black"

    def controls(self) -> list[Control]:
        return [
            Slider("cx", -2.0, 2.0, LECTURE_VIEW["cx"], step=0.01, description="Center X"),
            Slider("cy", -1.0, 1.0, LECTURE_VIEW["cy"], step=0.01, description="Center Y"),
            Slider("size", 0.01, 8.0, LECTURE_VIEW["size"], step=0.01, description="Size",
                   log=True),
            Slider("max_iter", 10, 1000, 100, step=10, description="max iterations"),
            Dropdown("colouring", fractals.COLOURINGS, "mandelbrot2", description="colouring"),
            Dropdown("method", ("glsl", "numpy"), "glsl", description="method"),
            Toggle("as_coded", False,
                   description="as coded: the quad covers the top-right quarter"),
        ]

    def build(self, plotter: Any) -> None:
        self.quad = EscapeQuad(plotter)

    def update(self, *, cx: float, cy: float, size: float, max_iter: int, colouring: str,
               as_coded: bool, **_: Any) -> None:
        self.quad.set_view(center=(cx, cy), size=size, max_iter=int(max_iter), mode=colouring)
        # The quad is 8 × 8 around the origin and the window spans [−1, 1]²: scaled to
        # 1 × 1 and moved to (½, ½) it covers clip coordinates [0, 1]², the lecture's quad.
        self.quad.actor.scale = (0.125, 0.125, 1.0) if as_coded else (1.0, 1.0, 1.0)
        self.quad.actor.position = (0.5, 0.5, 0.0) if as_coded else (0.0, 0.0, 0.0)
        self.plotter.set_background("white" if as_coded else self.background)

    def reference(self, **changes: Any) -> np.ndarray:
        """The float64 CPU picture of the current view, ``(H, W, 3)`` uint8, top row
        first: what ``method="numpy"`` shows."""
        self.set(**changes)
        p = self.params
        width, height = self.size
        frame = _cpu_frame(width, height, center=(p["cx"], p["cy"]), size=p["size"],
                           max_iter=int(p["max_iter"]), colouring=p["colouring"])
        if p["as_coded"]:
            outside = np.ones((height, width), bool)
            outside[:height // 2, width // 2:] = False
            frame[outside] = 255
        return frame

    def render(self, **changes: Any) -> np.ndarray:
        self.set(**changes)
        if self.params["method"] == "numpy":
            return self.reference()
        return super().render()


class JuliaScene(Scene):
    """Julia sets in the shader: ``z₀`` is the pixel and ``c = c_re + j·c_im`` is fixed.

    Parameters: ``c_re``, ``c_im``, ``size`` (the view, centred on 0), ``max_iter`` and
    ``colouring``.
    """

    size = (384, 384)
    lighting = None
    background = "black"

    def controls(self) -> list[Control]:
        return [
            Slider("c_re", -1.5, 0.5, -0.8, step=0.005, description="c (real)"),
            Slider("c_im", -1.0, 1.0, 0.156, step=0.005, description="c (imaginary)"),
            Slider("size", 0.05, 4.0, 3.2, step=0.01, description="view size", log=True),
            Slider("max_iter", 10, 1000, 200, step=10, description="max iterations"),
            Dropdown("colouring", fractals.COLOURINGS, "smooth", description="colouring"),
        ]

    def build(self, plotter: Any) -> None:
        self.quad = EscapeQuad(plotter)

    def update(self, *, c_re: float, c_im: float, size: float, max_iter: int,
               colouring: str, **_: Any) -> None:
        self.quad.set_view(center=(0.0, 0.0), size=size, max_iter=int(max_iter),
                           mode=colouring, julia_c=(c_re, c_im))

    def reference(self, **changes: Any) -> np.ndarray:
        """The frame computed in numpy, float64."""
        self.set(**changes)
        p = self.params
        return _cpu_frame(*self.size, center=(0.0, 0.0), size=p["size"],
                          max_iter=int(p["max_iter"]), colouring=p["colouring"],
                          julia_c=(p["c_re"], p["c_im"]))


class PrecisionScene(Scene):
    """The same deep zoom twice: the float32 shader (left) and float64 numpy (right).

    Below ``size`` of about 1e-5 neighbouring pixels of the shader map to the same float32
    number and the picture turns into blocks; the float64 picture stays sharp down to
    about 1e-13.
    """

    panel = 256
    gap = 4
    size = (2 * panel + gap, panel)  # what the live view shows: two panels side by side
    lighting = None
    background = "black"

    def controls(self) -> list[Control]:
        return [
            Slider("size", 1e-7, 1e-1, 3e-6, step=0.05, description="Size", log=True),
            Slider("max_iter", 100, 2000, 800, step=50, description="max iterations"),
            Dropdown("colouring", fractals.COLOURINGS, "smooth", description="colouring"),
        ]

    def build(self, plotter: Any) -> None:
        plotter.window_size = [self.panel, self.panel]  # the shader's half only
        self.quad = EscapeQuad(plotter)

    def update(self, *, size: float, max_iter: int, colouring: str, **_: Any) -> None:
        self.quad.set_view(center=DEEP_CENTER, size=size, max_iter=int(max_iter),
                           mode=colouring)

    def render(self, **changes: Any) -> np.ndarray:
        shader = super().render(**changes)
        p = self.params
        cpu = _cpu_frame(self.panel, self.panel, center=DEEP_CENTER, size=p["size"],
                         max_iter=int(p["max_iter"]), colouring=p["colouring"])
        divider = np.full((self.panel, self.gap, 3), 255, dtype=np.uint8)
        return np.ascontiguousarray(np.hstack([shader, divider, cpu]))


class GasketScene(Scene):
    """The Sierpinski gasket: the chaos game's points and the subdivided triangles.

    Parameters: ``mode`` ("chaos game", "subdivision" or "both"), ``points`` (how many
    chaos-game points, the lecture's 5000 by default) and ``depth`` (0–6 subdivisions).
    """

    size = (512, 512)
    lighting = None
    background = "white"
    max_points = 50_000

    def controls(self) -> list[Control]:
        return [
            Dropdown("mode", ("chaos game", "subdivision", "both"), "chaos game",
                     description="show"),
            Slider("points", 0, self.max_points, 5000, step=500, description="points"),
            Slider("depth", 0, 6, 4, step=1, description="depth"),
        ]

    def build(self, plotter: Any) -> None:
        import pyvista as pv

        self._pv = pv
        self.all_points = np.column_stack([fractals.chaos_game(self.max_points),
                                           np.full(self.max_points, 0.01)])
        self.meshes = []
        for depth in range(7):
            triangles = fractals.gasket_triangles(depth)
            xyz = np.concatenate([triangles.reshape(-1, 2),
                                  np.zeros((triangles.shape[0] * 3, 1))], axis=1)
            faces = np.column_stack([np.full(triangles.shape[0], 3),
                                     np.arange(triangles.shape[0] * 3).reshape(-1, 3)])
            self.meshes.append(pv.PolyData(xyz, faces=faces.ravel()))
        self.triangles = plotter.add_mesh(self.meshes[0], color=(0.98, 0.75, 0.35),
                                          lighting=False, show_edges=True,
                                          edge_color=(0.55, 0.3, 0.05), line_width=1)
        self.cloud = pv.PolyData(self.all_points[:1].copy())
        self.dots = plotter.add_mesh(self.cloud, color=(0.1, 0.2, 0.6), point_size=2.0,
                                     lighting=False, render_points_as_spheres=False)
        place_camera(plotter, (0.0, 0.0, 5.0), ortho=1.1, clipping=(1.0, 10.0))

    def update(self, *, mode: str, points: int, depth: int, **_: Any) -> None:
        show_points = mode in ("chaos game", "both") and int(points) > 0
        self.dots.SetVisibility(show_points)
        if show_points:
            chosen = self._pv.PolyData(self.all_points[: int(points)].copy())
            self.cloud.copy_from(chosen)
        self.triangles.SetVisibility(mode in ("subdivision", "both"))
        self.triangles.mapper.SetInputData(self.meshes[int(depth)])


@figure("fractal_mandelbrot_lecture.png", lecture="05",
        description="mandelbrot2 as in the lecture: size 8 around (-2, -1), its colouring")
def _lecture_figure() -> np.ndarray:
    with MandelbrotScene() as scene:
        return scene.render()


@figure("fractal_mandelbrot_zoom.png", lecture="05",
        description="a zoom into the seahorse valley, smooth escape-time colouring")
def _zoom_figure() -> np.ndarray:
    with MandelbrotScene() as scene:
        return scene.render(cx=-0.7453, cy=0.1127, size=0.01, max_iter=400,
                            colouring="smooth")


@figure("fractal_precision.png", lecture="05",
        description="size 3e-6: float32 shader (left) turns to blocks, float64 numpy (right)")
def _precision_figure() -> np.ndarray:
    with PrecisionScene() as scene:
        frame = scene.render()
    panel = PrecisionScene.panel
    return side_by_side([frame[:, :panel], frame[:, -panel:]],
                        ["float32 shader", "float64 numpy"])


@figure("fractal_gasket.png", lecture="05",
        description="Sierpinski gasket: 5000 chaos-game points over depth-4 subdivision")
def _gasket_figure() -> np.ndarray:
    with GasketScene() as scene:
        return scene.render(mode="both")
