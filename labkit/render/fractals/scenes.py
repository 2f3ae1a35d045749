"""Lecture 5's scenes: the Mandelbrot explorer, the float32 zoom limit, the Sierpinski gasket.

The Mandelbrot scenes draw one window-filling quad whose fragment shader iterates each
pixel itself (:class:`labkit.render.fractals.gpu.EscapeQuad`); sliders only change
uniforms. The "numpy" method renders the same view on the CPU in float64.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from typing import Any

import numpy as np

from labkit import fractals
from labkit.render.controls import Control, Dropdown, Slider, Toggle
from labkit.render.fractals.gpu import EscapeQuad
from labkit.render.plotter import place_camera
from labkit.render.scene import Scene
from labkit.render.textures import replace_texels, texture

__all__ = ["LECTURE_VIEW", "GasketScene", "JuliaScene", "MandelbrotScene", "PrecisionScene"]

#: mandelbrot2's defaults: scale 0.125 (size 8) around (cx, cy) = (−2, −1).
LECTURE_VIEW = {"cx": -2.0, "cy": -1.0, "size": 8.0}
#: A spot in the seahorse valley where float32 runs out of digits around size 1e-5.
DEEP_CENTER = (-0.743643887037151, 0.131825904205330)


def _cpu_frame(width: int, height: int, *, center: tuple[float, float], size: float,
               max_iter: int, colouring: str, julia_c: Any = None) -> np.ndarray:
    """Compute a view on the CPU in float64: ``(height, width, 3)`` uint8, top row first."""
    result = fractals.escape(width, height, center=center, size=size, max_iter=max_iter,
                             julia_c=julia_c)
    return fractals.colourize(result.counts, result.magnitude2, colouring=colouring,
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
        """Offer the lecture's view sliders, the colouring, the method and the as-coded quad."""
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
        """Add the quad whose fragment shader iterates each pixel."""
        self.quad = EscapeQuad(plotter)

    def update(self, *, cx: float, cy: float, size: float, max_iter: int, colouring: str,
               as_coded: bool, **_: Any) -> None:
        """Set the view's uniforms; place the quad as the lecture's code does, or fill it all."""
        self.quad.set_view(center=(cx, cy), size=size, max_iter=int(max_iter), mode=colouring)
        # The quad is 8 × 8 around the origin and the window spans [−1, 1]²: scaled to
        # 1 × 1 and moved to (½, ½) it covers clip coordinates [0, 1]², the lecture's quad.
        self.quad.actor.scale = (0.125, 0.125, 1.0) if as_coded else (1.0, 1.0, 1.0)
        self.quad.actor.position = (0.5, 0.5, 0.0) if as_coded else (0.0, 0.0, 0.0)
        self.plotter.set_background("white" if as_coded else self.background)

    def drawn_size(self, size: tuple[int, int]) -> None:
        """Tell the shader, which maps gl_FragCoord by them, the pixels it is drawn on."""
        self.quad.effect.set_uniforms(pixels=(float(size[0]), float(size[1])))

    def cpu_render(self, **changes: Any) -> np.ndarray:
        """Compute the current view in float64 on the CPU, what ``method="numpy"`` shows.

        Returns ``(H, W, 3)`` uint8, top row first.
        """
        self.set(**changes)
        p = self.params
        width, height = self.size
        frame = _cpu_frame(width, height, center=(p["cx"], p["cy"]), size=p["size"],
                           max_iter=int(p["max_iter"]), colouring=p["colouring"])
        return self._as_coded(frame)

    def _as_coded(self, frame: np.ndarray) -> np.ndarray:
        """`frame` (of any resolution) with what the lecture's quad leaves white."""
        if self.params["as_coded"]:
            height, width = frame.shape[:2]
            outside = np.ones((height, width), bool)
            outside[:height // 2, width // 2:] = False
            frame[outside] = 255
        return frame

    def render(self, **changes: Any) -> np.ndarray:
        """Return the shader's frame, or the float64 CPU picture with ``method="numpy"``."""
        self.set(**changes)
        if self.params["method"] == "numpy":
            return self.cpu_render()
        return super().render()

    def passes(self, **changes: Any) -> Iterator[np.ndarray | None]:
        """Draw the view coarse first, then refine; the last frame is :meth:`render`'s.

        With ``method="numpy"`` (float64 on the CPU, far over a live view's budget): the
        view from every 8th point first, then the whole grid a few iterations at a time,
        the picture so far now and then. The shader draws the base way (a preview, then
        the exact frame).
        """
        self.set(**changes)
        if self.params["method"] != "numpy":
            yield from super().passes()
            return
        p = self.params
        width, height = self.size
        view = dict(center=(p["cx"], p["cy"]), size=p["size"], max_iter=int(p["max_iter"]))
        colour = dict(colouring=p["colouring"], max_iter=view["max_iter"])

        def picture(run: fractals.EscapeRun) -> np.ndarray:
            so_far = run.result()
            return self._as_coded(fractals.colourize(so_far.counts, so_far.magnitude2,
                                                     **colour)[::-1])

        coarse = fractals.EscapeRun(max(width // 8, 1), max(height // 8, 1), **view)
        while not coarse.done:
            _advance_for(coarse, self.step_s / 2)
            yield picture(coarse)
        run, shown = fractals.EscapeRun(width, height, **view), time.perf_counter()
        while not run.done:
            _advance_for(run, self.step_s)
            # colouring the whole grid costs several steps: the picture so far now and then
            if not run.done and time.perf_counter() - shown >= 5 * self.show_every_s:
                yield picture(run)
                shown = time.perf_counter()
            else:
                yield None
        yield picture(run)


class JuliaScene(Scene):
    """Julia sets in the shader: ``z₀`` is the pixel and ``c = c_re + j·c_im`` is fixed.

    Parameters: ``c_re``, ``c_im``, ``size`` (the view, centred on 0), ``max_iter`` and
    ``colouring``.
    """

    size = (384, 384)
    lighting = None
    background = "black"
    #: a view zoomed into the set runs every pixel to max_iter: a quarter of the
    #: resolution keeps its first pass within a live view's budget
    preview_scale = 4

    def controls(self) -> list[Control]:
        """Offer c's two parts, the view's size, the iterations and the colouring."""
        return [
            Slider("c_re", -1.5, 0.5, -0.8, step=0.005, description="c (real)"),
            Slider("c_im", -1.0, 1.0, 0.156, step=0.005, description="c (imaginary)"),
            Slider("size", 0.05, 4.0, 3.2, step=0.01, description="view size", log=True),
            Slider("max_iter", 10, 1000, 200, step=10, description="max iterations"),
            Dropdown("colouring", fractals.COLOURINGS, "smooth", description="colouring"),
        ]

    def build(self, plotter: Any) -> None:
        """Add the quad whose fragment shader iterates each pixel."""
        self.quad = EscapeQuad(plotter)

    def update(self, *, c_re: float, c_im: float, size: float, max_iter: int,
               colouring: str, **_: Any) -> None:
        """Set the view and c as the shader's uniforms."""
        self.quad.set_view(center=(0.0, 0.0), size=size, max_iter=int(max_iter),
                           mode=colouring, julia_c=(c_re, c_im))

    def drawn_size(self, size: tuple[int, int]) -> None:
        """Tell the shader, which maps gl_FragCoord by them, the pixels it is drawn on."""
        self.quad.effect.set_uniforms(pixels=(float(size[0]), float(size[1])))

    def cpu_render(self, **changes: Any) -> np.ndarray:
        """Compute the frame in numpy, float64."""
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

    preview_scale = 1  # passes() draws coarse, then in bands, itself
    panel = 256
    gap = 4
    size = (2 * panel + gap, panel)  # what the live view shows: two panels side by side
    lighting = None
    background = "black"

    def controls(self) -> list[Control]:
        """Offer the zoom's size, the iterations and the colouring."""
        return [
            Slider("size", 1e-7, 1e-1, 3e-6, step=0.05, description="Size", log=True),
            Slider("max_iter", 100, 2000, 800, step=50, description="max iterations"),
            Dropdown("colouring", fractals.COLOURINGS, "smooth", description="colouring"),
        ]

    def build(self, plotter: Any) -> None:
        """Add the shader's quad in a window of the left panel's size."""
        plotter.window_size = [self.panel, self.panel]  # the shader's half only
        self.quad = EscapeQuad(plotter)
        # wide enough to cover a viewport of one row: passes() draws bands of rows
        self.quad.actor.SetScale(2.0 * self.panel, 1.0, 1.0)

    def update(self, *, size: float, max_iter: int, colouring: str, **_: Any) -> None:
        """Set the deep zoom's view as the shader's uniforms."""
        self.quad.set_view(center=DEEP_CENTER, size=size, max_iter=int(max_iter),
                           mode=colouring)

    def render(self, **changes: Any) -> np.ndarray:
        """Return the shader's panel beside the float64 one; the first view's is kept on disk."""
        shader = super().render(**changes)
        p = self.params
        view = dict(center=DEEP_CENTER, size=p["size"], max_iter=int(p["max_iter"]),
                    colouring=p["colouring"])
        if view == self._first_view:
            # every view opens here, and its float64 half is slow to compute: kept
            # on disk (labkit's cache) for the next kernel
            import labkit.fractals.colouring
            import labkit.fractals.escape_time
            from labkit.render._cache import cached_array

            cpu = cached_array(f"PrecisionScene float64 half {self.panel}² {view}",
                               lambda: _cpu_frame(self.panel, self.panel, **view),
                               code=(labkit.fractals.escape_time, labkit.fractals.colouring,
                                     _cpu_frame))
        else:
            cpu = _cpu_frame(self.panel, self.panel, **view)
        return self._join(shader, cpu)

    @property
    def _first_view(self) -> dict[str, Any]:
        defaults = {c.name: c.value for c in self.controls()}
        return dict(center=DEEP_CENTER, size=defaults["size"],
                    max_iter=int(defaults["max_iter"]), colouring=defaults["colouring"])

    def _join(self, shader: np.ndarray, cpu: np.ndarray) -> np.ndarray:
        divider = np.full((self.panel, self.gap, 3), 255, dtype=np.uint8)
        return np.ascontiguousarray(np.hstack([shader, divider, cpu]))

    def passes(self, **changes: Any) -> Iterator[np.ndarray | None]:
        """Draw both halves coarse, then refine each; the last frame is :meth:`render`'s.

        Both halves come coarse at once (the shader on an n/8 × n/8 corner of the window,
        numpy on every 8th point for what is left of :attr:`step_s`), then the shader's
        half in bands of rows and the float64 half a few iterations at a time, each step
        about :attr:`step_s` of work, shown as they come in.
        """
        from labkit.render.plotter import grab

        self.set(**changes)
        plotter = self.open()
        p = self.params
        n, coarse = self.panel, 8
        small = n // coarse
        view = dict(center=DEEP_CENTER, size=p["size"], max_iter=int(p["max_iter"]))
        colour = dict(colouring=p["colouring"], max_iter=view["max_iter"])
        renderer = plotter.renderer
        begun = time.perf_counter()
        self.update(**p)
        try:
            renderer.SetViewport(0.0, 0.0, small / n, small / n)
            self.quad.effect.set_uniforms(pixels=(float(small), float(small)))
            gpu = _blocks(grab(plotter)[n - small:, :small], coarse, n)
        finally:
            renderer.SetViewport(0.0, 0.0, 1.0, 1.0)
            self.quad.effect.set_uniforms(pixels=(float(n), float(n)))

        def picture(run: fractals.EscapeRun) -> np.ndarray:
            so_far = run.result()
            image = fractals.colourize(so_far.counts, so_far.magnitude2, **colour)[::-1]
            return _blocks(image, n // run.shape[0], n)

        preview = fractals.EscapeRun(small, small, **view)
        # the first frame within a quarter step: what the drag shows
        _advance_for(preview, self.step_s / 4 - (time.perf_counter() - begun))
        cpu = picture(preview)
        yield self._join(gpu, cpu)
        since = time.perf_counter()
        while not preview.done:
            _advance_for(preview, self.step_s)
            cpu = picture(preview)
            yield self._join(gpu, cpu)
        try:
            row, band = 0, 16
            while row < n:  # bands from the bottom row up, as the viewport counts them
                start = time.perf_counter()
                top = min(row + band, n)
                renderer.SetViewport(0.0, row / n, 1.0, top / n)
                gpu[n - top:n - row] = grab(plotter)[n - top:n - row]
                row = top
                band = _next_step(band, time.perf_counter() - start, self.step_s, n)
                yield self._due(gpu, cpu, since)
                since = self._since
        finally:
            renderer.SetViewport(0.0, 0.0, 1.0, 1.0)
        run = fractals.EscapeRun(n, n, **view)
        coloured = time.perf_counter()
        while not run.done:
            _advance_for(run, self.step_s)
            # colouring n² points costs several steps: the picture so far now and then
            if not run.done and time.perf_counter() - coloured >= 5 * self.show_every_s:
                cpu, coloured = picture(run), time.perf_counter()
            yield self._due(gpu, cpu, since)
            since = self._since
        final = run.result()
        yield self._join(gpu, fractals.colourize(final.counts, final.magnitude2,
                                                 **colour)[::-1])

    def _due(self, gpu: np.ndarray, cpu: np.ndarray, since: float) -> np.ndarray | None:
        """Return the joined frame if :attr:`show_every_s` has passed since `since`, else None."""
        now = time.perf_counter()
        self._since = since
        if now - since < self.show_every_s:
            return None
        self._since = now
        return self._join(gpu, cpu)


def _blocks(image: np.ndarray, block: int, n: int) -> np.ndarray:
    """Each pixel of `image` as a `block` × `block` square, cropped to n × n."""
    return np.repeat(np.repeat(image, block, axis=0), block, axis=1)[:n, :n].copy()


def _advance_for(run: fractals.EscapeRun, seconds: float) -> None:
    """Advance `run` for about `seconds` (at least one iteration)."""
    start, step = time.perf_counter(), 1
    while not run.done:
        begun = time.perf_counter()
        run.advance(step)
        now = time.perf_counter()
        left = seconds - (now - start)
        if left <= 0:
            return
        step = _next_step(step, now - begun, left, 1000)


def _next_step(step: int, took: float, budget: float, most: int) -> int:
    """Size the next step so that it takes about `budget` seconds."""
    return int(np.clip(step * budget / max(took, 1e-4), 1, most))


_DOTS = (0.1, 0.2, 0.6)  # the chaos game's points
_GASKET_VIEW = 1.1  # the view's half height in world units (the gasket spans [-1, 1]²)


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
        """Offer what to show, how many chaos-game points and the subdivision depth."""
        return [
            Dropdown("mode", ("chaos game", "subdivision", "both"), "chaos game",
                     description="show"),
            Slider("points", 0, self.max_points, 5000, step=500, description="points"),
            Slider("depth", 0, 6, 4, step=1, description="depth"),
        ]

    def build(self, plotter: Any) -> None:
        """Add every depth's triangles, the chaos game's points and a quad for previews."""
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
        self.dots = plotter.add_mesh(self.cloud, color=_DOTS, point_size=2.0,
                                     lighting=False, render_points_as_spheres=False)
        # A preview's points: llvmpipe sets up every point primitive on its own, so
        # a drawn-small frame shows them as texels of a quad that fills the view instead
        # (each texel one of the preview's pixels, lit where a chosen point falls).
        width, height = self.size
        self._half = (_GASKET_VIEW * width / height, _GASKET_VIEW)
        quad = pv.Plane(center=(0.0, 0.0, 0.02), i_size=2 * self._half[0],
                        j_size=2 * self._half[1], i_resolution=1, j_resolution=1)
        self._texels_texture = texture(np.zeros((1, 1, 4), np.uint8), origin="lower")
        self.texels = plotter.add_mesh(quad, texture=self._texels_texture, lighting=False)
        self.texels.SetVisibility(False)
        self._first_point: dict[tuple[int, int], np.ndarray] = {}
        place_camera(plotter, (0.0, 0.0, 5.0), ortho=_GASKET_VIEW, clipping=(1.0, 10.0))

    def update(self, *, mode: str, points: int, depth: int, **_: Any) -> None:
        """Show the chosen points (as texels in a preview) and the chosen depth's triangles."""
        show_points = mode in ("chaos game", "both") and int(points) > 0
        as_texels = show_points and self.drawing_scale > 1
        self.dots.SetVisibility(show_points and not as_texels)
        self.texels.SetVisibility(as_texels)
        if as_texels:
            width, height = self.size
            shape = (max(height // self.drawing_scale, 1), max(width // self.drawing_scale, 1))
            lit = self._first_points(shape) < int(points)
            rgba = np.zeros((*shape, 4), np.uint8)
            rgba[lit] = (*np.round(255 * np.array(_DOTS)).astype(int), 255)
            replace_texels(self._texels_texture, rgba, origin="lower")
        elif show_points:
            chosen = self._pv.PolyData(self.all_points[: int(points)].copy())
            self.cloud.copy_from(chosen)
        self.triangles.SetVisibility(mode in ("subdivision", "both"))
        self.triangles.mapper.SetInputData(self.meshes[int(depth)])

    def _first_points(self, shape: tuple[int, int]) -> np.ndarray:
        """Index the first chaos-game point in each texel of a grid over the view.

        The grid is `shape` (rows, columns), bottom row first; a texel no point falls in
        holds ``max_points``.
        """
        if shape not in self._first_point:
            rows, columns = shape
            xy = self.all_points[:, :2]
            column = np.floor((xy[:, 0] / self._half[0] + 1) / 2 * columns).astype(int)
            row = np.floor((xy[:, 1] / self._half[1] + 1) / 2 * rows).astype(int)
            first = np.full(rows * columns, self.max_points)
            # later points first, so that the earliest point of a texel is written last
            index = np.clip(row, 0, rows - 1) * columns + np.clip(column, 0, columns - 1)
            first[index[::-1]] = np.arange(self.max_points)[::-1]
            self._first_point[shape] = first.reshape(rows, columns)
        return self._first_point[shape]

