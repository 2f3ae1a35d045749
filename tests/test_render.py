"""Headless rendering: backend choice, clear errors, shader effects, pixel read-back."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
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


@pytest.fixture
def plotter():
    p = labkit.render.make_plotter((64, 64), background="black", lighting=None)
    yield p
    p.close()


def _flat_square(plotter, **kwargs):
    import pyvista as pv

    actor = plotter.add_mesh(pv.Plane(i_size=4, j_size=4), color="white", lighting=False,
                             **kwargs)
    plotter.camera_position = [(0, 0, 5), (0, 0, 0), (0, 1, 0)]
    return actor


def test_grab_reads_pixels_top_row_first(plotter) -> None:
    import pyvista as pv

    plotter.add_mesh(pv.Plane(center=(0, 1, 0), i_size=4, j_size=2), color="red", lighting=False)
    plotter.camera_position = [(0, 0, 5), (0, 0, 0), (0, 1, 0)]
    plotter.enable_parallel_projection()
    plotter.camera.parallel_scale = 2
    image = labkit.render.grab(plotter)
    assert image.shape == (64, 64, 3) and image.dtype == np.uint8
    assert tuple(image[5, 32]) == (255, 0, 0)   # the plane is in the upper half
    assert tuple(image[60, 32]) == (0, 0, 0)
    rgba = labkit.render.grab(plotter, alpha=True)
    assert rgba.shape == (64, 64, 4)


def test_anti_aliasing_is_off_by_default(plotter) -> None:
    assert plotter.ren_win.GetMultiSamples() == 0


def test_make_plotter_rejects_bad_arguments() -> None:
    with pytest.raises(ValueError, match="anti_aliasing must be one of"):
        labkit.render.make_plotter(anti_aliasing="super")
    with pytest.raises(ValueError, match="size must be two positive integers"):
        labkit.render.make_plotter((0, 10))


_COLOUR_FROM_UNIFORMS = """//VTK::Light::Impl
  fragOutput0 = vec4(f * v3.x + v2.y, v4.y + float(i) / 100.0, (m3 * vec3(0.0, 1.0, 0.0)).x
                     + (m4 * vec4(1.0, 0.0, 0.0, 0.0)).z, 1.0);
