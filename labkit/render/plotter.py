"""The one place labkit makes off-screen plotters and reads their pixels back."""

from __future__ import annotations

from typing import Any, Literal

import numpy as np

from labkit._errors import RenderError
from labkit.render._backend import configure
from labkit.render._shaderlog import raise_for_shader_errors
from labkit.render._vtklog import drain, errors

__all__ = ["Lighting", "course_theme", "grab", "make_plotter", "place_camera"]

#: The lights a plotter can start with (PyVista's names); None leaves it unlit.
Lighting = Literal["light kit", "three lights"] | None

_ANTI_ALIASING = (False, "msaa", "ssaa", "fxaa")
#: The multisampling of an ``anti_aliasing="msaa"`` window (llvmpipe's most); a scene
#: that switches a window's antialiasing itself sets the same.
MSAA_SAMPLES = 4


def course_theme() -> Any:
    """Return a fixed PyVista theme, so renders do not depend on a user's global theme."""
    import pyvista as pv

    theme = pv.themes.DocumentTheme()
    theme.multi_samples = 0
    theme.anti_aliasing = None
    theme.smooth_shading = False
    theme.lighting = True
    theme.show_scalar_bar = False
    theme.background = "white"
    theme.color = "lightgrey"
    theme.font.family = "arial"
    return theme


def make_plotter(size: tuple[int, int] = (512, 512), *, background: Any = "white",
                 anti_aliasing: bool | str = False, lighting: Lighting = "light kit") -> Any:
    """Return an off-screen ``pyvista.Plotter`` with the course's settings.

    Parameters
    ----------
    size : (int, int), default: (512, 512)
        Window width and height in pixels.
    background : color, default: "white"
    anti_aliasing : {False, "msaa", "ssaa", "fxaa"}, default: False
        Off unless asked: multisampling leaves depth peeling blank (see
        ``labkit/render/README.md``) and costs three times the frame time in software.
        "msaa" is 4 samples a pixel.
    lighting : {"light kit", "three lights", None}, default: "light kit"
        ``None`` leaves the scene unlit (then VTK's shaders lack ``normalMC``).

    Raises
    ------
    labkit.RenderError
        When no OpenGL library for off-screen rendering can be loaded.
    """
    if anti_aliasing is True:
        anti_aliasing = "msaa"
    if anti_aliasing not in _ANTI_ALIASING:
        raise ValueError(f"anti_aliasing must be one of {_ANTI_ALIASING}; got {anti_aliasing!r}")
    width, height = (int(v) for v in size)
    if width < 1 or height < 1:
        raise ValueError(f"size must be two positive integers; got {size!r}")
    configure()
    import pyvista as pv

    plotter = pv.Plotter(off_screen=True, window_size=[width, height], theme=course_theme(),
                         lighting=lighting)
    plotter.set_background(background)
    # Multisampling asked for when the window is made leaves OSMesa's window blank, and
    # the window silently keeps 0 samples; set after its first frame it works (Mesa caps
    # it at 4), so grab() sets it then.
    plotter._labkit_multi_samples = MSAA_SAMPLES if anti_aliasing == "msaa" else 0
    if anti_aliasing == "ssaa":
        plotter.enable_anti_aliasing("ssaa")
    elif anti_aliasing == "fxaa":
        # PyVista's enable_anti_aliasing("fxaa") falls back to SSAA with a warning on
        # OSMesa; the renderer's own switch works.
        plotter.renderer.SetUseFXAA(True)
    plotter._labkit_reader = None
    return plotter


