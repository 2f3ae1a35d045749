"""``cubet``: the lecture's translucent cube, drawn in draw order with the depth test on."""

from __future__ import annotations

from typing import Any

import numpy as np

from labkit.blending import canvas_on_page, composite_polygons
from labkit.blending.cube import (
    CUBE_COLORS,
    CUBE_FACES,
    NDC_CAMERA,
    cubet_rotation,
    to_ndc,
    user_matrix,
)
from labkit.render.blending.common import cube_mesh
from labkit.render.controls import Button, Control, Dropdown, Play, Slider, Toggle
from labkit.render.plotter import place_camera
from labkit.render.scene import Scene

__all__ = ["CUBET_VIEWS", "CubetScene"]

_AXES = ("x", "y", "z")
#: What the view shows: the frame buffer's RGB, or the canvas composited with a white page.
CUBET_VIEWS = ("frame buffer", "as the page shows it")


class CubetScene(Scene):
    """The ``cubet`` demo as the lecture runs it.

    A ±0.5 cube of six faces, all α = 0.5, in the draw order z+ red, x+ yellow, y− green,
    y+ cyan, z− blue, x− magenta, no projection, rotation ``rz·ry·rx`` with θ starting
    at (45, 45, 45) and turning 2° a frame about the chosen axis, grey (0.5) clear
    colour, blending ``(SRC_ALPHA, ONE_MINUS_SRC_ALPHA)``, depth test on, no
    ``depthMask(false)`` and no sorting.

    Parameters: ``theta_x``, ``theta_y``, ``theta_z`` (the starting angles),
    ``axis`` ("x", "y", "z"), ``rotating``, ``depth_test``, ``frame``, ``alpha`` (every
    face's α, 0.5 in the lecture) and ``view`` (:data:`CUBET_VIEWS`).

    ``view="as the page shows it"``: a WebGL canvas is composited with the page behind
    it, premultiplied by default, and cubet's ``blendFunc`` lowers the canvas α too
    (0.75 after one face of α 0.5 over the opaque clear colour, 0.625 after two), so a
    white page shows ``rgb + (1 − α)·white``: the orange overlap of red and yellow turns
    pale yellow, (255, 255, 128). VTK blends α with factors of its own, so the canvas α
    is the numpy replay's (:func:`labkit.blending.composite_polygons` with an RGBA clear
    colour), applied to VTK's frame.

    With the depth test on, a face drawn early writes depth and hides the faces drawn
    after it that lie behind it: those are never blended, so the colours depend on the
    draw order; :meth:`cpu_render` computes what it shows, and ``cpu_render(mode="sorted")``
    the correct picture.
    """

    background = (0.5, 0.5, 0.5)
    lighting = None

    def __init__(self, **params: Any) -> None:
        self._spin = np.zeros(3)  # degrees the played frames have turned each axis
        super().__init__(**params)

    def advance(self, before: dict[str, Any]) -> None:
        """Turn the chosen axis 2° for every frame played while rotating."""
        p = self.params
        played = int(p["frame"]) - int(before["frame"])
        if p["rotating"] and played > 0:
            self._spin[_AXES.index(p["axis"])] += 2.0 * played

    def controls(self) -> list[Control]:
        """Offer the lecture's start angles, axis, toggles, α, view, play control and buttons."""
        return [
            Slider("theta_x", 0, 360, 45, step=1, description="θx start (°)"),
            Slider("theta_y", 0, 360, 45, step=1, description="θy start (°)"),
            Slider("theta_z", 0, 360, 45, step=1, description="θz start (°)"),
            Dropdown("axis", _AXES, "x", description="axis"),
            Toggle("rotating", True, description="rotating (while playing)"),
            Toggle("depth_test", True, description="depth test (hidden-surface removal)"),
            Slider("alpha", 0.05, 1.0, 0.5, step=0.05, description="face α"),
            Dropdown("view", CUBET_VIEWS, CUBET_VIEWS[0], description="show"),
            Play("frame", 0, 100_000, 0, interval_ms=40),
            Button("Rotate X", "axis", "x"),
            Button("Rotate Y", "axis", "y"),
            Button("Rotate Z", "axis", "z"),
            Button("Toggle Rotation", "rotating"),
            Button("Toggle Hidden Surface Removal", "depth_test"),
        ]

    def build(self, plotter: Any) -> None:
        """Add the cube twice: depth-tested and blended as cubet does, and blended in draw order."""
        from labkit.render.effects import GLSLEffect

        mesh = cube_mesh()
        # With the depth test: an opaque-pass actor whose fragments carry α = 0.5, so
        # VTK tests and writes depth and blends, exactly like cubet.
        self.tested = plotter.add_mesh(mesh, scalars="rgb", rgb=True, show_scalar_bar=False)
        self.effect = GLSLEffect(
            self.tested, replacements=[dict(stage="fragment", tag="//VTK::Light::Impl",
                                            code="blending_alpha.frag")],
            uniforms={"faceAlpha": 0.5})
        # Without it: a translucent actor (VTK leaves the depth buffer alone for those)
        # with order-independent transparency off, so faces blend in draw order.
        self.untested = plotter.add_mesh(mesh.copy(), scalars="rgb", rgb=True, opacity=0.5,
                                         show_scalar_bar=False)
        plotter.renderer.SetUseOIT(False)
        place_camera(plotter, **NDC_CAMERA)

    def theta(self) -> tuple[float, float, float]:
        """Return the current angles: the starting ones plus what the played frames added."""
        p, spin = self.params, self._spin
        return (p["theta_x"] + spin[0], p["theta_y"] + spin[1], p["theta_z"] + spin[2])

    def update(self, *, depth_test: bool, alpha: float, **_: Any) -> None:
        """Rotate both actors, show the one the depth-test toggle picks, and set α."""
        matrix = user_matrix(cubet_rotation(self.theta()))
        for actor in (self.tested, self.untested):
            actor.user_matrix = matrix
        self.tested.visibility = bool(depth_test)
        self.untested.visibility = not depth_test
        self.effect.set_uniforms(faceAlpha=float(alpha))
        # An opacity of 1 would move the actor into VTK's opaque pass, depth test and all;
        # 0.999 keeps it translucent and differs from 1 by a quarter of an 8-bit level.
        self.untested.prop.opacity = min(float(alpha), 0.999)

    def render(self, **changes: Any) -> np.ndarray:
        """Return the frame as the frame buffer holds it, or as the page shows the canvas."""
        frame = super().render(**changes)
        if self.params["view"] == CUBET_VIEWS[0]:
            return frame
        alpha = self.canvas_alpha(frame.shape[:2])  # a preview's frame is smaller
        page = canvas_on_page(np.dstack([frame / 255.0, alpha]))
        return np.round(page * 255).astype(np.uint8)

    def colors(self) -> np.ndarray:
        """Return the faces' RGBA ``(6, 4)`` in draw order, with the current α."""
        colors = CUBE_COLORS.copy()
        colors[:, 3] = self.params["alpha"]
        return colors

    def canvas_alpha(self, shape: tuple[int, int] | None = None) -> np.ndarray:
        """Return the canvas α ``(H, W)`` that cubet's blending leaves, replayed in numpy.

        `shape` (H, W) asks for another resolution than the scene's.
        """
        mode = "depth test" if self.params["depth_test"] else "no depth test"
        canvas = composite_polygons(self.faces_ndc(), self.colors(),
                                    self.size[::-1] if shape is None else tuple(shape),
                                    background=(*self.background, 1.0), mode=mode)
        return canvas[..., 3]

    def faces_ndc(self) -> np.ndarray:
        """Return the six faces ``(6, 4, 3)`` in clip space at the current angles."""
        return to_ndc(CUBE_FACES, cubet_rotation(self.theta()))

    def cpu_render(self, *, mode: str | None = None, **changes: Any) -> np.ndarray:
        """Compute the frame in numpy, ``(H, W, 3)`` uint8.

        By default it is what the render shows (the draw-order pipeline, ``"depth test"``
        or ``"no depth test"`` as ``depth_test`` says); ``mode="sorted"`` gives the correct
        picture instead. As the frame buffer holds it or as the page shows it, following
        ``view``.
        """
        self.set(**changes)
        if mode is None:
            mode = "depth test" if self.params["depth_test"] else "no depth test"
        image = composite_polygons(self.faces_ndc(), self.colors(), self.size[::-1],
                                   background=(*self.background, 1.0), mode=mode)
        if self.params["view"] != CUBET_VIEWS[0]:
            image = canvas_on_page(image)[..., :3]
        return np.round(image[..., :3] * 255).astype(np.uint8)
