"""Antialiasing of a thin line and a polygon edge: VTK's methods beside exact coverage."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from functools import lru_cache
from typing import Any

import numpy as np

from labkit._validation import check_choice, check_int
from labkit.blending import coverage_union, line_coverage, polygon_coverage
from labkit.render.controls import Control, Slider
from labkit.render.gallery import labelled_row, stack_rows
from labkit.render.plotter import MSAA_SAMPLES, place_camera
from labkit.render.scene import Scene

__all__ = ["AA_METHODS", "AntialiasComparison", "AntialiasScene"]

#: Method name → what VTK does.
AA_METHODS = {"none": "one sample per pixel",
              "supersampling": "render at 3× size, average down (vtkSSAAPass)",
              "MSAA": "8 coverage samples per pixel (llvmpipe caps at 4)",
              "FXAA": "fast approximate antialiasing, a post-process on edges"}

#: The gap between panels and the height of a caption, as labelled_row lays them out.
_GAP, _CAPTION = 6, 24

#: The triangle's corners in pixel coordinates (x right, y down).
_TRIANGLE = np.array([[14.0, 150.0], [150.0, 96.5], [150.0, 150.0]])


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
        """Offer the line's angle and width."""
        return [Slider("angle", 0.0, 60.0, 14.0, step=0.5, description="line angle (°)"),
                Slider("width", 0.25, 4.0, 1.0, step=0.25, description="line width (px)")]

    # Geometry in pixel coordinates: x to the right, y down, pixel (i, j) = [j, j+1]×[i, i+1].
    def line_ends(self) -> tuple[np.ndarray, np.ndarray]:
        """Return the line's two ends in pixel coordinates (x right, y down)."""
        t = np.radians(self.params["angle"])
        start = np.array([12.0, 20.0])
        return start, start + 136.0 * np.array([np.cos(t), np.sin(t)])

    def triangle(self) -> np.ndarray:
        """Return the triangle's corners in pixel coordinates (x right, y down)."""
        return _TRIANGLE.copy()

    def _line_polygon(self) -> np.ndarray:
        a, b = self.line_ends()
        d = (b - a) / np.hypot(*(b - a))
        n = np.array([-d[1], d[0]]) * self.params["width"] / 2
        return np.array([a + n, b + n, b - n, a - n])

    def _world(self, xy: np.ndarray) -> np.ndarray:
        height = self.size[1]
        return np.column_stack([xy[:, 0], height - xy[:, 1], np.zeros(len(xy))])

    def build(self, plotter: Any) -> None:
        """Add the line and the triangle as black, unlit actors, and a camera one pixel a unit."""
        import pyvista as pv
        from vtkmodules.vtkRenderingCore import vtkActor, vtkPolyDataMapper

        self.line = pv.PolyData(self._world(self._line_polygon()), [4, 0, 1, 2, 3])
        triangle = pv.PolyData(self._world(self.triangle()), [3, 0, 1, 2])
        for mesh in (self.line, triangle):  # black, unlit: plain VTK actors (add_mesh costs more)
            mapper = vtkPolyDataMapper()
            mapper.SetInputData(mesh)
            actor = vtkActor()
            actor.SetMapper(mapper)
            actor.GetProperty().SetColor(0.0, 0.0, 0.0)
            plotter.add_actor(actor, reset_camera=False)
        width, height = self.size
        place_camera(plotter, (width / 2, height / 2, 10.0), (width / 2, height / 2, 0.0),
                     ortho=height / 2, clipping=(1.0, 20.0))

    def update(self, **_: Any) -> None:
        """Move the line's quad to the current angle and width."""
        points = self.line.points  # pyvista_ndarray: its __setitem__ marks VTK's array modified
        points[:] = self._world(self._line_polygon())  # type: ignore[index]  # pyvista's stubs omit slices
        self.line.Modified()

    def coverage(self, *, samples: int | None = None) -> np.ndarray:
        """Return the ideal antialiased picture ``(H, W, 3)`` uint8 from exact pixel coverage.

        With `samples`, the line's coverage is estimated from `samples` × `samples` points
        a pixel instead, for a live view's first pass.
        """
        shape = self.size[::-1]
        a, b = self.line_ends()
        line = line_coverage(a, b, shape, width=self.params["width"]) if samples is None \
            else sampled_coverage(self._line_polygon(), shape, samples)
        covered = coverage_union(line, _triangle_coverage(tuple(shape)))
        grey = np.round((1.0 - covered) * 255).astype(np.uint8)
        return np.repeat(grey[..., None], 3, axis=-1)


