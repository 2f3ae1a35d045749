"""The Mandelbrot set in a VTK fragment shader (lecture 5's ``mandelbrot2``), float32.

The only geometry is one quad covering the window; each fragment maps its own pixel
to ``c`` and iterates ``z ← z² + c`` itself. The view, ``max_iter`` and the colouring
are uniforms, so moving a slider re-renders without recompiling anything.

:func:`gpu_escape_counts` is what ``labkit.fractals.mandelbrot(method="glsl")`` calls:
it renders the counts themselves (red = count mod 256, green = count div 256) into one
off-screen window kept for the whole session, resized when the grid size changes.
"""

from __future__ import annotations

import threading
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit._validation import as_finite_array, check_choice, check_int, check_positive
from labkit.render.plotter import place_camera
from labkit.render.scene import Scene

__all__ = ["MAX_GPU_ITER", "SHADER_MODES", "EscapeQuad", "gpu_escape_counts"]

#: Output modes of the shader: 0 writes counts for read-back, the others colour.
SHADER_MODES = {"counts": 0, "mandelbrot2": 1, "mandelbrot1": 2, "smooth": 3, "grey": 4}
#: Counts travel in two 8-bit channels.
MAX_GPU_ITER = 65535


class EscapeQuad:
    """A window-filling quad whose fragment shader runs the escape-time iteration.

    Add it to a plotter with ``EscapeQuad(plotter)`` (once, in a scene's ``build``),
    then call :meth:`set_view` before each render. ``counts_only=True`` compiles the
    shader for mode "counts" alone (the read-back path), without the colourings.
    """

    def __init__(self, plotter: Any, *, counts_only: bool = False) -> None:
        import pyvista as pv

        from labkit.render.effects import GLSLEffect, read_shader

        # Any geometry that covers the viewport will do: the shader reads gl_FragCoord.
        quad = pv.Plane(i_size=8.0, j_size=8.0, i_resolution=1, j_resolution=1)
        self.actor = plotter.add_mesh(quad, color="white", lighting=False)
        place_camera(plotter, (0.0, 0.0, 1.0), ortho=1.0, clipping=(0.1, 10.0))
        self.plotter = plotter
        self.effect = GLSLEffect(
            self.actor,
            replacements=[
                dict(stage="fragment", tag="//VTK::Light::Dec",
                     code=("#define LABKIT_COUNTS_ONLY\n" if counts_only else "")
                     + read_shader("fractals_escape")),
                dict(stage="fragment", tag="//VTK::Light::Impl",
                     code="fragOutput0 = labkitEscapeColour(gl_FragCoord.xy);\n"),
            ])
        self.set_view()

    def set_view(self, *, center: ArrayLike = (-0.5, 0.0), size: float = 3.0,
                 max_iter: int = 100, mode: str = "mandelbrot2",
                 julia_c: ArrayLike | None = None) -> None:
        """Set the uniforms for the next render (cheap: no recompilation)."""
        check_choice("mode", mode, SHADER_MODES)
        max_iter = check_int("max_iter", max_iter, minimum=1, maximum=MAX_GPU_ITER)
        size = check_positive("size", size)
        cx, cy = (float(v) for v in np.asarray(center, dtype=float).reshape(2))
        width, height = (int(v) for v in self.plotter.window_size)
        jc = (0.0, 0.0) if julia_c is None else tuple(float(v) for v in
                                                      np.asarray(julia_c).reshape(2))
        self.effect.set_uniforms(center=(cx, cy), size=size, pixels=(float(width), float(height)),
                                 maxIter=max_iter, mode=SHADER_MODES[mode],
                                 julia=int(julia_c is not None), juliaC=jc)


class _CountsScene(Scene):
    """The scene behind ``mandelbrot(method="glsl")``: the quad in counts mode."""

    lighting = None
    background = "black"

    def build(self, plotter: Any) -> None:
        self.quad = EscapeQuad(plotter, counts_only=True)

    def counts(self, width: int, height: int, *, center: ArrayLike, size: float,
               max_iter: int) -> NDArray[np.int64]:
        from labkit.render.plotter import grab

        plotter = self.open()
        if tuple(plotter.window_size) != (width, height):
            plotter.window_size = [width, height]
        self.quad.set_view(center=center, size=size, max_iter=max_iter, mode="counts")
        # GL's row order is already the contract's (rows along +y): no flips, no copies
        rgba = grab(plotter, raw=True, context="mandelbrot(method='glsl')")
        if rgba.shape[:2] != (height, width):
            raise RuntimeError(f"the shader window is {rgba.shape[1]}×{rgba.shape[0]} pixels; "
                               f"asked for {width}×{height}")
        counts = rgba[..., 1].astype(np.int64)
        counts *= 256
        counts += rgba[..., 0]
        return counts


_scene: _CountsScene | None = None
_lock = threading.Lock()


def gpu_escape_counts(width: int, height: int, *, center: ArrayLike = (-0.5, 0.0),
                      size: float = 3.0, max_iter: int = 100) -> NDArray[np.int64]:
    """Escape counts from the fragment shader (float32), rows along +y.

    The off-screen window is made on the first call and reused by every later one.

    Examples
    --------
    >>> gpu_escape_counts(5, 3, max_iter=50)
    array([[ 0,  2,  3,  3,  1],
           [50, 50, 50, 50,  2],
           [ 0,  2,  3,  3,  1]])
    """
    global _scene
    width = check_int("width", width, minimum=2)
    height = check_int("height", height, minimum=2)
    center = as_finite_array("center", center)
    if center.shape != (2,):
        raise ValueError(f"center must be a pair (cx, cy); got shape {center.shape}")
    size = check_positive("size", size)
    max_iter = check_int("max_iter", max_iter, minimum=1, maximum=MAX_GPU_ITER)
    with _lock:
        if _scene is None:
            _scene = _CountsScene()
        return _scene.counts(width, height, center=center, size=size, max_iter=max_iter)
