"""Render-to-texture iteration on the GPU: two float textures, each pass reads the other.

The lecture's last GPGPU step keeps the data on the GPU between passes: draw a quad over
an n×m frame buffer whose colour is a float texture, with a fragment shader that reads
the texture the previous pass wrote, then swap the two. :class:`PingPong` does exactly
that and nothing more: one full-screen quad (``vtkOpenGLQuadHelper``), two one-channel
32-bit float textures (``GL_R32F``) each attached to its own frame buffer object, and
``imaging_pingpong.frag`` as the program.

It draws outside VTK's renderer on purpose. A ``vtkFramebufferPass`` around the
renderer (what :class:`~labkit.render.imaging.gpu.TexturePass` uses for one float
frame) also allocates a depth texture, clears both, and copies its float result into
the window's 8-bit buffer on every render: on llvmpipe three times the work of the
pass itself (192²: 3.2 ms a pass, against 1.0 ms here). The texture format matters too:
one channel moves a quarter of the bytes of RGBA.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit import imaging
from labkit._errors import RenderError
from labkit._validation import check_int
from labkit.render.effects import read_shader

__all__ = ["PingPong"]

_GL_R32F, _GL_RED, _GL_FLOAT = 0x822E, 0x1903, 0x1406
_GL_BLEND, _GL_DEPTH_TEST = 0x0BE2, 0x0B71

#: The declarations ``imaging_pingpong.frag`` reads, and VTK's varying under its name.
_DECLARATIONS = "uniform sampler2D source;\nuniform int copy_only;\nout vec4 fragOutput0;\n"


def _float_texture(window: Any, width: int, height: int,
                   values: NDArray[np.float32] | None = None) -> Any:
    """A ``GL_R32F`` texture of the window's context, nearest look-ups clamped at the
    edges; `values` (``(height, width)``, row 0 at the bottom) or uninitialised."""
    from vtkmodules.vtkCommonCore import VTK_FLOAT
    from vtkmodules.vtkRenderingOpenGL2 import vtkTextureObject

    texture = vtkTextureObject()
    texture.SetContext(window)
    texture.SetInternalFormat(_GL_R32F)
    texture.SetFormat(_GL_RED)
    texture.SetDataType(_GL_FLOAT)
    made = (texture.Allocate2D(width, height, 1, VTK_FLOAT) if values is None else
            texture.Create2DFromRaw(width, height, 1, VTK_FLOAT, values))
    if not made:
        raise RenderError(f"OpenGL could not make a {width}×{height} float texture "
                          "(GL_R32F); run `labkit doctor`")
    for setting in (texture.SetWrapS, texture.SetWrapT):
        setting(vtkTextureObject.ClampToEdge)
    for setting in (texture.SetMinificationFilter, texture.SetMagnificationFilter):
        setting(vtkTextureObject.Nearest)
    return texture


class PingPong:
    """Render-to-texture iteration: two float frame buffers, each pass reads the other.

    Each iteration draws the quad with ``imaging_pingpong.frag`` (the 4-neighbour
    average) into one texture while sampling the other, then the roles swap. Nothing
    returns to the CPU between iterations.

    Parameters
    ----------
    image : (H, W) array_like
        The starting texture.

    Examples
    --------
    The mean of each texel's four neighbours, the edges clamped:

    >>> with PingPong(np.eye(3)) as pp:
    ...     pp.run(1)
    ...     pp.result()
    array([[0.5, 0.5, 0. ],
           [0.5, 0. , 0.5],
           [0. , 0.5, 0.5]], dtype=float32)
    """

    def __init__(self, image: ArrayLike) -> None:
        from vtkmodules.vtkRenderingOpenGL2 import (
            vtkOpenGLFramebufferObject,
            vtkOpenGLQuadHelper,
            vtkOpenGLRenderUtilities,
        )

        from labkit.render.plotter import grab, make_plotter

        start = imaging.as_image("image", image)
        if start.ndim != 2:
            raise ValueError(f"image must be a 2-D luminance image; got shape {start.shape}")
        self.height, self.width = start.shape
        # the window only lends its OpenGL context (drawn once, so that it exists)
        self.plotter = make_plotter((self.width, self.height), background="black",
                                    lighting=None)
        try:
            grab(self.plotter, context="PingPong")
            window = self.window = self.plotter.ren_win
            window.MakeCurrent()
            bottom_first = np.ascontiguousarray(start[::-1], dtype=np.float32)
            self.start = _float_texture(window, self.width, self.height, bottom_first)
            self.textures = [_float_texture(window, self.width, self.height) for _ in "ab"]
            state = window.GetState()
            self.framebuffers = []
            for texture in self.textures:
                framebuffer = vtkOpenGLFramebufferObject()
                framebuffer.SetContext(window)
                state.PushFramebufferBindings()
                framebuffer.Bind()
                framebuffer.AddColorAttachment(0, texture)
                framebuffer.ActivateDrawBuffers(1)
                state.PopFramebufferBindings()
                self.framebuffers.append(framebuffer)
            self._vertex = vtkOpenGLRenderUtilities.GetFullScreenQuadVertexShader()
            self._fragment = (
                vtkOpenGLRenderUtilities.GetFullScreenQuadFragmentShaderTemplate()
                .replace("//VTK::FSQ::Decl", _DECLARATIONS)
                .replace("//VTK::FSQ::Impl", "vec2 tcoordVCVSOutput = texCoord;\n"
                         + read_shader("imaging_pingpong.frag")))
            self.quad = vtkOpenGLQuadHelper(window, self._vertex, self._fragment, "")
            self.program = window.GetShaderCache().ReadyShaderProgram(
                self._vertex, self._fragment, "")
            if self.program is None:
                from labkit.render._vtklog import drain

                raise RenderError("the ping-pong shader did not build: " + drain()[-800:])
        except BaseException:
            self.plotter.close()
            raise
        self.iterations = 0
        self._last = -1  # the texture holding the current state; -1: none drawn yet

    def run(self, iterations: int) -> None:
        """Run `iterations` passes from the starting image (0 shows the start)."""
        iterations = check_int("iterations", iterations, minimum=0)
        self.iterations = 0
        if iterations == 0:
            # 0 iterations still draws once, copying the start, so there is a texture
            self._pass(0, self.start, copy_only=1)
            self._last = 0
            return
        self.advance(iterations)

    def advance(self, count: int) -> None:
        """Run `count` more passes from the current texture: ``run(a)`` then
        ``advance(b)`` leaves exactly the texture ``run(a + b)`` does."""
        count = check_int("count", count, minimum=0)
        for k in range(self.iterations, self.iterations + count):
            self._pass(k % 2, self.start if k == 0 else self.textures[(k - 1) % 2])
        if count:
            self.iterations += count
            self._last = (self.iterations - 1) % 2

    def _pass(self, into: int, source: Any, copy_only: int = 0) -> None:
        window = self.window
        window.MakeCurrent()
        state = window.GetState()
        state.PushFramebufferBindings()
        try:
            self.framebuffers[into].Bind()
            state.vtkglViewport(0, 0, self.width, self.height)
            state.vtkglDisable(_GL_BLEND)
            state.vtkglDisable(_GL_DEPTH_TEST)
            window.GetShaderCache().ReadyShaderProgram(self.program)
            source.Activate()
            try:
                self.program.SetUniformi("source", source.GetTextureUnit())
                self.program.SetUniformi("copy_only", copy_only)
                self.quad.Render()
            finally:
                source.Deactivate()
        finally:
            state.PopFramebufferBindings()

    def finish(self) -> None:
        """Wait until the passes asked for are drawn (OpenGL queues them)."""
        self.window.WaitForCompletion()

    def result(self) -> NDArray[np.float32]:
        """The current texture, exactly, ``(H, W)`` float32, top row first."""
        from vtkmodules.vtkCommonCore import VTK_FLOAT

        if self._last < 0:
            raise RuntimeError("nothing has been drawn yet; call run() first")
        buffer = np.empty((self.height, self.width), np.float32)
        self.window.MakeCurrent()
        pixels = self.textures[self._last].Download()
        if pixels is None or not pixels.Download2D(VTK_FLOAT, buffer, [self.width, self.height],
                                                   1, [0, 0]):
            raise RenderError("OpenGL could not read the ping-pong texture back")
        return buffer[::-1].copy()

    def frame(self) -> NDArray[np.uint8]:
        """The current texture as an 8-bit frame buffer shows it (clamped to [0, 1],
        rounded to k/255), ``(H, W, 3)`` uint8, top row first."""
        grey = np.rint(255 * np.clip(self.result(), 0.0, 1.0)).astype(np.uint8)
        return np.repeat(grey[..., None], 3, axis=2)

    def close(self) -> None:
        if self.plotter is not None:
            self.window.MakeCurrent()
            for resource in (*self.framebuffers, *self.textures, self.start):
                resource.ReleaseGraphicsResources(self.window)
            self.quad.ReleaseGraphicsResources(self.window)
            self.plotter.close()
            self.plotter = None

    def __enter__(self) -> PingPong:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
