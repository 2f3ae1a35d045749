"""Rendering with VTK through PyVista, headless: windows, shaders, scenes, the gallery.

Importing this package is cheap; VTK and PyVista load when a plotter is first made.
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = ["GLSLEffect", "Scene", "course_theme", "figure", "grab", "make_plotter",
           "read_shader", "render_gallery", "window_class"]

_WHERE = {
    "GLSLEffect": "labkit.render.effects",
    "read_shader": "labkit.render.effects",
    "Scene": "labkit.render.scene",
    "course_theme": "labkit.render.plotter",
    "grab": "labkit.render.plotter",
    "make_plotter": "labkit.render.plotter",
    "figure": "labkit.render.gallery",
    "render_gallery": "labkit.render.gallery",
}


def window_class() -> str:
    """Return the VTK window class labkit renders with here.

    That is ``vtkOSOpenGLRenderWindow``, say; raises :class:`labkit.RenderError` with
    the fix when nothing can render.
    """
    from labkit.render._backend import choose_backend

    return choose_backend().window_class


def __getattr__(name: str) -> Any:
    if name in _WHERE:
        return getattr(importlib.import_module(_WHERE[name]), name)
    raise AttributeError(f"module 'labkit.render' has no attribute {name!r}")
