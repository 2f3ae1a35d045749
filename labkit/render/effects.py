"""GLSL effects on VTK actors: shader replacements from ``.glsl`` files, uniforms, textures.

VTK builds each actor's shaders from templates with tags such as ``//VTK::Light::Impl``;
a replacement swaps a tag for our code. The facts that bite (these and more in
``labkit/render/README.md``):

* custom uniforms are declared by VTK from the values we set; declaring them again in
  the GLSL fails to compile;
* ``normalMC`` and ``MCVCMatrix`` exist only when the scene has lights;
* a cube-map texture set on the actor is the sampler ``actortexture``;
* a replacement that VTK applies after its own has consumed the tag silently does
  nothing, so replacements are applied first (``replace_first=True``) by default.

Compile and link failures are reported by :func:`labkit.render.grab` as a
:class:`~labkit.ShaderError` quoting the offending lines.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["GLSLEffect", "read_shader"]

RENDER_DIR = Path(__file__).parent


def _shader_path(name: str) -> Path:
    lecture, _, rest = name.partition("_")
    return RENDER_DIR / lecture / "shaders" / f"{rest}.glsl"


def read_shader(name: str | Path) -> str:
    """Read a shader kept beside its lecture's code.

    ``read_shader("fractals_escape")`` reads ``labkit/render/fractals/shaders/escape.glsl``
    (the word before the first underscore names the lecture); a path ending in
    ``.glsl`` is read as it is.
    """
    path = Path(name) if str(name).endswith(".glsl") else _shader_path(str(name))
    if not path.is_file():
        known = ", ".join(sorted(f"{p.parent.parent.name}_{p.name[:-5]}"
                                 for p in RENDER_DIR.glob("*/shaders/*.glsl")))
        raise FileNotFoundError(f"no shader {str(name)!r} (looked for {path}); known: {known}")
    return path.read_text(encoding="utf-8")


_STAGES = ("vertex", "fragment", "geometry")


class GLSLEffect:
    r"""Shader replacements, uniforms and textures attached to one VTK actor.

    Parameters
    ----------
    actor : vtkActor
        Usually what ``plotter.add_mesh`` returned.
    vertex, fragment : str, optional
        Whole shaders replacing VTK's templates: a shader name as
        :func:`read_shader` takes it (``"envmap_mirror.frag"``) or GLSL source (anything
        that is not a plain name).
    replacements : sequence of dict, optional
        Tag replacements, each ``dict(stage=..., tag=..., code=..., replace_first=True,
        replace_all=False)``; ``code`` may be a shader name too.
    uniforms : mapping, optional
        Initial uniform values, see :meth:`set_uniforms`.

    Examples
    --------
    Replace the fragment colour with a uniform:

    >>> import pyvista as pv
    >>> from labkit.render import grab, make_plotter
    >>> plotter = make_plotter((32, 32))
    >>> actor = plotter.add_mesh(pv.Sphere(radius=2.0))
    >>> fx = GLSLEffect(actor, replacements=[dict(
    ...     stage="fragment", tag="//VTK::Light::Impl",
    ...     code="//VTK::Light::Impl\n fragOutput0 = vec4(tint, 1.0);")],
    ...     uniforms={"tint": (1.0, 0.5, 0.0)})
    >>> grab(plotter)[16, 16].tolist()
    [255, 128, 0]
    >>> plotter.close()
    """

    def __init__(self, actor: Any, *, vertex: str | None = None, fragment: str | None = None,
                 replacements: tuple[Mapping[str, Any], ...] | list[Mapping[str, Any]] = (),
                 uniforms: Mapping[str, Any] | None = None) -> None:
        self.actor = actor
        self.shader_property = actor.GetShaderProperty()
        if vertex is not None:
            self.shader_property.SetVertexShaderCode(self._source(vertex))
        if fragment is not None:
            self.shader_property.SetFragmentShaderCode(self._source(fragment))
        for replacement in replacements:
            self.replace(**replacement)
        if uniforms:
            self.set_uniforms(**uniforms)

    @staticmethod
    def _source(code_or_name: str) -> str:
        # A shader's name is a plain word like "envmap_mirror.frag"; anything else
        # (a newline, a semicolon, a bracket) is GLSL source.
        if re.fullmatch(r"[\w.\-]+", code_or_name):
            return read_shader(code_or_name)
        return code_or_name

    def replace(self, *, stage: str, tag: str, code: str, replace_first: bool = True,
                replace_all: bool = False) -> GLSLEffect:
        """Replace `tag` in the `stage` shader by `code`.

        With `replace_first` (the default) ours is applied before VTK's own replacement
        of the tag, which is what makes it take effect; keep ``//VTK::...::Impl`` in
        `code` to let VTK's code run too. `replace_all` replaces every occurrence.
        """
        if stage not in _STAGES:
            raise ValueError(f"stage must be one of {', '.join(_STAGES)}; got {stage!r}")
        if not tag.startswith("//VTK::"):
            raise ValueError(f"tag must be a VTK shader tag like '//VTK::Light::Impl'; got {tag!r}")
        add = getattr(self.shader_property, f"Add{stage.capitalize()}ShaderReplacement")
        add(tag, replace_first, self._source(code), replace_all)
        return self

    def _uniform_block(self, stage: str) -> Any:
        return getattr(self.shader_property, f"Get{stage.capitalize()}CustomUniforms")()

    def set_uniforms(self, *, stage: str = "fragment", **values: Any) -> GLSLEffect:
        """Set uniforms by name: a float, an int, a 2-/3-/4-vector, a 3×3 or 4×4 matrix.

        Matrices are given as numpy writes them, ``m[row, col]``: GLSL's ``m * v`` then
        equals numpy's ``m @ v``.

        VTK declares them in the shader; do not declare them in the GLSL yourself.
        Python ``int`` and ``bool`` set ``int`` uniforms; everything else is float.
        """
        if stage not in ("vertex", "fragment", "both"):
            raise ValueError(f"stage must be 'vertex', 'fragment' or 'both'; got {stage!r}")
        blocks = [self._uniform_block(s) for s in
                  (("vertex", "fragment") if stage == "both" else (stage,))]
        for name, value in values.items():
            for block in blocks:
                _set_uniform(block, name, value)
        self.actor.Modified()
        return self

    def set_texture(self, name: str, texture: Any) -> GLSLEffect:
        """Bind a ``vtkTexture`` (or ``pyvista.Texture``) as the sampler `name`.

        A cube map used as the actor's own texture is instead the sampler
        ``actortexture``: use ``actor.SetTexture`` for that.
        """
        self.actor.GetProperty().SetTexture(name, texture)
        return self


def _set_uniform(block: Any, name: str, value: Any) -> None:
    if isinstance(value, (bool, int, np.integer)):
        block.SetUniformi(name, int(value))
        return
    if isinstance(value, (float, np.floating)):
        block.SetUniformf(name, float(value))
        return
    array = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(array)):
        raise ValueError(f"uniform {name} must be finite; got {value!r}")
    setters = {(2,): "SetUniform2f", (3,): "SetUniform3f", (4,): "SetUniform4f"}
    if array.shape in setters:
        getattr(block, setters[array.shape])(name, array.tolist())
    elif array.shape in ((3, 3), (4, 4)):
        # GLSL reads matrices column by column; numpy's m[row, col] must stay m[row, col]
        # there, so that GLSL's m * v is numpy's m @ v.
        setter = block.SetUniformMatrix3x3 if array.shape == (3, 3) else block.SetUniformMatrix4x4
        setter(name, array.T.ravel().tolist())
    else:
        raise ValueError(f"uniform {name} must be a number, a 2-, 3- or 4-vector, or a 3×3 or "
                         f"4×4 matrix; got shape {array.shape}")
