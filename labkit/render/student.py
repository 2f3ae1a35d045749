"""A student's GLSL inside a lecture's scene: where it goes, its "not yet" picture, its errors.

A shader exercise's answer is GLSL source, one function the lecture's fragment shader
calls. :func:`student_code` prepares it for VTK: the solution markers of the master
notebook become comments, nbgrader's Python stub becomes the exercise's GLSL stub, and
a marker line is put in front, so that :func:`in_student_lines` can say a compile error
in the student's own line numbers instead of those of VTK's wrapped shader.

Every stub calls ``labkitNotYet(gl_FragCoord.xy)``, defined here: magenta and grey
stripes, a picture nobody mistakes for an answer.

:func:`prepare_rendering` readies a process whose forked children render inside the
grader's sandbox, which lets no process or thread start (see
``labkit/grading/autograde/README.md``).
"""

from __future__ import annotations

import os
import re
from typing import TYPE_CHECKING, Any

from labkit._errors import ShaderError

if TYPE_CHECKING:  # a mixin: the scene it is mixed into comes after it in the MRO
    from labkit.render.scene import Scene as _Scene
else:
    _Scene = object

__all__ = [
    "START",
    "STUB_PICTURE",
    "StudentShader",
    "in_student_lines",
    "prepare_rendering",
    "render_source",
    "student_code",
]

#: Mesa's settings for rendering on the calling thread alone: llvmpipe rasterises on
#: the caller (no rasteriser threads), and no shader-cache thread is started.
SINGLE_THREADED_MESA = {"LP_NUM_THREADS": "0", "MESA_SHADER_CACHE_DISABLE": "true"}

#: The line put in front of the student's code; the next line is their line 1.
START = "// ---- labkit: your code, line 1 is the next line ----"

#: The "not yet written" picture every GLSL stub returns (declared before the student's code).
STUB_PICTURE = """\
vec3 labkitNotYet(vec2 fragCoord)
{
  float band = mod(floor((fragCoord.x + fragCoord.y) / 6.0), 2.0);
  return mix(vec3(0.55), vec3(0.9, 0.1, 0.8), band);
}
"""

_MARKER = re.compile(r"^(\s*)###\s*(BEGIN|END) SOLUTION\s*$", re.M)
# nbgrader's ClearSolutions writes Python into the string: "# YOUR CODE HERE" and this line
_NBGRADER_STUB = re.compile(r"^(\s*)raise NotImplementedError\(.*\)\s*$", re.M)
_DRIVER_LINE = re.compile(r"^\s*\d+[:(](?P<line>\d+)\)?(?:\(\d+\))?\s*:\s*(?P<text>.*)$")
_NUMBERED = re.compile(r"^(\d+): ?(.*)$", re.M)


def student_code(source: str, stub: str) -> str:
    r"""Ready the student's `source` to paste into a shader.

    The solution markers are commented out, nbgrader's Python stub replaced by the GLSL
    `stub`, and :data:`START` put in front.

    Examples
    --------
    >>> print(student_code("float f()\n{\n  ### BEGIN SOLUTION\n  return 1.0;\n"
    ...                    "  ### END SOLUTION\n}", stub="return 0.0;").splitlines()[3])
      // BEGIN SOLUTION
    """
    text = source.replace("\r\n", "\n")
    text = _MARKER.sub(lambda m: f"{m[1]}// {m[2]} SOLUTION", text)
    text = _NBGRADER_STUB.sub(lambda m: m[1] + stub.strip().replace("\n", "\n" + m[1]), text)
    text = re.sub(r"^(\s*)# YOUR CODE HERE\s*$", r"\1// YOUR CODE HERE", text, flags=re.M)
    return f"{START}\n{text}\n"


_NO_SOURCE: Any = object()  # a scene made without the student's source
_DRAWN: dict[Any, Any] = {}  # the scenes StudentShader.frame keeps