@lru_cache(maxsize=4)
def _triangle_coverage(shape: tuple[int, int]) -> np.ndarray:
    """Return the triangle's exact coverage, computed once a size and kept on disk.

    The triangle never moves, and computing its coverage would cost a first frame most of
    its time.
    """
    from labkit.blending import raster
    from labkit.render._cache import cached_array

    covered = cached_array(f"antialias triangle {_TRIANGLE.tolist()} in {shape}",
                           lambda: polygon_coverage(_TRIANGLE, shape), code=(raster,))
    covered.flags.writeable = False
    return covered


class AntialiasComparison(Scene):
    """Every antialiasing method beside the exact coverage, live.

    The line's ``angle`` and ``width`` sliders move all five pictures at once.

    The top row shows each whole frame; the bottom row zooms `zoom`× into the middle of
    the line, where the methods differ. One window draws every method in turn (its
    antialiasing switched between frames, which gives each method's own window's picture
    exactly): every new window would compile its shaders anew, slow in software
    rendering. :meth:`cpu_render` is the exact-coverage picture.
    """

    preview_scale = 1  # its frame is five scenes' frames side by side
    orbit_params = ("angle", None)
    _CROP = 32

    def __init__(self, *, zoom: int = 5, **params: Any) -> None:
        self.zoom = check_int("zoom", zoom, minimum=1, maximum=5)
        self._window = AntialiasScene()  # draws every method, switched in _draw
        self._ssaa: Any = None  # the supersampling pass, made with the window
        self._last: dict[str, np.ndarray] = {}  # each method's last frame
        width, height = AntialiasScene.size
        panels = len(AA_METHODS) + 1
        # two rows of captioned panels, as labelled_row lays them out
        laid_out = (panels * (width + _GAP) - _GAP, 2 * (height + _CAPTION) + _GAP)
        size = params.pop("size", None)
        if size is not None and tuple(size) != laid_out:
            raise ValueError(f"size must be the panels' {laid_out}; got {size!r}")
        super().__init__(size=laid_out, **params)

    def controls(self) -> list[Control]:
        """Offer the antialias scene's sliders, which move every method's picture."""
        return AntialiasScene().controls()

    def build(self, plotter: Any) -> None:  # pragma: no cover - draws in its own window
        """Refuse: the comparison draws through its own AntialiasScene window."""
        raise NotImplementedError("AntialiasComparison renders through an AntialiasScene")

    def cpu_render(self, **changes: Any) -> np.ndarray:
        """Return the exact-coverage picture ``(H, W, 3)`` uint8 for the current parameters."""
        self.set(**changes)
        self._window.set(**self.params)
        return self._window.coverage()

    def render(self, **changes: Any) -> np.ndarray:
        """Draw every method in the one window and lay them out beside the exact coverage."""
        self.set(**changes)
        self._last = {method: self._draw(method) for method in AA_METHODS}
        return self._laid_out(self._last, self.cpu_render())

    def passes(self, **changes: Any) -> Iterator[np.ndarray | None]:
        """Draw a frame a render; the last frame is :meth:`render`'s exactly.

        First the first method's new frame beside the others' last ones and the line's
        coverage estimated from 4 × 4 points a pixel, then each other method's new frame
        in turn, then the exact coverage.
        """
        self.set(**changes)
        frames = dict(self._last)
        estimate = None
        for method in AA_METHODS:
            frames[method] = self._draw(method)
            if estimate is None:
                estimate = self._window.coverage(samples=4)
            if len(frames) == len(AA_METHODS):
                yield self._laid_out(frames, estimate)
        self._last = frames
        yield self._laid_out(frames, self.cpu_render())

    def _draw(self, method: str) -> np.ndarray:
        """`method`'s frame for the current parameters, in the one window."""
        window = self._window
        if self._ssaa is None:  # a new window: its first frame with one sample
            plotter = window.open()
            plotter.enable_anti_aliasing("ssaa")  # the pass make_plotter's "ssaa" sets
            self._ssaa = plotter.renderer.GetPass()
            plotter.renderer.SetPass(None)
            plain = window.render(**self.params)  # multisampling works after it
            if method == "none":
                return plain
        renderer = window.plotter.renderer
        renderer.SetPass(self._ssaa if method == "supersampling" else None)
        renderer.SetUseFXAA(method == "FXAA")
        window.plotter.ren_win.SetMultiSamples(MSAA_SAMPLES if method == "MSAA" else 0)
        return window.render(**self.params)

    def _laid_out(self, frames: dict[str, np.ndarray], exact: np.ndarray) -> np.ndarray:
        """Lay the methods' frames and `exact` out in their captioned panels.

        Below each panel is its crop around the line's middle, zoomed.
        """
        frames = {**frames, "exact coverage": exact}
        a, b = self._window.line_ends()
        centre = np.round((a + b) / 2).astype(int)
        width, height = AntialiasScene.size
        half, crop, zoom = self._CROP // 2, self._CROP, self.zoom
        x0, y0 = (int(np.clip(c - half, 0, width - crop)) for c in centre)
        canvas = _canvas(tuple(frames), zoom).copy()
        below = height + 2 * _CAPTION + _GAP
        for k, frame in enumerate(frames.values()):
            x = k * (width + _GAP)
            canvas[_CAPTION:_CAPTION + height, x:x + width] = frame
            x = k * (crop * zoom + _GAP)
            canvas[below:below + crop * zoom, x:x + crop * zoom] = np.repeat(np.repeat(
                frame[y0:y0 + crop, x0:x0 + crop], zoom, axis=0), zoom, axis=1)
        return canvas

    def close(self) -> None:
        """Close the one window every method draws in."""
        self._window.close()
        self._ssaa = None