"""


def test_uniforms_of_every_kind_reach_the_shader(plotter) -> None:
    from labkit.render.effects import GLSLEffect

    actor = _flat_square(plotter)
    m3 = np.zeros((3, 3))
    m3[0, 1] = 0.25  # row 0, column 1: (m3 · (0, 1, 0)).x
    m4 = np.zeros((4, 4))
    m4[2, 0] = 0.5  # row 2, column 0: (m4 · (1, 0, 0, 0)).z
    GLSLEffect(actor, replacements=[dict(stage="fragment", tag="//VTK::Light::Impl",
                                         code=_COLOUR_FROM_UNIFORMS)],
               uniforms=dict(f=2.0, i=10, v2=(0.0, 0.25), v3=(0.125, 0.0, 0.0),
                             v4=(0.0, 0.4, 0.0, 0.0), m3=m3, m4=m4))
    pixel = labkit.render.grab(plotter)[32, 32].astype(int)
    # r = 2·0.125 + 0.25 = 0.5, g = 0.4 + 10/100 = 0.5, b = 0.25 + 0.5 = 0.75
    assert np.abs(pixel - [128, 128, 191]).max() <= 1, pixel


def test_matrix_uniforms_are_row_major_like_numpy(plotter) -> None:
    from labkit.render.effects import GLSLEffect

    actor = _flat_square(plotter)
    m3 = np.zeros((3, 3))
    m3[0, 1] = 0.5
    code = "//VTK::Light::Impl\n  fragOutput0 = vec4((m3 * vec3(0.0, 1.0, 0.0)), 1.0);\n"
    GLSLEffect(actor, replacements=[dict(stage="fragment", tag="//VTK::Light::Impl", code=code)],
               uniforms=dict(m3=m3))
    pixel = labkit.render.grab(plotter)[32, 32].astype(int)
    assert abs(pixel[0] - 128) <= 1 and pixel[1] == 0, pixel


def test_a_shader_that_does_not_compile_is_a_readable_error(plotter) -> None:
    from labkit.render.effects import GLSLEffect

    actor = _flat_square(plotter)
    GLSLEffect(actor, replacements=[dict(
        stage="fragment", tag="//VTK::Light::Impl",
        code="//VTK::Light::Impl\n  fragOutput0 = vec4(undeclared_colour, 1.0);\n")])
    with pytest.raises(labkit.ShaderError) as info:
        labkit.render.grab(plotter)
    message = str(info.value)
    assert message.startswith("the fragment shader")
    assert "undeclared_colour" in message and ">>" in message
    assert "vtkShaderProgram" not in message and "0x" not in message


def test_uniforms_reject_bad_values(plotter) -> None:
    from labkit.render.effects import GLSLEffect

    effect = GLSLEffect(_flat_square(plotter))
    with pytest.raises(ValueError, match="uniform bad must be a number, a 2-, 3- or 4-vector"):
        effect.set_uniforms(bad=np.zeros(5))
    with pytest.raises(ValueError, match="uniform nan must be finite"):
        effect.set_uniforms(nan=(np.nan, 0.0))
    with pytest.raises(ValueError, match="tag must be a VTK shader tag"):
        effect.replace(stage="fragment", tag="Light::Impl", code="x")
    with pytest.raises(ValueError, match="stage must be one of"):
        effect.replace(stage="pixel", tag="//VTK::Light::Impl", code="x")


def test_read_shader_names_what_exists() -> None:
    from labkit.render.effects import read_shader

    with pytest.raises(FileNotFoundError, match=r"no shader 'nope\.frag'"):
        read_shader("nope.frag")


def _edge_levels(anti_aliasing) -> tuple[int, float]:
    import pyvista as pv

    plotter = labkit.render.make_plotter((96, 96), anti_aliasing=anti_aliasing)
    try:
        plotter.add_mesh(pv.Plane(i_size=1, j_size=1, direction=(0.3, 0.2, 1)), color="black",
                         lighting=False)
        plotter.camera_position = [(0, 0, 3), (0, 0, 0), (0, 1, 0)]
        image = labkit.render.grab(plotter)
        return len(np.unique(image[..., 0])), float(image.mean())
    finally:
        plotter.close()


@pytest.mark.parametrize(("anti_aliasing", "at_least"), [("msaa", 5), ("ssaa", 5), ("fxaa", 5)])
def test_anti_aliasing_softens_edges_when_asked(anti_aliasing: str, at_least: int) -> None:
    levels, mean = _edge_levels(anti_aliasing)
    plain_levels, plain_mean = _edge_levels(False)
    assert plain_levels == 2  # black and white only: aliased
    assert levels >= at_least, f"{anti_aliasing}: only {levels} grey levels on the edge"
    assert abs(mean - plain_mean) < 5  # the same picture, not a blank one


def test_one_line_code_is_code_and_plain_names_are_files(plotter) -> None:
    from labkit.render.effects import GLSLEffect

    effect = GLSLEffect(_flat_square(plotter))
    effect.replace(stage="fragment", tag="//VTK::Light::Impl",
                   code="//VTK::Light::Impl fragOutput0 = vec4(0.0, 1.0, 0.0, 1.0);")
    assert tuple(labkit.render.grab(plotter)[32, 32]) == (0, 255, 0)
    with pytest.raises(FileNotFoundError, match="no shader"):
        effect.replace(stage="fragment", tag="//VTK::Light::Impl", code="missing_name.frag")


def test_raw_grab_is_gl_order_rgba(plotter) -> None:
    import pyvista as pv

    plotter.add_mesh(pv.Plane(center=(0, 1, 0), i_size=4, j_size=2), color="red", lighting=False)
    plotter.camera_position = [(0, 0, 5), (0, 0, 0), (0, 1, 0)]
    plotter.enable_parallel_projection()
    plotter.camera.parallel_scale = 2
    top_first = labkit.render.grab(plotter, alpha=True)
    raw = labkit.render.grab(plotter, raw=True)
    assert raw.shape == (64, 64, 4)
    assert np.array_equal(raw[::-1], top_first)
    assert tuple(raw[60, 32, :3]) == (255, 0, 0)  # the plane is up: the end of GL's rows