class StudentShader(_Scene):
    """A lecture's scene as the place a student's GLSL function is drawn (mixed in first).

    A shader exercise's declaration (:class:`labkit.grading.shader_exercise.GLSL`) names its host,
    a subclass of this mixed into the lecture's scene, and makes of it the scene that
    draws its function (:attr:`~labkit.grading.shader_exercise.GLSL.scene_type`, which sets
    :attr:`stub_source`, :attr:`shader_name` and :attr:`call`). The host says where the
    code goes: the student's function (after labkit's "not yet" picture) is declared at
    the fragment shader's :attr:`student_at` tag and the declaration's :attr:`call` put
    at :attr:`call_at`, in :meth:`student_effect`'s shader; :attr:`clear` says which of
    the lecture's own replacements are removed first (``"call"``: the one at
    :attr:`call_at`; ``"all"``). A scene that builds its own shader instead uses
    :meth:`student_declarations` and :attr:`call` itself.

    The scene takes the student's `source` (the :attr:`stub_source` "not yet" source
    when none is given) with nbgrader's `stub`, and says a compile error in the
    student's own lines (:meth:`student_error`), the scene closed.
    """

    #: Set by the exercise's declaration: the source of a scene made without the
    #: student's, how its errors name it, and the GLSL that calls the function.
    stub_source: str = ""
    shader_name: str = "your shader"
    call: str = ""
    #: The host's: where the student's code and the call go, what is cleared first, and
    #: the uniforms it declares for the student's function.
    student_at: str = "//VTK::Light::Dec"
    call_at: str = "//VTK::Light::Impl"
    clear: str = "call"
    uniforms: tuple[str, ...] = ()
    if TYPE_CHECKING:
        #: The host's GLSL effect, made by its lecture scene (see :meth:`student_effect`).
        effect: Any

    def __init__(self, source: str = _NO_SOURCE, *, stub: str = "",
                 size: tuple[int, int] | None = None, **params: Any) -> None:
        if source is _NO_SOURCE:
            source = self.stub_source
        if not isinstance(source, str):
            raise TypeError(f"source must be your GLSL as a str; got {type(source).__name__}")
        self.source, self.stub = source, stub
        super().__init__(size=size, **params)

    def student_declarations(self) -> str:
        """Declare the stub's picture (:data:`STUB_PICTURE`) and the student's code."""
        return STUB_PICTURE + student_code(self.source, self.stub)

    def student_effect(self) -> Any:
        """Return the :class:`~labkit.render.effects.GLSLEffect` the student's code goes into."""
        return self.effect

    def build(self, plotter: Any) -> None:
        """Build the lecture's scene, then put the student's code and call in its shader."""
        super().build(plotter)
        effect = self.student_effect()
        if self.clear == "all":
            effect.shader_property.ClearAllFragmentShaderReplacements()
        else:
            effect.shader_property.ClearFragmentShaderReplacement(self.call_at, True)
        effect.replace(stage="fragment", tag=self.student_at,
                       code=f"{self.student_at}\n{self.student_declarations()}")
        effect.replace(stage="fragment", tag=self.call_at, code=self.call.rstrip() + "\n")

    @classmethod
    def frame(cls, source: str, *, stub: str, size: tuple[int, int], params: dict) -> Any:
        """Render `source` at `params` over the scene's defaults (a shader exercise's check).

        The scene of each source is kept (compiled once), four at most.
        """
        return render_source(_DRAWN, lambda: cls(source, stub=stub, size=size), source,
                             params, key=(cls, source, stub, size))

    def render(self, **changes: Any) -> Any:
        """Render the scene; a compile error is raised in the student's own lines."""
        try:
            return super().render(**changes)
        except ShaderError as exc:
            raise self.student_error(exc) from None

    def student_error(self, error: ShaderError) -> ShaderError:
        """Close the scene (its program did not build); return `error` in the student's lines."""
        self.close()
        return in_student_lines(error, self.source, name=self.shader_name)


def in_student_lines(error: ShaderError, source: str, *, name: str = "your shader"
                     ) -> ShaderError:
    """`error` (a compile error of the whole wrapped shader) said in `source`'s lines.

    Each driver message about a line of the student's code reads ``line N: message``
    with that line quoted; messages about labkit's own lines (which a student's code can
    break, e.g. by a missing brace) are kept and said to be beyond their code.
    """
    numbered = dict((int(n), code) for n, code in _NUMBERED.findall(error.source))
    start = next((n for n, code in numbered.items() if code.strip() == START), None)
    own = source.replace("\r\n", "\n").split("\n")
    found = []
    for raw in error.log.splitlines():
        match = _DRIVER_LINE.match(re.sub(r"^vtkShaderProgram \(0x[0-9a-f]+\): ", "", raw))
        if match is None or "error" not in match["text"].lower():
            continue
        line, text = int(match["line"]), match["text"].strip()
        if start is not None and start < line <= start + len(own):
            n = line - start
            found.append(f"  line {n}: {text}\n    {n:4d} | {own[n - 1].rstrip()}")
        else:
            found.append(f"  after your code (labkit's line {line}): {text}")
    if not found:
        found = [f"  {line.strip()}" for line in error.log.splitlines() if line.strip()][:6]
    message = f"{name} did not compile:\n" + "\n".join(dict.fromkeys(found))
    return ShaderError(message, log=error.log, source=error.source)


def prepare_rendering() -> None:
    """Ready this process, before it forks sandboxed children that render.

    Mesa is made single-threaded (:data:`SINGLE_THREADED_MESA`, read when its first
    context is made), and one tiny frame is drawn here, so that what a first window
    does once a process (load VTK and Mesa, probe the OpenGL libraries with
    ``ldconfig``, PyVista's ``xset`` display check, start llvmpipe) is done before the
    fork: a child then makes its window without starting a thread or a process.
    """
    from labkit.render.plotter import grab, make_plotter

    os.environ.update(SINGLE_THREADED_MESA)
    plotter = make_plotter((8, 8), lighting=None)
    try:
        grab(plotter, context="prepare_rendering")
    finally:
        plotter.close()


def render_source(scenes: dict, make: Any, source: str, params: dict, *,
                  key: Any = None) -> Any:
    """Render `source` with the scene ``make()`` built for it, at `params` over its defaults.

    So a frame depends on its own parameters alone, not on the calls before it,
    whichever process makes them.

    `scenes` keeps the scene of each source (or `key`: compiled once; four at most); a
    scene whose shader does not compile is dropped.
    """
    key = source if key is None else key
    scene = scenes.get(key)
    if scene is None:
        scene = make()
        if len(scenes) >= 4:
            scenes.pop(next(iter(scenes))).close()
        scenes[key] = scene
    defaults = {c.name: c.value for c in scene.controls() if hasattr(c, "value")
                and c.name in scene.params}
    try:
        return scene.render(**{**defaults, **params})
    except ShaderError:
        scenes.pop(key, None)
        raise