def sampled_coverage(corners: np.ndarray, shape: tuple[int, int], n: int) -> np.ndarray:
    """Estimate a convex polygon's coverage from `n` × `n` points a pixel, ``(H, W)``.

    `corners` are in pixel coordinates, either winding. The estimate is within 1/n of the
    exact coverage where an edge crosses a pixel (a row of n points falls one side or the
    other), exact elsewhere. Only the pixels an edge crosses are sampled: a pixel whose four
    corners are inside is inside, one with its corners beyond an edge outside.

    Examples
    --------
    >>> sampled_coverage(np.array([[0, 0], [1.5, 0], [1.5, 1], [0, 1]]), (1, 2), 4)
    array([[1. , 0.5]])
    """
    height, width = shape
    x0, y0 = np.floor(np.clip(corners.min(axis=0), 0, [width, height])).astype(int)
    x1, y1 = np.ceil(np.clip(corners.max(axis=0), 0, [width, height])).astype(int)
    edges = np.roll(corners, -1, axis=0) - corners
    sign = np.sign(edges[0, 0] * edges[1, 1] - edges[0, 1] * edges[1, 0])

    def sides(xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
        """Each edge's side of the points (xs, ys), ``(edges, *shape)``: ≥ 0 inside."""
        return np.stack([sign * (edge[0] * (ys - corner[1]) - edge[1] * (xs - corner[0]))
                         for corner, edge in zip(corners, edges, strict=True)])

    grid = sides(np.arange(x0, x1 + 1.0)[None, :], np.arange(y0, y1 + 1.0)[:, None])
    at_corners = np.stack([grid[:, :-1, :-1], grid[:, 1:, :-1], grid[:, :-1, 1:],
                           grid[:, 1:, 1:]])
    block = np.all(at_corners >= 0, axis=(0, 1)).astype(float)
    i, j = np.nonzero((block == 0) & ~np.any(np.all(at_corners <= 0, axis=0), axis=0))
    offsets = (np.arange(n) + 0.5) / n
    inside = np.all(sides((x0 + j[:, None] + offsets)[:, None, :],
                          (y0 + i[:, None] + offsets)[:, :, None]) >= 0, axis=0)
    block[i, j] = inside.mean(axis=(1, 2))
    covered = np.zeros(shape)
    covered[y0:y1, x0:x1] = block
    return covered


@lru_cache(maxsize=2)
def _canvas(labels: tuple[str, ...], zoom: int) -> np.ndarray:
    """Return the comparison's frame with its captions and its panels white.

    Laid out as :func:`~labkit.render.gallery.labelled_row` and ``stack_rows`` do, made
    once a process and kept on disk: drawing a caption loads matplotlib's font, which a
    first frame should not wait for.
    """
    import PIL

    from labkit.render import gallery
    from labkit.render._cache import cached_array

    width, height = AntialiasScene.size
    crop = AntialiasComparison._CROP * zoom

    def make() -> np.ndarray:
        panel = np.full((height, width, 3), 255, np.uint8)
        tile = np.full((crop, crop, 3), 255, np.uint8)
        return stack_rows([labelled_row([panel] * len(labels), list(labels)),
                           labelled_row([tile] * len(labels),
                                        [f"{label}, {zoom}×" for label in labels])])

    canvas = cached_array(f"AntialiasComparison canvas {labels} {zoom}× Pillow "
                          f"{PIL.__version__}", make,
                          code=(gallery, sys.modules[__name__]))  # whole modules: no parsing
    canvas.flags.writeable = False
    return canvas
