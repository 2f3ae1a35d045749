"""Lecture 5's shader exercise scene: a quad whose every fragment the student's function colours.

:class:`MandelbrotShaderScene` is the host of a shader exercise
(:class:`labkit.grading.shader_exercise.GLSL`): one quad filling the frame, whose fragment shader
runs the declaration's call (``fragOutput0 = f(gl_FragCoord.xy);``), with the view's
uniforms declared by VTK: ``center`` (vec2), ``size`` (float, the view's width),
``pixels`` (vec2: width, height) and ``maxIter`` (int). The exercise itself is declared
in ``labkit/grading/exercises/fractals.py``.
"""

from __future__ import annotations

from typing import Any

from labkit.render.controls import Control, Slider
from labkit.render.plotter import place_camera
from labkit.render.scene import Scene
from labkit.render.student import StudentShader

__all__ = ["MandelbrotShaderScene"]


class MandelbrotShaderScene(StudentShader, Scene):
    """The quad whose fragment shader calls the student's function.

    Parameters: ``cx``, ``cy``, ``size`` and ``max_iter``, as in
    :class:`~labkit.render.fractals.MandelbrotScene` (as there, the constructor's `size`
    is the frame's, the parameter ``size`` the view's width); `stub` is the GLSL that
    stands for nbgrader's Python stub (see
    :func:`~labkit.render.student.student_code`).
    """

    size = (160, 120)
    uniforms = ("center", "size", "pixels", "maxIter")
    lighting = None
    background = "black"

    def controls(self) -> list[Control]:
        """Offer the view's sliders, as the Mandelbrot explorer has them."""
        return [
            Slider("cx", -2.0, 2.0, -0.5, step=0.01, description="Center X"),
            Slider("cy", -1.0, 1.0, 0.0, step=0.01, description="Center Y"),
            Slider("size", 0.01, 8.0, 3.0, step=0.01, description="Size", log=True),
            Slider("max_iter", 10, 500, 50, step=10, description="max iterations"),
        ]

    def build(self, plotter: Any) -> None:
        """Add the frame-filling quad whose fragment shader makes the declaration's call."""
        import pyvista as pv

        from labkit.render.effects import GLSLEffect

        quad = pv.Plane(i_size=8.0, j_size=8.0, i_resolution=1, j_resolution=1)
        actor = plotter.add_mesh(quad, color="white", lighting=False)
        place_camera(plotter, (0.0, 0.0, 1.0), ortho=1.0, clipping=(0.1, 10.0))
        self.effect = GLSLEffect(actor, replacements=[
            dict(stage="fragment", tag="//VTK::Light::Dec", code=self.student_declarations()),
            dict(stage="fragment", tag="//VTK::Light::Impl", code=self.call.rstrip() + "\n")])

    def update(self, *, cx: float, cy: float, size: float, max_iter: int, **_: Any) -> None:
        """Pass the view to the shader's uniforms."""
        width, height = self.size
        self.effect.set_uniforms(center=(float(cx), float(cy)), size=float(size),
                                 pixels=(float(width), float(height)), maxIter=int(max_iter))

    def drawn_size(self, size: tuple[int, int]) -> None:
        """Tell the shader, which maps gl_FragCoord by them, the pixels it is drawn on."""
        self.effect.set_uniforms(pixels=(float(size[0]), float(size[1])))

