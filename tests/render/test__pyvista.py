"""labkit.render._pyvista: a fresh kernel imports no VTK, PyVista or pyplot before a
frame needs them, and the quick VTK library lookup.

Each check runs in a fresh Python process of its own, since what a process has imported
is the thing checked. The speed itself is measured in ``benchmarks/bench_kernel.py``.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

from labkit.render._pyvista import DeferredModule


def _run(code: str) -> str:
    done = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True,
                          text=True, timeout=180)
    assert done.returncode == 0, done.stderr[-3000:]
    return done.stdout.strip().splitlines()[-1]


def test_the_getting_started_imports_load_no_vtk_and_no_matplotlib() -> None:
    out = _run("""
        import sys
        import labkit
        from labkit.render.basics import LitScene
        from labkit.widgets import LiveView
        print(sorted({m.split('.')[0] for m in sys.modules} & {'vtk', 'vtkmodules',
                     'pyvista', 'matplotlib', 'skimage', 'scipy'}))
        """)
    assert out == "[]"


def test_a_first_frame_leaves_pyplot_and_the_agg_canvas_unimported() -> None:
    out = _run("""
        import sys
        from labkit.render.basics import LitScene
        from labkit.widgets import LiveView
        view = LiveView(LitScene(size=(64, 48)), threaded=False)
        assert view.still()[:2] == b"\\xff\\xd8" and view.frame().std() > 0
        print([m for m in ('matplotlib.pyplot', 'matplotlib.figure',
                           'matplotlib.backends.backend_agg') if m in sys.modules])
        """)
    assert out == "[]"


def test_matplotlib_works_as_usual_after_the_first_frame() -> None:
    # Student code imports the real pyplot; PyVista's deferred names reach the same
    # objects, and its matplotlib chart draws through the real Agg canvas.
    out = _run("""
        import sys
        from labkit.render.plotter import grab, make_plotter
        plotter = make_plotter((64, 64))
        grab(plotter)
        import matplotlib
        import matplotlib.pyplot as plt
        from matplotlib.backends import backend_agg
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        import pyvista as pv
        from pyvista.plotting import charts, colors
        assert type(plt) is type(sys) and plt is sys.modules['matplotlib.pyplot']
        assert matplotlib.pyplot is plt and backend_agg.FigureCanvasAgg is FigureCanvasAgg
        assert colors.plt.figure is plt.figure and charts.plt.subplots is plt.subplots
        assert colors.plt.rcParams is plt.rcParams
        figure, axes = plt.subplots()
        axes.plot([0, 1], [0, 1])
        chart = pv.ChartMPL(figure)
        assert type(chart._canvas) is FigureCanvasAgg
        plotter.add_chart(chart)
        pixels = grab(plotter)
        print(pixels.shape, int(pixels.min()) < 200)
        """)
    assert out == "(64, 64, 3) True"


def test_pyplot_imported_first_leaves_pyvista_as_it_is() -> None:
    out = _run("""
        import matplotlib.pyplot as plt
        from labkit.render._pyvista import import_plotting
        plotting = import_plotting()
        from pyvista.plotting import charts, colors
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        print(colors.plt is plt, charts.FigureCanvasAgg is FigureCanvasAgg,
              plotting.Plotter.__name__)
        """)
    assert out == "True True Plotter"


def test_a_deferred_module_imports_the_real_one_on_first_use() -> None:
    stand_in = DeferredModule("json")
    with pytest.raises(AttributeError):
        stand_in.__path__  # noqa: B018 - the import system's question: not a use
    import json

    assert stand_in.dumps is json.dumps and stand_in.__name__ == "json"


def test_the_quick_vtk_lookup_finds_the_libraries_vtk_would() -> None:
    # Compared with VTK's own lookup (the folder listed) for every VTK module a frame
    # loads, and for a name that has no library.
    out = _run("""
        import sys
        import vtkmodules
        from labkit.render.plotter import grab, make_plotter
        grab(make_plotter((16, 16)))
        quick = vtkmodules.find_lib_path
        original = quick.original
        names = [m.split('.')[1] for m in sys.modules if m.startswith('vtkmodules.vtk')]
        paths = vtkmodules.__path__
        same = all(quick(paths, n) == original(paths, n) is not None for n in names)
        print(quick.labkit_quick, len(names) > 20, same,
              quick(paths, 'vtkNoSuchModule') is None)
        """)
    assert out == "True True True True"
