"""Lecture 4 on the GPU: fragments that are texels, float textures and frame buffers.

Also ping-pong render-to-texture and VTK's own image filters.

The lecture's trick: draw a rectangle covering an n×m window with an n×m texture, so
each fragment is exactly one texel and the fragment shader becomes an image operator.
:class:`TexturePass` builds that: an unlit quad in a parallel-projection camera framing
it pixel for pixel, float RGBA textures (``vtkTexture`` uploads float data with 3 or 4
components as ``RGBA32F``, with ``SetColorModeToDirectScalars``), and a fragment snippet
that replaces ``//VTK::TCoord::Impl`` — the tag where VTK would otherwise multiply the
colour by every texture it holds.

Reading results back:

* the window's own frame buffer is 8-bit RGBA: ``vtkRenderWindow.GetRGBAPixelData``
  with a float array only returns k/255, so the 8-bit path (:meth:`TexturePass.run`)
  is exact to 1/255 at best;
* a ``vtkFramebufferPass`` with ``Float32`` colour renders into a float texture, and
  :mod:`labkit.render.framebuffer` copies it into a numpy array *exactly*
  (:meth:`TexturePass.run_float`). That is how the GPGPU matrix
  sum comes back bit for bit.

Ping-pong (:class:`PingPong`), the lecture's last GPGPU step, keeps the data on the GPU
between passes: it draws a quad over a frame buffer whose colour is a float texture,
with a fragment shader that reads the texture the previous pass wrote, then swaps the
two. It draws outside VTK's renderer on purpose: the ``vtkFramebufferPass`` that
:class:`TexturePass` puts around the renderer also allocates and clears a depth texture
and copies its float result into the window's 8-bit buffer on every render, work a pass
whose result stays on the GPU does not need (``benchmarks/bench_imaging.py`` times a
ping-pong pass). One channel (``GL_R32F``) moves a quarter of the bytes of RGBA.
"""

from __future__ import annotations

import functools
import importlib
from collections.abc import Mapping
from types import SimpleNamespace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from labkit import imaging
from labkit._errors import RenderError
from labkit._validation import check_int
from labkit.render import textures
from labkit.render.effects import GLSLEffect, read_shader
from labkit.render.framebuffer import download, float_framebuffer_pass
from labkit.render.plotter import place_camera

__all__ = ["OPERATORS", "MatrixAdder", "PingPong", "TexturePass", "float_texture",
           "frame_texels", "glsl_operator", "gpgpu_add", "vtk_sobel"]

_GL_BLEND = 0x0BE2
_SNIPPET_TAG = "//VTK::TCoord::Impl"


#: The VTK classes used here, by module: ``import vtk`` would load all of VTK, which a
#: kernel's first frame would wait for.
_VTK_NAMES = {
    "vtkCommonCore": ("VTK_DOUBLE",),
    "vtkCommonDataModel": ("vtkImageData",),
    "vtkImagingGeneral": ("vtkImageSobel2D",),
    "vtkImagingMath": ("vtkImageMagnitude",),
    "vtkRenderingCore": ("vtkTexture",),
}


@functools.cache
def _vtk() -> SimpleNamespace:
    found = {}
    for module, names in _VTK_NAMES.items():
        loaded = importlib.import_module(f"vtkmodules.{module}")
        found.update({name: getattr(loaded, name) for name in names})
    return SimpleNamespace(**found)

#: The operators of ``imaging_operators.frag``, by the value of its ``op`` constant.
OPERATORS = {"original": 0, "enhance": 1, "sobel": 2, "pseudo-colour": 3}


def _rgba(values: ArrayLike) -> NDArray[np.float32]:
    """(H, W) → luminance in r, g, b with a = 1; (H, W, C≤4) padded to RGBA; top row first."""
    array = np.asarray(values)
    if array.dtype.kind in "biu":
        array = imaging.as_image("image", array)
    array = np.asarray(array, dtype=np.float32)
    if array.ndim == 2:
        out = np.repeat(array[..., None], 4, axis=2)
        out[..., 3] = 1.0
        return out
    if array.ndim != 3 or not 1 <= array.shape[2] <= 4:
        raise ValueError(f"image must be (H, W) or (H, W, C) with C ≤ 4; got {array.shape}")
    out = np.zeros((*array.shape[:2], 4), np.float32)
    out[..., 3] = 1.0
    if array.shape[2] == 1:
        out[..., :3] = array
    else:
        out[..., :array.shape[2]] = array
    return out


