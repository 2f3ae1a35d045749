"""Antialiasing of a thin line and a polygon edge: VTK's methods beside exact coverage."""

from __future__ import annotations

from collections.abc import Iterator
from functools import lru_cache
from typing import Any

import numpy as np

from labkit._validation import check_choice
from labkit.blending import coverage_union, line_coverage, polygon_coverage
from labkit.render.controls import Control, Slider
from labkit.render.gallery import labelled_row, stack_rows
from labkit.render.plotter import place_camera
from labkit.render.scene import Scene

__all__ = ["AA_METHODS", "AntialiasComparison", "AntialiasScene"]

#: Method name → what VTK does.
AA_METHODS = {"none": "one sample per pixel",
              "supersampling": "render at 3× size, average down (vtkSSAAPass)",
              "MSAA": "8 coverage samples per pixel (llvmpipe caps at 4)",
              "FXAA": "fast approximate antialiasing, a post-process on edges"}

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
        return [Slider("angle", 0.0, 60.0, 14.0, step=0.5, description="line angle (°)"),
                Slider("width", 0.25, 4.0, 1.0, step=0.25, description="line width (px)")]

    # Geometry in pixel coordinates: x to the right, y down, pixel (i, j) = [j, j+1]×[i, i+1].
    def line_ends(self) -> tuple[np.ndarray, np.ndarray]:
        t = np.radians(self.params["angle"])
        start = np.array([12.0, 20.0])
        return start, start + 136.0 * np.array([np.cos(t), np.sin(t)])

    def triangle(self) -> np.ndarray:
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

    def coverage(self, *, samples: int | None = None) -> np.ndarray:
        """The ideal antialiased picture ``(H, W, 3)`` uint8 from exact pixel coverage
        (with `samples`: the line's coverage estimated from `samples` × `samples`
        points a pixel instead, for a live view's first pass)."""
        shape = self.size[::-1]
        a, b = self.line_ends()
        line = line_coverage(a, b, shape, width=self.params["width"]) if samples is None \
            else _sampled_coverage(self._line_polygon(), shape, samples)
        covered = coverage_union(line, _triangle_coverage(tuple(shape)))
        grey = np.round((1.0 - covered) * 255).astype(np.uint8)
        return np.repeat(grey[..., None], 3, axis=-1)


@lru_cache(maxsize=4)
def _triangle_coverage(shape: tuple[int, int]) -> np.ndarray:
    """The triangle's exact coverage: it never moves, so it is computed once a size."""
    return polygon_coverage(_TRIANGLE, shape)


def _sampled_coverage(corners: np.ndarray, shape: tuple[int, int], n: int) -> np.ndarray:
    """The fraction of `n` × `n` points a pixel inside the convex polygon `corners`
    (pixel coordinates, either winding), ``(H, W)``: within 1/n of the exact coverage
    where an edge crosses a pixel (a row of n points falls one side or the other),
    exact elsewhere."""
    height, width = shape
    x0, y0 = np.floor(np.clip(corners.min(axis=0), 0, [width, height])).astype(int)
    x1, y1 = np.ceil(np.clip(corners.max(axis=0), 0, [width, height])).astype(int)
    offsets = (np.arange(n) + 0.5) / n
    xs = (np.arange(x0, x1)[:, None] + offsets).ravel()
    ys = (np.arange(y0, y1)[:, None] + offsets).ravel()
    inside = np.ones((len(ys), len(xs)), bool)
    edges = np.roll(corners, -1, axis=0) - corners
    sign = np.sign(edges[0, 0] * edges[1, 1] - edges[0, 1] * edges[1, 0])
    for corner, edge in zip(corners, edges, strict=True):  # left of every edge
        side = edge[0] * (ys[:, None] - corner[1]) - edge[1] * (xs[None, :] - corner[0])
        inside &= sign * side >= 0
    covered = np.zeros(shape)
    covered[y0:y1, x0:x1] = inside.reshape(y1 - y0, n, x1 - x0, n).mean(axis=(1, 3))
    return covered


class AntialiasComparison(Scene):
    """Every antialiasing method beside the exact coverage, live: the line's ``angle``
    and ``width`` sliders move all five pictures at once.

    The top row shows each whole frame; the bottom row zooms `zoom`× into the middle of
    the line, where the methods differ. One plotter per method (the setting is fixed
    when a window is made); :meth:`reference` is the exact-coverage picture.
    """

    preview_scale = 1  # its frame is five scenes' frames side by side
    orbit_params = ("angle", None)
    _CROP = 32

    def __init__(self, *, zoom: int = 5, **params: Any) -> None:
        self.zoom = zoom
        self.views = {method: AntialiasScene(method) for method in AA_METHODS}
        self._last: dict[str, np.ndarray] = {}  # each method's last frame
        width, height = AntialiasScene.size
        panels = len(AA_METHODS) + 1
        # two rows of captioned panels, as labelled_row lays them out
        laid_out = (panels * width + 6 * (panels - 1), 2 * (height + 24) + 6)
        size = params.pop("size", None)
        if size is not None and tuple(size) != laid_out:
            raise ValueError(f"size must be the panels' {laid_out}; got {size!r}")
        super().__init__(size=laid_out, **params)

    def controls(self) -> list[Control]:
        return AntialiasScene().controls()

    def build(self, plotter: Any) -> None:  # pragma: no cover - draws with its own scenes
        raise NotImplementedError("AntialiasComparison renders through one scene per method")

    def reference(self, **changes: Any) -> np.ndarray:
        """The exact-coverage picture ``(H, W, 3)`` uint8 for the current parameters."""
        self.set(**changes)
        first = next(iter(self.views.values()))
        first.set(**self.params)
        return first.coverage()

    def render(self, **changes: Any) -> np.ndarray:
        self.set(**changes)
        self._last = {m: view.render(**self.params) for m, view in self.views.items()}
        return self._laid_out(self._last, self.reference())

    def passes(self, **changes: Any) -> Iterator[np.ndarray | None]:
        """A frame a render: first the first method's new frame beside the others' last
        ones and the line's coverage estimated from 4 × 4 points a pixel, then each other
        method's new frame in turn, then the exact coverage (most of the work): the last
        frame is :meth:`render`'s exactly."""
        self.set(**changes)
        first = next(iter(self.views.values()))
        first.set(**self.params)
        frames = dict(self._last) if self._last else {}
        for k, (method, view) in enumerate(self.views.items()):
            frames[method] = view.render(**self.params)
            if k == 0:
                estimate = first.coverage(samples=4)
            if len(frames) == len(self.views):
                yield self._laid_out(frames, estimate)
        self._last = frames
        yield self._laid_out(frames, self.reference())

    def _laid_out(self, frames: dict[str, np.ndarray], exact: np.ndarray) -> np.ndarray:
        frames = {**frames, "exact coverage": exact}
        a, b = next(iter(self.views.values())).line_ends()
        centre = np.round((a + b) / 2).astype(int)
        half, limit = self._CROP // 2, AntialiasScene.size[0] - self._CROP
        x0, y0 = (int(np.clip(c - half, 0, limit)) for c in centre)
        crops = [np.kron(f[y0:y0 + self._CROP, x0:x0 + self._CROP],
                         np.ones((self.zoom, self.zoom, 1), np.uint8)) for f in frames.values()]
        return stack_rows([labelled_row(list(frames.values()), list(frames)),
                       labelled_row(crops, [f"{m}, {self.zoom}×" for m in frames])])

    def close(self) -> None:
        for view in self.views.values():
            view.close()
