"""A fresh kernel's start: what labkit imports, and when (issue 17, part 2).

Each check runs in a fresh Python process of its own, since what a process has imported
is the thing checked. The speed itself is measured in ``benchmarks/bench_kernel.py``.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap

import numpy as np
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


# -- what lecture 1's scenes start from, made once and kept ---------------------------
def test_kept_arrays_come_back_exactly_from_memory_and_from_disk(tmp_path, monkeypatch) -> None:
    from labkit.render import _cache

    monkeypatch.setenv("LABKIT_CACHE", str(tmp_path))
    monkeypatch.setattr(_cache, "_KEPT", {})
    calls = []

    def make() -> tuple[np.ndarray, np.ndarray]:
        calls.append(1)
        rng = np.random.default_rng(5)
        return rng.random((5, 7)), rng.integers(0, 255, (3, 4, 3), dtype=np.uint8)

    first = _cache.kept_arrays("test: kept pair", make, code=(make,))
    first[0][:] = -1  # a caller's write changes neither memory nor disk
    again = _cache.kept_arrays("test: kept pair", make, code=(make,))
    monkeypatch.setattr(_cache, "_KEPT", {})  # as a new process: from disk
    stored = _cache.kept_arrays("test: kept pair", make, code=(make,))
    assert len(calls) == 1 and [p.suffix for p in tmp_path.iterdir()] == [".npz"]
    for got in (again, stored):
        for a, b in zip(got, make(), strict=True):
            assert a.dtype == b.dtype and np.array_equal(a, b)


def test_kept_arrays_with_the_cache_off_keep_them_in_memory_only(tmp_path, monkeypatch) -> None:
    from labkit.render import _cache

    monkeypatch.setenv("LABKIT_CACHE", "off")
    monkeypatch.setenv("HOME", str(tmp_path))
    monkeypatch.setattr(_cache, "_KEPT", {})
    calls = []

    def make() -> tuple[np.ndarray]:
        calls.append(1)
        return (np.arange(3),)

    assert np.array_equal(_cache.kept_arrays("test: off", make)[0], np.arange(3))
    assert np.array_equal(_cache.kept_arrays("test: off", make)[0], np.arange(3))
    assert len(calls) == 1 and not any(tmp_path.rglob("*.np?"))


@pytest.mark.parametrize("warm", [False, True], ids=["made", "read back"])
def test_lecture_1s_kept_data_equal_what_the_lecture_makes(tmp_path, monkeypatch, warm) -> None:
    from labkit import envmap
    from labkit.envmap.textures import latlong_sky, room_faces
    from labkit.render import _cache
    from labkit.render.envmap import common, scenes

    monkeypatch.setenv("LABKIT_CACHE", str(tmp_path))
    monkeypatch.setattr(_cache, "_KEPT", {})
    if warm:
        common.environment_faces("room"), common.sphere_geometry(), scenes._sky()
        scenes._front_sphere_map()
        assert len(list(tmp_path.glob("*.npz"))) == 4
        monkeypatch.setattr(_cache, "_KEPT", {})
    pairs = [(common.environment_faces("room"), room_faces(128)),
             (scenes._sky(), latlong_sky(256)),
             (scenes._front_sphere_map(), scenes._sphere_map(room_faces(128), np.eye(4))),
             *zip(common.sphere_geometry(), envmap.tetrahedron_sphere(5), strict=True)]
    for kept, made in pairs:
        assert kept.dtype == made.dtype and np.array_equal(kept, made)


@pytest.mark.parametrize("warm", [False, True], ids=["made", "read back"])
def test_the_kept_orange_maps_equal_what_the_lecture_makes(tmp_path, monkeypatch, warm) -> None:
    from labkit import bumpmap
    from labkit.render import _cache
    from labkit.render.bumpmap import orange

    monkeypatch.setenv("LABKIT_CACHE", str(tmp_path))
    monkeypatch.setattr(_cache, "_KEPT", {})
    strength = orange._ORANGE_STRENGTH
    if warm:
        orange._orange_maps.__wrapped__(strength)
        assert len(list(tmp_path.glob("*.npz"))) == 1
        monkeypatch.setattr(_cache, "_KEPT", {})
    normals, encoded = orange._orange_maps.__wrapped__(strength)
    heights = bumpmap.orange_heights((256, 512), count=900, radius=0.055, seed=2)
    made = bumpmap.sphere_normal_map(heights, strength=strength)
    assert normals.dtype == made.dtype and np.array_equal(normals, made)
    assert np.array_equal(encoded, bumpmap.encode_normals(made))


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
