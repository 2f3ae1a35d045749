"""Importing PyVista's plotting without matplotlib's pyplot and Agg canvas.

``pyvista.plotting`` imports ``matplotlib.pyplot`` (for one colour cycle and
``ChartMPL``) and ``matplotlib.backends.backend_agg`` (for ``ChartMPL``) when it is
imported; neither is used to draw a VTK scene, and together they are a large part of a
fresh kernel's time to its first picture (``benchmarks/bench_kernel.py`` measures it).
:func:`import_plotting` imports it with both deferred to their first use: while it
runs, the two modules are stand-ins, which stay bound in PyVista's modules only
(``pyvista.plotting.colors.plt``, ``pyvista.plotting.charts.plt`` and
``charts.FigureCanvasAgg``) and import the real module on first use. Everyone else,
student code included, imports the real matplotlib as usual, before or after.

A kernel that imported pyplot before (a notebook that plotted first) imports PyVista as
usual.

VTK's import hook finds each of its modules' libraries by listing ``vtkmodules/`` twice,
for every module a first frame imports; :func:`quick_vtk_lookup` looks first for the
file Python itself would load.
"""

from __future__ import annotations

import importlib
import importlib.machinery
import os
import sys
import types
from typing import Any

__all__ = ["DeferredModule", "import_plotting", "quick_vtk_lookup"]

_PYPLOT = "matplotlib.pyplot"
_AGG = "matplotlib.backends.backend_agg"


class DeferredModule(types.ModuleType):
    """Stand-in for the module `name`, imported at the first attribute asked of it.

    Every attribute then comes from the real module.
    """

    def __getattr__(self, attribute: str) -> Any:
        if attribute.startswith("__"):  # the import system asking (``__path__``): no use
            raise AttributeError(attribute)
        name = self.__name__
        if sys.modules.get(name) is self:  # asked during the import it stands in for
            del sys.modules[name]
        return getattr(importlib.import_module(name), attribute)


def _figure_canvas_agg(*args: Any, **kwargs: Any) -> Any:
    """Return ``matplotlib.backends.backend_agg.FigureCanvasAgg(*args, **kwargs)``.

    The canvas is imported when first called (PyVista's ``ChartMPL`` calls it).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    return FigureCanvasAgg(*args, **kwargs)


def quick_vtk_lookup() -> None:
    """Make VTK's import hook look for ``<module><extension suffix>`` first.

    It looks in its package before it lists the package's folder (which it still
    does, when that file is not there).
    """
    import vtkmodules

    original = getattr(vtkmodules, "find_lib_path", None)
    if original is None or getattr(original, "labkit_quick", False):
        return
    suffixes = tuple(importlib.machinery.EXTENSION_SUFFIXES)

    def find_lib_path(paths: Any, vtk_module_name: str) -> str | None:
        for base in paths or ():
            for suffix in suffixes:
                candidate = os.path.join(base, vtk_module_name + suffix)
                if os.path.isfile(candidate):
                    return os.path.realpath(candidate)
        return original(paths, vtk_module_name)

    find_lib_path.labkit_quick = True  # type: ignore[attr-defined]
    find_lib_path.original = original  # type: ignore[attr-defined]
    vtkmodules.find_lib_path = find_lib_path


def import_plotting() -> types.ModuleType:
    """Return ``pyvista.plotting``, imported once a process.

    Matplotlib's pyplot and Agg canvas are deferred to their first use.

    Examples
    --------
    >>> import_plotting().Plotter.__name__
    'Plotter'
    """
    quick_vtk_lookup()
    if "pyvista.plotting" in sys.modules or _PYPLOT in sys.modules or _AGG in sys.modules:
        import pyvista.plotting

        return pyvista.plotting
    import matplotlib.backends  # noqa: F401 - the stand-ins' parents (cheap: no pyplot)

    pyplot = DeferredModule(_PYPLOT)
    agg = DeferredModule(_AGG)
    agg.FigureCanvasAgg = _figure_canvas_agg  # type: ignore[attr-defined]
    stand_ins = {_PYPLOT: pyplot, _AGG: agg}
    sys.modules.update(stand_ins)
    try:
        import pyvista.plotting
    finally:
        for name, stand_in in stand_ins.items():
            if sys.modules.get(name) is stand_in:
                del sys.modules[name]
        for parent, child in (("matplotlib", "pyplot"), ("matplotlib.backends", "backend_agg")):
            if getattr(sys.modules[parent], child, None) is stand_ins[f"{parent}.{child}"]:
                delattr(sys.modules[parent], child)
    return pyvista.plotting