def float_texture(values: ArrayLike, *, interpolate: bool = False) -> Any:
    """Make a ``vtkTexture`` holding `values` as 32-bit floats (RGBA32F), edges clamped.

    Parameters
    ----------
    values : (H, W) or (H, W, C) array_like, C ≤ 4
        Row 0 on top (it becomes the top of the quad). A 2-D array fills r, g and b;
        missing channels are 0 and alpha 1. Any float values are kept: negative, large.
    interpolate : bool, default: False
        Nearest-texel look-ups by default, so one fragment reads exactly one texel.
    """
    rgba = _rgba(values)
    height, width = rgba.shape[:2]
    texture = textures.texture(rgba, origin="upper", interpolate=interpolate)
    texture._labkit_shape = (height, width)
    return texture


def _frame_quad(plotter: Any, width: int, height: int) -> Any:
    """Add a width×height quad framed pixel for pixel by a parallel camera; return it."""
    import pyvista as pv

    quad = pv.Plane(center=(width / 2, height / 2, 0.0), direction=(0, 0, 1), i_size=width,
                    j_size=height, i_resolution=1, j_resolution=1)
    actor = plotter.add_mesh(quad, color="white", lighting=False)
    # textures carrying data in alpha (packed values, or 0) must not make VTK treat the
    # quad as translucent: that moves it to the order-independent transparency pass
    actor.SetForceOpaque(True)
    frame_texels(plotter, height)
    return actor


def frame_texels(plotter: Any, height: int, every: int = 1) -> None:
    """Place the camera so that each pixel of the viewport shows one texel of the quad.

    The quad is :class:`TexturePass`-like (one world unit a texel, the window `height`
    texels high). With `every` = k > 1, a viewport of 1/k of the window's height shows
    every k-th texel exactly: its pixels' centres on the centres of texels k·i + k // 2
    (counted from the lower left), so one fragment reads one texel and its neighbours
    as the full frame's does at those texels. That is a preview's frame
    (:meth:`labkit.render.Scene.draw`): of a frame ``exact`` (top row first) whose size
    is a multiple of k, ``exact[::-1][k // 2::k, k // 2::k][::-1]``.
    """
    shift = 0.5 if every % 2 == 0 else 0.0  # pixel centres on texel centres
    rows = height // every * every
    across = plotter.ren_win.GetSize()[0] // every * every / 2 + shift
    up = rows / 2 + shift
    place_camera(plotter, (across, up, 10.0), (across, up, 0.0), ortho=rows / 2)


