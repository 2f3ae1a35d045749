"""Weighted blended order-independent transparency on the GPU (McGuire & Bavoil 2013).

Three renders of the same scene, through VTK's own passes:

1. the frame as usual with the translucent faces hidden: the opaque layer, 8-bit;
2. **accumulation**, into a float32 frame buffer cleared to 0 with
   ``blendFunc(ONE, ONE)``: each translucent fragment adds ``w·(α·C, α)`` with the
   paper's depth weight w (``blending_wboit.frag``); opaque surfaces write depth only;
3. **revealage**, into a float32 frame buffer cleared to white with
   ``blendFunc(ZERO, ONE_MINUS_SRC_COLOR)``: each fragment multiplies it by 1 − α.

VTK draws translucent actors with depth writes off after the opaque ones, which is what
the method needs, and its float frame buffer pass gives the float targets. The GL
blend function is set from the renderer's start event (VTK's own default would blend
*over*). The resolve, ``(Σ wαC / Σ wα)(1 − Π) + opaque · Π``, is done in numpy on the
two targets read back exactly, so the result is float arithmetic throughout, rounded
to 8 bits once.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from labkit.render.framebuffer import download, float_framebuffer_pass

__all__ = ["render_weighted_blended"]

_GL_ZERO, _GL_ONE, _GL_ONE_MINUS_SRC_COLOR = 0, 1, 0x0301


def _float_pass(plotter: Any, blend: tuple[int, int], background: tuple[float, ...]
                ) -> np.ndarray:
    renderer = plotter.renderer
    state = plotter.ren_win.GetState()

    def set_blend(*_: Any) -> None:
        state.vtkglBlendFuncSeparate(blend[0], blend[1], blend[0], blend[1])

    framebuffer = float_framebuffer_pass()
    plotter.set_background(background)
    observer = renderer.AddObserver("StartEvent", set_blend)
    renderer.SetPass(framebuffer)
    try:
        plotter.ren_win.Render()
        return download(framebuffer.GetColorTexture(), plotter)
    finally:
        renderer.RemoveObserver(observer)
        renderer.SetPass(None)
        framebuffer.ReleaseGraphicsResources(plotter.ren_win)


def render_weighted_blended(plotter: Any, effects: Sequence[Any], background: Any, *,
                            context: str = "weighted blended OIT") -> np.ndarray:
    """Render the plotter's scene with weighted blended OIT: ``(H, W, 3)`` uint8.

    `effects` are the :class:`labkit.render.effects.GLSLEffect` of every visible actor
    that takes part, each with an ``oitPass`` uniform (0 draws normally).
    """
    from labkit.render.plotter import grab

    renderer = plotter.renderer
    renderer.SetUseDepthPeeling(False)
    renderer.SetUseOIT(False)
    translucent = [a for a in renderer.GetActors() if a.GetVisibility()
                   and a.GetProperty().GetOpacity() < 1.0]

    def set_pass(number: int) -> None:
        for effect in effects:
            effect.set_uniforms(oitPass=number)

    # 1. the opaque layer: the frame without the translucent faces
    for actor in translucent:
        actor.SetVisibility(False)
    set_pass(0)
    plotter.set_background(background)
    opaque = grab(plotter, context=context).astype(np.float64) / 255.0
    for actor in translucent:
        actor.SetVisibility(True)
    try:
        set_pass(1)
        accum = _float_pass(plotter, (_GL_ONE, _GL_ONE), (0.0, 0.0, 0.0))
        set_pass(2)
        revealage = _float_pass(plotter, (_GL_ZERO, _GL_ONE_MINUS_SRC_COLOR),
                                (1.0, 1.0, 1.0))[..., :1]
    finally:
        set_pass(0)
        plotter.set_background(background)
    average = accum[..., :3] / np.maximum(accum[..., 3:], 1.0e-5)
    image = average * (1.0 - revealage) + opaque * revealage
    return np.round(np.clip(image, 0.0, 1.0) * 255).astype(np.uint8)
