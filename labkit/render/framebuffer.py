"""Float frame buffers: render into a 32-bit float texture and read it back exactly.

The window's own frame buffer is 8-bit RGBA (``vtkRenderWindow.GetRGBAPixelData`` with
a float array only returns k/255). A ``vtkFramebufferPass`` with ``Float32`` colour
renders into a float texture instead, and ``vtkTextureObject.Download`` →
``vtkPixelBufferObject.Download2D`` copies that into a numpy array unchanged. Lecture 4's
GPGPU passes and lecture 3's weighted blended transparency read their results this way.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["download", "float_framebuffer_pass"]


def float_framebuffer_pass() -> Any:
    """Return a ``vtkFramebufferPass`` rendering the usual steps into a Float32 texture.

    Set it with ``renderer.SetPass`` and read it with :func:`download`.
    """
    from vtkmodules.vtkRenderingOpenGL2 import (
        vtkFramebufferPass,
        vtkRenderStepsPass,
        vtkTextureObject,
    )

    framebuffer = vtkFramebufferPass()
    framebuffer.SetColorFormat(vtkTextureObject.Float32)
    framebuffer.SetDelegatePass(vtkRenderStepsPass())
    return framebuffer


def download(texture_object: Any, plotter: Any) -> NDArray[np.float32]:
    """Copy a float colour texture from the GPU into numpy, ``(H, W, 4)`` top row first.

    ``vtkTextureObject.Download`` fills a pixel buffer object; ``Download2D`` copies it
    into our array as 32-bit floats, unchanged.
    """
    from vtkmodules.vtkCommonCore import VTK_FLOAT

    plotter.ren_win.MakeCurrent()
    width, height = texture_object.GetWidth(), texture_object.GetHeight()
    buffer = np.empty((height, width, 4), np.float32)
    pixels = texture_object.Download()
    if pixels is None or not pixels.Download2D(VTK_FLOAT, buffer, [width, height], 4, [0, 0]):
        raise RuntimeError("VTK could not download the float frame buffer")
    return buffer[::-1].copy()