class TexturePass:
    r"""One fragment pass over an n×m texture on an n×m window.

    Parameters
    ----------
    width, height : int
        The window, equal to the texture size so fragments and texels correspond.
    fragment : str
        A shader snippet name (``"imaging_operators.frag"``) or GLSL source that sets
        ``fragOutput0`` from ``tcoordVCVSOutput`` and the textures.
    textures : mapping of str to array
        Sampler name → image, uploaded with :func:`float_texture`.
    uniforms : mapping, optional
        Initial uniforms (declared by VTK: do not declare them in the snippet).
    constants : mapping of str to int, optional
        Integers the snippet reads as ``const int`` (declared before it: do not declare
        them in the snippet either). Where a uniform would pick a branch, a constant
        lets the compiler drop the branches not taken: llvmpipe runs every side of an
        ``if`` on a uniform for every fragment, so a four-way choice costs all four.
        Each set of values is its own program, compiled the first time it is drawn
        and kept by VTK's shader cache; change them with :meth:`set_constants`.

    Examples
    --------
    >>> with TexturePass(4, 2, "fragOutput0 = texture(image, tcoordVCVSOutput);\n",
    ...                  {"image": np.eye(2, 4)}) as p:
    ...     p.run_float()[..., 0]
    array([[1., 0., 0., 0.],
           [0., 1., 0., 0.]], dtype=float32)
    """

    def __init__(self, width: int, height: int, fragment: str,
                 textures: Mapping[str, ArrayLike], uniforms: Mapping[str, Any] | None = None,
                 constants: Mapping[str, int] | None = None) -> None:
        from labkit.render.plotter import make_plotter

        self.width, self.height = int(width), int(height)
        self.plotter = make_plotter((self.width, self.height), background="black",
                                    lighting=None)
        self.actor = _frame_quad(self.plotter, self.width, self.height)
        # An image operator writes its result, it does not blend it: VTK leaves GL_BLEND on,
        # and in a float frame buffer an alpha above 1 (a packed fourth value) would scale
        # the colour. Turning blending off as each render starts keeps every channel as is.
        self.plotter.renderer.AddObserver("StartEvent", self._blending_off)
        self._code = fragment if "\n" in fragment else read_shader(fragment)
        self._constants = {name: int(value) for name, value in (constants or {}).items()}
        self.effect = GLSLEffect(self.actor, replacements=[
            dict(stage="fragment", tag="//VTK::Picking::Impl",
                 code="fragOutput0 = labkit_result;\n  //VTK::Picking::Impl\n")],
            uniforms=dict(uniforms or {}))
        self._replace_snippet()
        self._float_pass: Any = None
        self._shown = False
        for name, values in textures.items():
            self.set_texture(name, values)

    def _replace_snippet(self) -> None:
        # VTK discards fragments whose alpha is <= 0 right after the texture tag; a packed
        # fourth value may be 0 or negative, so the result waits in labkit_result and is
        # written after that test.
        declared = "".join(f"  const int {name} = {value};\n"
                           for name, value in self._constants.items())
        self.effect.shader_property.ClearFragmentShaderReplacement(_SNIPPET_TAG, True)
        self.effect.replace(stage="fragment", tag=_SNIPPET_TAG, code=(
            declared + self._code
            + "\n  vec4 labkit_result = fragOutput0;\n  fragOutput0.a = 1.0;\n"))

    def set_constants(self, **values: int) -> None:
        """Change the snippet's constants (see `constants`); unknown names are an error."""
        unknown = sorted(set(values) - set(self._constants))
        if unknown:
            raise TypeError(f"constants must be among {sorted(self._constants)}; "
                            f"got {', '.join(unknown)}")
        values = {name: int(value) for name, value in values.items()}
        if any(self._constants[name] != value for name, value in values.items()):
            self._constants.update(values)
            self._replace_snippet()

    def frame_viewport(self, size: tuple[int, int]) -> None:
        """Frame the quad for a viewport of `size` (width, height).

        The window's size shows one texel a pixel, a preview's 1/k of it every k-th texel
        (:func:`frame_texels`). A scene drawn by a pass calls it from its
        :meth:`~labkit.render.Scene.drawn_size`.
        """
        frame_texels(self.plotter, self.height, every=round(self.height / size[1]))

    def _blending_off(self, *_: Any) -> None:
        self.plotter.ren_win.GetState().vtkglDisable(_GL_BLEND)

    def set_texture(self, name: str, values: ArrayLike | Any) -> None:
        """Bind an image (uploaded as float) or a ready ``vtkTexture`` as sampler `name`."""
        texture = values if hasattr(values, "GetTextureUnit") else float_texture(values)
        shape = getattr(texture, "_labkit_shape", None)
        if shape is not None and shape != (self.height, self.width):
            raise ValueError(f"texture {name} must be {self.height}×{self.width} to match the "
                             f"window, one texel a fragment; got {shape[0]}×{shape[1]}")
        self.effect.set_texture(name, texture)

    def set_uniforms(self, **values: Any) -> None:
        """Set the snippet's uniforms (VTK declares them)."""
        self.effect.set_uniforms(**values)

    def _render(self) -> None:
        from labkit.render.plotter import grab

        if not self._shown:
            grab(self.plotter, context="TexturePass")   # first show, and compile checks
            self._shown = True
        else:
            self.plotter.ren_win.Render()

    def run(self, **uniforms: Any) -> NDArray[np.uint8]:
        """Render through the window's 8-bit frame buffer: ``(H, W, 3)`` uint8, top first."""
        from labkit.render.plotter import grab

        self.plotter.renderer.SetPass(None)
        if uniforms:
            self.set_uniforms(**uniforms)
        self._shown = True
        return grab(self.plotter, context="TexturePass")

    def run_float(self, **uniforms: Any) -> NDArray[np.float32]:
        """Render into a float frame buffer and read it back exactly.

        Returns ``(H, W, 4)`` float32, top row first.
        """
        if uniforms:
            self.set_uniforms(**uniforms)
        if self._float_pass is None:
            self._float_pass = float_framebuffer_pass()
        self.plotter.renderer.SetPass(self._float_pass)
        self._render()
        return download(self._float_pass.GetColorTexture(), self.plotter)

    def close(self) -> None:
        """Close the pass's window."""
        if self.plotter is not None:
            self.plotter.renderer.SetPass(None)
            self.plotter.close()
            self.plotter = None

    def __enter__(self) -> TexturePass:
        """Use the pass in a ``with`` block, which closes it."""
        return self

    def __exit__(self, *exc: object) -> None:
        """Close the pass."""
        self.close()


