"""labkit.render.effects: uniforms of every kind reach the shader, matrices as numpy writes
them, readable shader errors, shaders read by name."""

from __future__ import annotations

import numpy as np
import pytest

import labkit

pytestmark = pytest.mark.render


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


def test_one_line_code_is_code_and_plain_names_are_files(plotter) -> None:
    from labkit.render.effects import GLSLEffect

    effect = GLSLEffect(_flat_square(plotter))
    effect.replace(stage="fragment", tag="//VTK::Light::Impl",
                   code="//VTK::Light::Impl fragOutput0 = vec4(0.0, 1.0, 0.0, 1.0);")
    assert tuple(labkit.render.grab(plotter)[32, 32]) == (0, 255, 0)
    with pytest.raises(FileNotFoundError, match="no shader"):
        effect.replace(stage="fragment", tag="//VTK::Light::Impl", code="missing_name.frag")
