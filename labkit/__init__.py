"""labkit: an interactive computer-graphics course.

``import labkit`` is cheap: the lecture math modules need only numpy, and VTK, PyVista
and ipywidgets load on first use of :mod:`labkit.render` or :mod:`labkit.widgets`.
"""

from __future__ import annotations

import importlib
from typing import Any

from labkit._errors import AssignError, RenderError, ShaderError
from labkit.lectures import TOPICS

__version__ = "0.1.0"

__all__ = ["AssignError", "Case", "RenderError", "ShaderError", "__version__", "check",
           "shader_scene", "solution_or_reference"]

_LAZY = {
    "check": "labkit.grading",
    "solution_or_reference": "labkit.grading",
    "shader_scene": "labkit.grading",
    "Case": "labkit.grading",
}
_SUBMODULES = {*TOPICS, "render", "widgets", "grading", "cli", "lectures"}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    if name in _SUBMODULES:
        return importlib.import_module(f"labkit.{name}")
    raise AttributeError(f"module 'labkit' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*__all__, *_SUBMODULES])