def glsl_operator(img: ArrayLike, operator: str = "sobel", *, gain: float = 1.0,
                  centre: float = 2.0, spacing: float = 1.0) -> NDArray[np.uint8]:
    """One lecture operator as a GLSL pass on an n×m window (a one-off; scenes reuse theirs).

    Returns the 8-bit frame, ``(H, W, 3)`` uint8: the shader's output clamped to [0, 1].
    """
    from labkit._validation import check_choice

    check_choice("operator", operator, OPERATORS)
    rgba = _rgba(img)
    with TexturePass(rgba.shape[1], rgba.shape[0], "imaging_operators.frag",
                     {"image": rgba}, constants={"op": OPERATORS[operator]},
                     uniforms=dict(gain=float(gain), centre=float(centre),
                                   spacing=float(spacing))) as gpu:
        return gpu.run()


def gpgpu_add(A: ArrayLike, B: ArrayLike, *, packed: bool = False) -> NDArray[np.float32]:
    """Add two matrices on the GPU: two float textures, one fragment pass, exact read-back.

    Parameters
    ----------
    A, B : (H, W) array_like
        Same shape; with ``packed=True`` W must be a multiple of 4 and four entries go
        into each RGBA texel (:func:`labkit.imaging.pack_rgba`), a quarter of the
        fragments.

    Returns
    -------
    (H, W) ndarray of float32, equal to ``float32(A) + float32(B)`` bit for bit.
    """
    with MatrixAdder(np.shape(A), packed=packed) as adder:
        return adder.add(A, B)


class MatrixAdder:
    """A reusable GPGPU adder for matrices of one shape (see :func:`gpgpu_add`)."""

    def __init__(self, shape: tuple[int, ...], *, packed: bool = False) -> None:
        if len(shape) != 2:
            raise ValueError(f"A must be a 2-D matrix; got shape {tuple(shape)}")
        self.shape, self.packed = (int(shape[0]), int(shape[1])), bool(packed)
        if packed and self.shape[1] % 4:
            raise ValueError(f"A must have a width that is a multiple of 4 to pack RGBA; got "
                             f"shape {self.shape}")
        width = self.shape[1] // 4 if packed else self.shape[1]
        # the textures arrive with the first add()
        self.gpu = TexturePass(width, self.shape[0], "imaging_add.frag", {})

    def _layout(self, name: str, M: ArrayLike) -> NDArray[np.float32]:
        array = imaging.as_image(name, M) if np.asarray(M).dtype.kind in "biu" else \
            np.asarray(M, dtype=np.float32)
        array = np.asarray(array, dtype=np.float32)
        if array.shape != self.shape:
            raise ValueError(f"{name} must have shape {self.shape}; got {array.shape}")
        if self.packed:
            return imaging.pack_rgba(array).astype(np.float32)
        texels = np.zeros((*self.shape, 4), np.float32)
        texels[..., 0] = array
        return texels

    def add(self, A: ArrayLike, B: ArrayLike) -> NDArray[np.float32]:
        """Return ``float32(A) + float32(B)``, added by one fragment pass, read back exactly."""
        self.gpu.set_texture("matA", self._layout("A", A))
        self.gpu.set_texture("matB", self._layout("B", B))
        texels = self.gpu.run_float()
        if self.packed:
            return imaging.unpack_rgba(texels).astype(np.float32)
        return texels[..., 0].copy()

    def close(self) -> None:
        """Close the adder's pass."""
        self.gpu.close()

    def __enter__(self) -> MatrixAdder:
        """Use the adder in a ``with`` block, which closes it."""
        return self

    def __exit__(self, *exc: object) -> None:
        """Close the adder."""
        self.close()