def place_camera(plotter: Any, eye: Any, target: Any = (0.0, 0.0, 0.0),
                 up: Any = (0.0, 1.0, 0.0), *, ortho: float | None = None,
                 view_angle: float | None = None,
                 clipping: tuple[float, float] | None = None) -> None:
    """Put the camera at `eye` looking at `target`, as the lectures' ``lookAt``.

    Parameters
    ----------
    eye, target, up : (3,) array_like
    ortho : float, optional
        Half the height of a parallel view (``ortho(-h, h, -h, h)``); perspective if None.
    view_angle : float, optional
        The vertical field of view in degrees of a perspective view (default 30).
    clipping : (float, float), optional
        Near and far distances; VTK picks them from the scene if None.
    """
    # VTK's own calls: PyVista's camera properties cost far more a call, and a live view
    # moves the camera on every frame
    camera = plotter.renderer.GetActiveCamera()
    camera.SetPosition(*(float(v) for v in eye))
    camera.SetFocalPoint(*(float(v) for v in target))
    camera.SetViewUp(*(float(v) for v in up))
    camera.SetParallelProjection(ortho is not None)
    if ortho is not None:
        camera.SetParallelScale(float(ortho))
    else:
        camera.SetViewAngle(float(view_angle if view_angle is not None else 30.0))
    if clipping is not None:
        camera.SetClippingRange(*(float(v) for v in clipping))
    else:
        plotter.renderer.ResetCameraClippingRange()
    plotter.camera_set = True  # PyVista's first render must not move it


def _check(context: str) -> None:
    text = drain()
    raise_for_shader_errors(text, context=context)
    for file, body in errors(text):
        if "RenderWindow" in file or "OpenGLContext" in file or "Context" in body[:200]:
            raise RenderError(f"VTK could not create an OpenGL context ({file}): "
                              f"{body.strip()[:400]}. Run `labkit doctor` for the fix.")


def grab(plotter: Any, *, alpha: bool = False, raw: bool = False, context: str = "",
         region: tuple[int, int] | None = None) -> np.ndarray:
    """Render `plotter` and return its pixels, top row first.

    The pixels are ``(H, W, 3)`` (or 4 with `alpha`) uint8.

    With `raw`, the ``(H, W, 4)`` RGBA pixels as GL keeps them, bottom row first: a
    view of a buffer that the next grab overwrites. For code that reads numbers out of a
    frame at once (a shader's results) and wants rows along +y. With `region`
    ``(width, height)``, only the window's lower-left `width` × `height` pixels are read
    (a frame drawn into a smaller viewport).

    Raises
    ------
    labkit.ShaderError
        When a shader of the scene failed to compile or link (the message quotes the
        offending lines), instead of returning a blank image.
    """
    window = plotter.ren_win
    if window is None:
        raise RuntimeError("the plotter is closed; make a new one with make_plotter()")
    drain()
    if plotter._first_time:
        # Until PyVista's first render request, plotter.render() does nothing (and reading
        # pixels of the never-drawn window crashes VTK); the request also places a camera
        # the scene left unset. show() would do it too, but it displays a static image
        # when it runs inside Jupyter.
        plotter._on_first_render_request()
        samples = getattr(plotter, "_labkit_multi_samples", 0)
        if samples:
            plotter.render()
            window.SetMultiSamples(samples)
    plotter.render()
    _check(context or type(plotter).__name__)
    channels = 4 if alpha or raw else 3
    pixels = _read_back(plotter, channels, region or tuple(window.GetSize()))
    if raw:
        return pixels
    return pixels[::-1].copy()  # rows are contiguous: a flip is one copy a row


def _read_back(plotter: Any, channels: int, region: tuple[int, int]) -> np.ndarray:
    """Return the back buffer's lower-left `region`, bottom row first.

    The pixels are ``(height, width, channels)`` uint8, in a buffer the plotter keeps
    for the next read.
    """
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkCommonCore import vtkUnsignedCharArray

    buffers = plotter.__dict__.setdefault("_labkit_buffers", {})
    buffer = buffers.get(channels)
    if buffer is None:
        buffer = buffers[channels] = vtkUnsignedCharArray()
    width, height = (int(v) for v in region)
    window = plotter.ren_win
    # the back buffer (front=0), where the frame was drawn; MSAA is resolved by VTK
    if channels == 4:
        window.GetRGBACharPixelData(0, 0, width - 1, height - 1, 0, buffer)
    else:
        window.GetPixelData(0, 0, width - 1, height - 1, 0, buffer, 0)
    return vtk_to_numpy(buffer).reshape(height, width, channels)
