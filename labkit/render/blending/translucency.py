"""Translucency done six ways, beside the numpy ground truth.

The same geometry (cubet's cube, optionally with an opaque core, or two overlapping
quads) drawn with the depth test as cubet does, with the depth mask read-only, sorted
back to front, with depth peeling, with VTK's default order-independent transparency
(a weighted average, order-independent but not correct) and with weighted blended OIT
(McGuire & Bavoil 2013, :mod:`labkit.render.blending.gpu`), whose depth
weights bring the average closer to the sorted answer.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from labkit._validation import check_choice
from labkit.blending import back_to_front, composite_polygons, weighted_blended_oit
from labkit.blending.cube import (
    CUBE_COLORS,
    CUBE_FACES,
    NDC_CAMERA,
    NDC_DEPTH_RANGE,
    cubet_rotation,
    to_ndc,
    user_matrix,
)
from labkit.render.blending.common import quads
from labkit.render.controls import Control, Dropdown, Slider, Toggle
from labkit.render.plotter import place_camera
from labkit.render.scene import Scene

__all__ = ["DEPTH_RANGE", "METHODS", "QUAD_COLORS", "QUAD_FACES", "TranslucencyScene"]

#: The clip-space z at window depth 0 and 1 under ``NDC_CAMERA`` (the weights read it).
DEPTH_RANGE = NDC_DEPTH_RANGE

#: Method name → what it does, in the order the figures show them.
METHODS = {
    "depth test": "draw order, depth test and depth writes on (cubet)",
    "depth read-only": "opaque first, translucent in draw order with depthMask(false)",
    "sorted": "depth read-only, translucent faces sorted back to front",
    "depth peeling": "VTK's depth peeling (exact, several passes)",
    "VTK default (OIT)": "VTK's weighted-average order-independent transparency",
    "weighted blended OIT": "McGuire-Bavoil 2013: two float targets, depth-weighted sums",
}
#: Two quads in clip space: red farther (z = 0.2), blue nearer (z = −0.2), overlapping.
QUAD_FACES = np.array([
    [[-0.7, -0.7, 0.2], [0.3, -0.7, 0.2], [0.3, 0.3, 0.2], [-0.7, 0.3, 0.2]],
    [[-0.3, -0.3, -0.2], [0.7, -0.3, -0.2], [0.7, 0.7, -0.2], [-0.3, 0.7, -0.2]],
])
QUAD_COLORS = np.array([[1.0, 0.0, 0.0, 0.5], [0.0, 0.0, 1.0, 0.5]])
QUAD_FACES.flags.writeable = QUAD_COLORS.flags.writeable = False
_CORE_SCALE = 0.5
_CORE_COLORS = np.array([[g, g, g, 1.0] for g in (0.95, 0.8, 0.65, 0.5, 0.35, 0.2)])


class TranslucencyScene(Scene):
    """Translucent geometry rendered by one of :data:`METHODS`.

    Parameters: ``method``; ``geometry`` ("cube" or "two quads"); ``blue_first`` (the
    quads' draw order); ``opaque_core`` (an opaque cube of half the size inside the
    translucent one: opaque and translucent objects mixed); ``theta_x/y/z`` (the
    cube's angles, rotated as cubet does); ``gray_background`` (cubet's grey clear
    colour instead of white).
    """

    lighting = None

    def controls(self) -> list[Control]:
        """Offer the method, the geometry, the draw-order and core toggles, and the angles."""
        return [
            Dropdown("method", tuple(METHODS), "sorted", description="method"),
            Dropdown("geometry", ("cube", "two quads"), "cube", description="geometry"),
            Toggle("blue_first", False, description="draw blue quad first"),
            Toggle("opaque_core", True, description="opaque core"),
            Toggle("gray_background", False, description="grey background"),
            Slider("theta_x", 0, 360, 45, step=1, description="θx (°)"),
            Slider("theta_y", 0, 360, 45, step=1, description="θy (°)"),
            Slider("theta_z", 0, 360, 45, step=1, description="θz (°)"),
        ]

    def build(self, plotter: Any) -> None:
        """Add the opaque core and, for each geometry, a tested, a blended and an OIT actor."""
        from labkit.render.effects import GLSLEffect

        # The opaque core first: VTK draws opaque actors in the order they were added,
        # and the lecture draws opaque polygons before translucent ones.
        self.core = plotter.add_mesh(quads(CUBE_FACES * _CORE_SCALE, _CORE_COLORS),
                                     scalars="rgb", rgb=True, show_scalar_bar=False)
        self.oit_effects = [GLSLEffect(self.core, replacements=[dict(
            stage="fragment", tag="//VTK::Light::Impl", code="blending_oit_opaque.frag")],
            uniforms={"oitPass": 0})]
        self.meshes: dict[str, Any] = {}
        self.actors: dict[tuple[str, bool | str], Any] = {}
        for name, faces, colors in (("cube", CUBE_FACES, CUBE_COLORS),
                                    ("two quads", QUAD_FACES, QUAD_COLORS)):
            self.meshes[name] = mesh = quads(faces, colors)
            # Both actors draw the same mesh, so reordering its cells reorders both.
            tested = plotter.add_mesh(mesh, scalars="rgb", rgb=True, show_scalar_bar=False)
            GLSLEffect(tested, replacements=[dict(stage="fragment", tag="//VTK::Light::Impl",
                                                  code="blending_alpha.frag")],
                       uniforms={"faceAlpha": 0.5})
            self.actors[name, True] = tested
            self.actors[name, False] = plotter.add_mesh(mesh, scalars="rgb", rgb=True,
                                                        opacity=0.5, show_scalar_bar=False)
            # weighted blended OIT: the same translucent faces with the passes' shader
            weighted = plotter.add_mesh(mesh, scalars="rgb", rgb=True, opacity=0.5,
                                        show_scalar_bar=False)
            self.oit_effects.append(GLSLEffect(weighted, replacements=[dict(
                stage="fragment", tag="//VTK::Light::Impl", code="blending_wboit.frag")],
                uniforms={"oitPass": 0}))
            self.actors[name, "weighted"] = weighted
        # Depth peeling needs an alpha channel; it is switched on per frame in update.
        plotter.ren_win.SetAlphaBitPlanes(1)
        plotter.renderer.SetMaximumNumberOfPeels(8)
        plotter.renderer.SetOcclusionRatio(0.0)
        place_camera(plotter, **NDC_CAMERA)

    # -- geometry in clip space -------------------------------------------------------
    def rotation(self) -> np.ndarray:
        """Return the geometry's rotation: the cube's at the current angles, else none."""
        p = self.params
        if p["geometry"] != "cube":
            return np.eye(3)
        return cubet_rotation((p["theta_x"], p["theta_y"], p["theta_z"]))

    def polygons(self) -> tuple[np.ndarray, np.ndarray]:
        """Every polygon ``(P, 4, 3)`` in clip space and its RGBA, in draw order."""
        p = self.params
        if p["geometry"] == "cube":
            faces, colors = to_ndc(CUBE_FACES, self.rotation()), CUBE_COLORS
        else:
            order = [1, 0] if p["blue_first"] else [0, 1]
            faces, colors = QUAD_FACES[order], QUAD_COLORS[order]
        if p["opaque_core"] and p["geometry"] == "cube":
            core = to_ndc(CUBE_FACES, self.rotation(), _CORE_SCALE)
            faces, colors = np.concatenate([core, faces]), np.concatenate([_CORE_COLORS, colors])
        return faces, colors

    def _background(self) -> tuple[float, float, float]:
        return (0.5, 0.5, 0.5) if self.params["gray_background"] else (1.0, 1.0, 1.0)

    def update(self, *, method: str, geometry: str, blue_first: bool, opaque_core: bool,
               **_: Any) -> None:
        """Switch VTK's translucency method, reorder the faces as it needs, show its actors."""
        if method not in METHODS:
            known = ", ".join(repr(m) for m in METHODS)
            raise ValueError(f"method must be one of {known}; got {method!r}")
        plotter = self.plotter
        plotter.set_background(self._background())
        renderer = plotter.renderer
        renderer.SetUseDepthPeeling(method == "depth peeling")
        renderer.SetUseOIT(method == "VTK default (OIT)")
        rotation = self.rotation()
        matrix = user_matrix(rotation)
        faces, colors = (CUBE_FACES, CUBE_COLORS) if geometry == "cube" else (QUAD_FACES,
                                                                                QUAD_COLORS)
        order = np.arange(len(faces))
        if geometry == "two quads" and blue_first:
            order = order[::-1]
        if method == "sorted":
            order = order[back_to_front(to_ndc(faces[order], rotation))]
        mesh = self.meshes[geometry]
        mesh.points[:] = np.asarray(faces)[order].reshape(-1, 3)
        mesh.cell_data["rgb"][:] = np.round(colors[order, :3] * 255).astype(np.uint8)
        mesh.Modified()
        kind = {"depth test": True, "weighted blended OIT": "weighted"}.get(method, False)
        for (name, tested), actor in self.actors.items():
            actor.visibility = name == geometry and tested == kind
            actor.user_matrix = matrix
        self.core.visibility = bool(opaque_core and geometry == "cube")
        self.core.user_matrix = matrix

    def render(self, **changes: Any) -> np.ndarray:
        """Render by the chosen method; weighted blended OIT through its own GPU passes."""
        self.set(**changes)
        if self.params["method"] != "weighted blended OIT":
            return super().render()
        from labkit.render.blending.gpu import render_weighted_blended

        self.open()
        self.update(**self.params)
        return render_weighted_blended(self.plotter, self.oit_effects, self._background(),
                                       context=type(self).__name__)

    def cpu_render(self, *, mode: str = "sorted", **changes: Any) -> np.ndarray:
        """Compute the frame in numpy, ``(H, W, 3)`` uint8.

        ``mode="sorted"``: the correct image, per-pixel sorted compositing, which the
        "sorted" and "depth peeling" methods must match; ``mode="weighted blended OIT"``:
        what that method gives, the same arithmetic as its GPU passes.
        """
        check_choice("mode", mode, ("sorted", "weighted blended OIT"))
        self.set(**changes)
        faces, colors = self.polygons()
        if mode != "sorted":
            image = weighted_blended_oit(faces, colors, self.size[::-1],
                                         background=self._background(),
                                         depth_range=DEPTH_RANGE)
            return np.round(image * 255).astype(np.uint8)
        faces, colors = self.polygons()
        image = composite_polygons(faces, colors, self.size[::-1],
                                   background=self._background(), mode="sorted")
        return np.round(image * 255).astype(np.uint8)