_GL_R32F, _GL_RED, _GL_FLOAT = 0x822E, 0x1903, 0x1406
_GL_DEPTH_TEST = 0x0B71

#: The declarations ``imaging_pingpong.frag`` reads, and VTK's varying under its name.
_PINGPONG_DECLARATIONS = ("uniform sampler2D source;\nuniform int copy_only;\n"
                          "out vec4 fragOutput0;\n")


def _r32f_texture(window: Any, width: int, height: int,
                  values: NDArray[np.float32] | None = None) -> Any:
    """Make a ``GL_R32F`` texture in the window's context, nearest look-ups, edges clamped.

    It holds `values` (``(height, width)``, row 0 at the bottom), or is left uninitialised.
    """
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
            self.start = _r32f_texture(window, self.width, self.height, bottom_first)
            self.textures = [_r32f_texture(window, self.width, self.height) for _ in "ab"]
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
                .replace("//VTK::FSQ::Decl", _PINGPONG_DECLARATIONS)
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
        """Run `count` more passes from the current texture.

        ``run(a)`` then ``advance(b)`` leaves exactly the texture ``run(a + b)`` does.
        """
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
        """Read the current texture back exactly: ``(H, W)`` float32, top row first."""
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
        """Return the current texture as an 8-bit frame buffer shows it.

        Clamped to [0, 1] and rounded to k/255: ``(H, W, 3)`` uint8, top row first.
        """
        grey = np.rint(255 * np.clip(self.result(), 0.0, 1.0)).astype(np.uint8)
        return np.repeat(grey[..., None], 3, axis=2)

    def close(self) -> None:
        """Free the textures, frame buffers and quad, and close the window."""
        if self.plotter is not None:
            self.window.MakeCurrent()
            for resource in (*self.framebuffers, *self.textures, self.start):
                resource.ReleaseGraphicsResources(self.window)
            self.quad.ReleaseGraphicsResources(self.window)
            self.plotter.close()
            self.plotter = None

    def __enter__(self) -> PingPong:
        """Use the ping-pong in a ``with`` block, which closes it."""
        return self

    def __exit__(self, *exc: object) -> None:
        """Close the ping-pong."""
        self.close()

def vtk_sobel(img: ArrayLike) -> NDArray[np.float64]:
    """Return the gradient magnitude by VTK's own image filters, ``(H, W)`` float64.

    The filters are ``vtkImageSobel2D`` then ``vtkImageMagnitude``.

    ``vtkImageSobel2D`` weights the 1-2-1 kernel by 1/8 (a derivative per unit spacing),
    so this is :func:`labkit.imaging.sobel` divided by 8 — up to the border, where VTK
    repeats the edge too.
    """
    vtk = _vtk()
    from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy

    image = imaging.as_image("img", img)
    if image.ndim != 2:
        raise ValueError(f"img must be a 2-D luminance image; got shape {image.shape}")
    height, width = image.shape
    data = vtk.vtkImageData()
    data.SetDimensions(width, height, 1)
    data.GetPointData().SetScalars(numpy_to_vtk(np.ascontiguousarray(image[::-1]).ravel(),
                                                deep=True, array_type=vtk.VTK_DOUBLE))
    sobel = vtk.vtkImageSobel2D()
    sobel.SetInputData(data)
    magnitude = vtk.vtkImageMagnitude()
    magnitude.SetInputConnection(sobel.GetOutputPort())
    magnitude.Update()
    out = vtk_to_numpy(magnitude.GetOutput().GetPointData().GetScalars())
    return out.reshape(height, width)[::-1].astype(np.float64)
