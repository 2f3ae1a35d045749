"""Catching what VTK would print, so it becomes a Python error instead of log noise."""

from __future__ import annotations

import re

__all__ = ["drain", "install"]

_window = None
_consumed = 0


def install() -> None:
    """Route VTK's error and warning output into a string buffer, silence its stderr log."""
    global _window
    if _window is not None:
        return
    # PyVista routes VTK's messages to Python logging when it is imported; import it
    # first so that our buffer is the instance that stays.
    import pyvista  # noqa: F401
    from vtkmodules.vtkCommonCore import vtkLogger, vtkOutputWindow, vtkStringOutputWindow

    vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_OFF)
    _window = vtkStringOutputWindow()
    vtkOutputWindow.SetInstance(_window)


def drain() -> str:
    """Return and clear what VTK reported since the last call."""
    global _consumed
    if _window is None:
        return ""
    text = _window.GetOutput()
    new, _consumed = text[_consumed:], len(text)
    return new


_BLOCK = re.compile(r"(?:ERROR|Warning): In (?P<file>[^,]+), line \d+\n(?P<body>.*?)(?=\n\n\n|\Z)",
                    re.S)


def errors(text: str) -> list[tuple[str, str]]:
    """Split VTK output into ``(source file, message)`` pairs of its ERROR blocks."""
    return [(m["file"], m["body"]) for m in _BLOCK.finditer(text) if m.group(0).startswith("ERROR")]
