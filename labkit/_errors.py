"""Exceptions that labkit raises for problems a student or instructor can fix."""

from __future__ import annotations

__all__ = ["AssignError", "RenderError", "ShaderError"]


class RenderError(RuntimeError):
    """Signal that this machine cannot render: no usable OpenGL (OSMesa, EGL or X).

    The message names the missing library and how to install it.
    """


class ShaderError(RuntimeError):
    """A GLSL shader failed to compile or link; the message quotes the offending lines."""

    def __init__(self, message: str, *, log: str = "", source: str = "") -> None:
        super().__init__(message)
        self.log = log
        self.source = source


class AssignError(ValueError):
    """A master notebook is malformed (markers, ids); the message names notebook and cell."""
