"""labkit.render.envmap.gpu: the mirror actor's settings, and a shader error that is
reported, not drawn blank."""

from __future__ import annotations

import pytest

from labkit import envmap
from labkit.envmap.textures import (
    six_colour_faces,
)
from labkit.render.meshes import polydata
from labkit.render.textures import cube_texture


@pytest.mark.render
def test_mirror_actor_settings():
    from labkit.render.envmap import gpu as envmap_gl
    from labkit.render.plotter import make_plotter

    plotter = make_plotter((32, 32))
    try:
        mesh = polydata(*envmap.unit_cube())
        texture = cube_texture(six_colour_faces())
        with pytest.raises(ValueError, match="mode must be one of"):
            envmap_gl.MirrorActor(plotter, mesh, texture, mode="glass")
        mirror = envmap_gl.MirrorActor(plotter, mesh, texture)
        with pytest.raises(TypeError, match="unknown mirror setting 'colour'"):
            mirror.set(colour=1.0)
    finally:
        plotter.close()


@pytest.mark.render
def test_shader_error_is_reported_not_blank():
    import labkit
    from labkit.render.envmap import gpu as envmap_gl
    from labkit.render.plotter import grab, make_plotter

    plotter = make_plotter((32, 32))
    try:
        mirror = envmap_gl.MirrorActor(plotter, polydata(*envmap.unit_cube()),
                                       cube_texture(six_colour_faces()))
        mirror.effect.replace(stage="fragment", tag="//VTK::Light::Impl",
                              code="//labkit\n  fragOutput0 = vec4(notDeclared, 1.0);")
        with pytest.raises(labkit.ShaderError, match="notDeclared"):
            grab(plotter)
    finally:
        plotter.close()
