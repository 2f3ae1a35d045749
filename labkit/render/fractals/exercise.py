"""Lecture 5's shader exercise: the student writes the Mandelbrot fragment shader.

The student's GLSL defines ``vec4 mandelbrot(vec2 fragCoord)``; the scene's one quad
calls it for every fragment, with the view's uniforms declared by VTK: ``center``
(vec2), ``size`` (float, the view's width), ``pixels`` (vec2: width, height) and
``maxIter`` (int). :func:`render_mandelbrot_glsl` is what the exercise's checks call.
The reference shader and the stub are exercise data, in
``labkit/grading/exercises/fractals.py``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from labkit.render.controls import Control, Slider
from labkit.render.plotter import place_camera
from labkit.render.scene import Scene
from labkit.render.student import NOT_YET, StudentShader, render_source, student_code

#: The source of a scene made without the student's: the "not yet" picture.
NOT_WRITTEN = ("vec4 mandelbrot(vec2 fragCoord)\n"
               "{\n"
               "  return vec4(labkitNotYet(fragCoord), 1.0);\n"
               "}\n")

__all__ = ["NOT_WRITTEN", "MandelbrotShaderScene", "render_mandelbrot_glsl"]


class MandelbrotShaderScene(StudentShader, Scene):
    """The quad whose fragment shader calls `source` (the student's ``mandelbrot``).

    Parameters: ``cx``, ``cy``, ``size`` and ``max_iter``, as in
    :class:`~labkit.render.fractals.MandelbrotScene` (as there, the constructor's `size`
    is the frame's, the parameter ``size`` the view's width); `stub` is the GLSL that
    stands for nbgrader's Python stub (see
    :func:`~labkit.render.student.student_code`).
    """

    size = (96, 72)
    not_written = NOT_WRITTEN
    shader_name = "your mandelbrot shader"
    lighting = None
    background = "black"

    def controls(self) -> list[Control]:
        return [
            Slider("cx", -2.0, 2.0, -0.5, step=0.01, description="Center X"),
            Slider("cy", -1.0, 1.0, 0.0, step=0.01, description="Center Y"),
            Slider("size", 0.01, 8.0, 3.0, step=0.01, description="Size", log=True),
            Slider("max_iter", 10, 500, 50, step=10, description="max iterations"),
        ]

    def build(self, plotter: Any) -> None:
        import pyvista as pv

        from labkit.render.effects import GLSLEffect

        quad = pv.Plane(i_size=8.0, j_size=8.0, i_resolution=1, j_resolution=1)
        actor = plotter.add_mesh(quad, color="white", lighting=False)
        place_camera(plotter, (0.0, 0.0, 1.0), ortho=1.0, clipping=(0.1, 10.0))
        code = NOT_YET + student_code(self.source, self.stub)
        self.effect = GLSLEffect(actor, replacements=[
            dict(stage="fragment", tag="//VTK::Light::Dec", code=code),
            dict(stage="fragment", tag="//VTK::Light::Impl",
                 code="fragOutput0 = mandelbrot(gl_FragCoord.xy);\n")])

    def update(self, *, cx: float, cy: float, size: float, max_iter: int, **_: Any) -> None:
        width, height = self.size
        self.effect.set_uniforms(center=(float(cx), float(cy)), size=float(size),
                                 pixels=(float(width), float(height)), maxIter=int(max_iter))

    def drawn_size(self, size: tuple[int, int]) -> None:
        # the shader maps gl_FragCoord by the pixels it is drawn on (a preview's fewer)
        self.effect.set_uniforms(pixels=(float(size[0]), float(size[1])))


_scenes: dict[str, MandelbrotShaderScene] = {}


def render_mandelbrot_glsl(source: str, *, stub: str = "", **params: Any) -> np.ndarray:
    """Render `source` at `params` (``cx, cy, size, max_iter``): ``(72, 96, 3)`` uint8.

    The scene of each source is kept (compiled once); at most four are kept.
    """
    return render_source(_scenes, lambda: MandelbrotShaderScene(source, stub=stub), source, params)
