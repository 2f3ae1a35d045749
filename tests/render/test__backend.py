"""labkit.render._backend: the headless backend chosen (OSMesa, EGL, X), clear errors when
nothing can render; importing labkit's packages pulls in no VTK."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

import labkit
from labkit.render import _backend

pytestmark = pytest.mark.render


def _run(code: str, **env: str) -> subprocess.CompletedProcess[str]:
    full_env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "LABKIT_GL")}
    full_env.update(env)
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=full_env, timeout=120)


@pytest.mark.parametrize("module", ["labkit", "labkit.basics", "labkit.grading",
                                    "labkit.envmap", "labkit.bumpmap", "labkit.blending",
                                    "labkit.imaging", "labkit.fractals", "labkit.render",
                                    "labkit.cli"])
def test_importing_stays_light(module: str) -> None:
    code = ("import sys\n"
            f"import {module}\n"
            "heavy = [m for m in ('vtk', 'vtkmodules', 'pyvista', 'ipywidgets')\n"
            "         if m in sys.modules]\n"
            "print(heavy); sys.exit(1 if heavy else 0)")
    done = _run(code)
    assert done.returncode == 0, f"import {module} pulled in {done.stdout.strip()}{done.stderr}"


def test_headless_default_is_osmesa(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("LABKIT_GL", raising=False)
    monkeypatch.setattr(_backend, "available_backends",
                        lambda: {"osmesa": True, "egl": True, "x": False})
    assert _backend.choose_backend().window_class == "vtkOSOpenGLRenderWindow"


def test_egl_is_the_fallback(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("LABKIT_GL", raising=False)
    monkeypatch.setattr(_backend, "available_backends",
                        lambda: {"osmesa": False, "egl": True, "x": False})
    assert _backend.choose_backend().name == "egl"


def test_x_when_a_display_exists(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("DISPLAY", ":0")
    monkeypatch.delenv("LABKIT_GL", raising=False)
    monkeypatch.setattr(_backend, "available_backends",
                        lambda: {"osmesa": True, "egl": True, "x": True})
    assert _backend.choose_backend().name == "x"


@pytest.mark.parametrize("name", ["osmesa", "egl"])
def test_labkit_gl_overrides(monkeypatch: pytest.MonkeyPatch, name: str) -> None:
    monkeypatch.setenv("LABKIT_GL", name.upper())
    monkeypatch.setattr(_backend, "available_backends",
                        lambda: {"osmesa": True, "egl": True, "x": True})
    assert _backend.choose_backend().name == name


def test_nothing_to_render_with_names_the_library_and_fix(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("LABKIT_GL", raising=False)
    monkeypatch.setattr(_backend, "_loadable", lambda library: False)
    with pytest.raises(labkit.RenderError) as info:
        labkit.render.make_plotter()
    message = str(info.value)
    assert "libOSMesa" in message and "apt-get install libosmesa6" in message
    assert "environment.yml" in message


def test_unknown_labkit_gl_value(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("LABKIT_GL", "vulkan")
    with pytest.raises(labkit.RenderError, match="LABKIT_GL must be one of osmesa, egl, x; "
                                                 "got 'vulkan'"):
        _backend.choose_backend()


def test_asking_for_x_without_a_display_is_a_clean_error_not_a_crash() -> None:
    done = _run("import labkit.render as r\n"
                "try:\n    r.make_plotter()\n"
                "except Exception as e:\n    print(type(e).__name__, e)\n", LABKIT_GL="x")
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("RenderError LABKIT_GL=x was asked for, but DISPLAY is not set")
    assert done.stderr == ""


def test_egl_renders_too() -> None:
    done = _run("import labkit.render as r, pyvista as pv\n"
                "p = r.make_plotter((32, 32)); p.add_mesh(pv.Sphere(), color='red')\n"
                "img = r.grab(p); print(p.ren_win.GetClassName(), img.shape, img[16, 16][0] > 100)",
                LABKIT_GL="egl")
    assert done.stdout.split() == ["vtkEGLRenderWindow", "(32,", "32,", "3)", "True"], done.stderr
