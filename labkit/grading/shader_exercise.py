"""Shader exercises: the student's answer is GLSL source, judged by the frames it renders.

A shader exercise is an :class:`~labkit.grading.Exercise` with a :class:`GLSL` part. Its
cases are parameter settings of the lecture's scene; the student's "function" is their
source bound to the exercise's renderer (:func:`student_function`), the reference is
the same renderer with the reference source, and the frames are compared as images.
So the one scoring rule of :mod:`labkit.grading.scoring` scores shaders too.

The renderer is reached only through the exercise's data (the declaration's host, a
scene class of a ``labkit.render.<lecture>`` module), so this module imports nothing of
the render layer. In the notebook, :func:`labkit.check` renders in a helper process
(:mod:`labkit.grading._render_helper`), so that a shader that never ends is stopped by the
time limit; ``labkit grade`` renders inside the sandboxed exercise process.
"""

from __future__ import annotations

import ast
import functools
import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from labkit.grading import _syntax

__all__ = ["GLSL", "ShaderLiteralError", "is_stub", "is_stub_frame", "reference_of",
           "shader_literal", "student_function"]

#: Longest cell the grader parses for a shader's string literal.
MAX_CELL_CHARS = 200_000

# A stub still calls labkit's "not yet" picture, or still holds nbgrader's Python stub.
_STUB_TEXT = re.compile(r"labkitNotYet|^\s*raise NotImplementedError\(.*\)\s*$", re.M)


#: The GLSL that returns labkit's "not yet" picture, by the function's return type.
_STUB_RETURNS = {
    "vec3": "return labkitNotYet(gl_FragCoord.xy);",
    "vec4": "return vec4(labkitNotYet(gl_FragCoord.xy), 1.0);",
    "float": "return labkitNotYet(gl_FragCoord.xy).r;",
}
_SIGNATURE = re.compile(r"^\s*(?P<returns>[A-Za-z_]\w*)\s+(?P<name>[A-Za-z_]\w*)\s*"
                        r"\((?P<params>[^()]*)\)\s*$")

#: One cache of the scene classes made from declarations (see :attr:`GLSL.scene_type`).
_SCENE_TYPES: dict[Any, type] = {}


@dataclass(frozen=True)
class GLSL:
    """The shader part of an exercise: everything about its GLSL, declared once.

    From this one declaration follow the student's stub (:attr:`stub`), the scene that
    draws their function (:attr:`scene_type`, :meth:`scene`), the frame a case is
    checked by (:meth:`render`), ``labkit.shader_scene(...)``'s live view, and the shape
    ``labkit assign`` expects of the notebook's solution cell.

    Parameters
    ----------
    signature : str
        The function the student writes, e.g. ``"vec3 bumpShade(vec2 st, vec3 toLight)"``;
        it returns ``float``, ``vec3`` or ``vec4``.
    solution : str
        The reference shader: the whole function (starting with `signature`), or its
        body alone (what goes between the braces).
    host : type
        The lecture's scene the function is drawn in: a
        :class:`labkit.render.student.StudentShader` subclass, which says where the
        student's code is declared and where `call` goes in its fragment shader.
    call : str
        The GLSL the scene runs to call the function (e.g. ``"fragOutput0 =
        vec4(f(x), 1.0);"``), at the host's ``call_at`` tag.
    uniforms : tuple of str
        The host's uniforms the function may use (each must be one the host declares in
        its ``uniforms``); said in the stub's docstring and checked here.
    size : (int, int), default: (192, 192)
        The frames the cases are checked at (width, height).
    live_size : (int, int), optional
        The live view's frame (``labkit.shader_scene``); default twice `size`.
    name : str
        How errors name the shader: ``"your {name} shader"`` (default: the function's
        name).

    Examples
    --------
    >>> from labkit.render.student import StudentShader
    >>> class Quad(StudentShader):
    ...     uniforms = ("tint",)
    >>> g = GLSL("vec3 f(vec2 p)", "return vec3(p, 0.0);", host=Quad, call="f(p);",
    ...          uniforms=("tint",))
    >>> print(g.solution)
    vec3 f(vec2 p)
    {
      return vec3(p, 0.0);
    }
    <BLANKLINE>
    >>> g.stub
    'return labkitNotYet(gl_FragCoord.xy);'
    """

    signature: str
    solution: str
    host: Any
    call: str
    uniforms: tuple[str, ...] = ()
    size: tuple[int, int] = (192, 192)
    live_size: tuple[int, int] | None = None
    name: str = ""

    def __post_init__(self) -> None:
        """Check every field, naming it, the rule and what it got; complete `solution`."""
        match = _SIGNATURE.match(self.signature) if isinstance(self.signature, str) else None
        if match is None:
            raise ValueError("GLSL signature must look like 'vec3 name(vec2 p, ...)'; got "
                             f"{self.signature!r}")
        if match["returns"] not in _STUB_RETURNS:
            raise ValueError(f"GLSL signature must return one of {tuple(_STUB_RETURNS)} "
                             f"(the 'not yet' picture is a colour); {self.signature!r} "
                             f"returns {match['returns']!r}")
        if not isinstance(self.solution, str) or not self.solution.strip():
            raise ValueError(f"GLSL solution of {self.signature!r} must be the reference "
                             "shader as a str")
        solution = self.solution
        head = solution.split("{", 1)[0]
        if "{" not in solution or not _SIGNATURE.match(head):
            solution = f"{self.signature.strip()}\n{{\n{_indent(solution)}}}\n"
        elif " ".join(head.split()) != " ".join(self.signature.split()):
            raise ValueError(f"GLSL solution must start with its signature "
                             f"{self.signature.strip()!r}; it starts {head.strip()!r}")
        object.__setattr__(self, "solution", solution)
        object.__setattr__(self, "uniforms", tuple(self.uniforms))
        # a StudentShader subclass (known by what it does: this module imports no render)
        if not (isinstance(self.host, type) and callable(getattr(self.host, "frame", None))
                and hasattr(self.host, "student_declarations")):
            raise ValueError("GLSL host must be a labkit.render.student.StudentShader "
                             f"subclass (the scene the function is drawn in); got {self.host!r}")
        offered = tuple(getattr(self.host, "uniforms", ()))
        unknown = [u for u in self.uniforms if u not in offered]
        if unknown:
            raise ValueError(f"GLSL uniforms: {self.host.__name__} declares "
                             f"{', '.join(offered) or 'none'}; {', '.join(unknown)} is not "
                             "among them")
        if not isinstance(self.call, str) or self.function not in self.call:
            raise ValueError(f"GLSL call must be the GLSL that calls {self.function}(...); "
                             f"got {self.call!r}")
        for label in ("size", "live_size"):
            value = getattr(self, label)
            if value is None:
                continue
            if (not isinstance(value, tuple) or len(value) != 2
                    or not all(isinstance(v, int) and 8 <= v <= 4096 for v in value)):
                raise ValueError(f"GLSL {label} must be (width, height), whole pixels from 8 "
                                 f"to 4096; got {value!r}")

    @property
    def function(self) -> str:
        """The GLSL function's name (``bumpShade``)."""
        return _signature_parts(self.signature)["name"]

    @property
    def stub(self) -> str:
        """The GLSL line that replaces the solution in a student copy.

        It compiles and returns the stub's "not yet" picture, in the function's return
        type.
        """
        return _STUB_RETURNS[_signature_parts(self.signature)["returns"]]

    @property
    def stub_source(self) -> str:
        r"""The whole stub function: what a scene made without the student's draws.

        It is the reference's signature with :attr:`stub` as its body, drawing labkit's
        "not yet" picture; its frame at a case is what an untouched stub is known by.

        Examples
        --------
        >>> from labkit.render.student import StudentShader
        >>> g = GLSL("vec3 f(vec2 p)", "return vec3(p, 0.0);", host=StudentShader,
        ...          call="f(p)")
        >>> print(g.stub_source)
        vec3 f(vec2 p)
        {
          return labkitNotYet(gl_FragCoord.xy);
        }
        <BLANKLINE>
        """
        return f"{self.signature.strip()}\n{{\n  {self.stub}\n}}\n"

    @property
    def scene_type(self) -> type[Any]:
        """The host scene class made to draw this function (made once per declaration)."""
        made = _SCENE_TYPES.get(self)
        if made is None:
            made = type(self.host.__name__, (self.host,), {
                "__module__": self.host.__module__, "__qualname__": self.host.__qualname__,
                "__doc__": f"{self.host.__name__} drawing the student's {self.function}.",
                "stub_source": self.stub_source, "call": self.call, "glsl": self,
                "shader_name": f"your {self.name or self.function} shader"})
            _SCENE_TYPES[self] = made
        return made

    def scene(self, source: str) -> Any:
        """Make the live scene running `source` (``labkit.shader_scene``'s view)."""
        size = self.live_size or (2 * self.size[0], 2 * self.size[1])
        return self.scene_type(source, stub=self.stub, size=size)

    def render(self, source: str, *args: Any, **params: Any) -> Any:
        """Render `source` at `params` over the scene's defaults: ``(H, W, 3)`` uint8.

        Raises ``labkit.ShaderError`` in the student's lines when it does not compile.
        The scene of each source is kept (compiled once); four are kept at most.
        """
        if args:
            raise TypeError(f"a shader's views are keyword parameters; got {args!r}")
        return self.scene_type.frame(source, stub=self.stub, size=self.size, params=params)


def _signature_parts(signature: str) -> re.Match[str]:
    """Match a signature :class:`GLSL` has checked: its return type, name and parameters."""
    match = _SIGNATURE.match(signature)
    if match is None:  # GLSL.__post_init__ refuses such a signature
        raise ValueError(f"GLSL signature must look like 'vec3 name(vec2 p, ...)'; got "
                         f"{signature!r}")
    return match


def _indent(body: str) -> str:
    lines = [line.rstrip() for line in body.strip("\n").split("\n")]
    margin = min((len(line) - len(line.lstrip()) for line in lines if line.strip()), default=0)
    return "".join(f"  {line[margin:]}\n" if line.strip() else "\n" for line in lines)


def is_stub(source: str) -> bool:
    r"""Whether `source` is an untouched stub (labkit's, or nbgrader's Python line).

    Examples
    --------
    >>> is_stub("vec4 f(vec2 p) {\n  return vec4(labkitNotYet(p), 1.0);\n}")
    True
    >>> is_stub("vec4 f(vec2 p) {\n  # YOUR CODE HERE\n  raise NotImplementedError()\n}")
    True
    >>> is_stub("vec4 f(vec2 p) { return vec4(1.0); }")
    False
    """
    return _STUB_TEXT.search(source) is not None


class ShaderLiteralError(ValueError):
    """A shader cell whose GLSL is not one string literal the grader can read."""


def shader_literal(source: str, name: str) -> str:
    r"""Read a shader cell's GLSL: the string literal assigned to `name` at its top level.

    The grader reads the shader from the cell's syntax tree and never runs the cell, so
    the answer must be a literal (``name = '...'`` with triple quotes; adjacent literals
    are one). What counts is the cell's last binding of `name`, as when the cell runs:
    it must be such an assignment at the cell's top level (a later ``def``, import,
    loop, conditional or computed assignment of the name is refused).

    Raises
    ------
    ShaderLiteralError
        When the cell does not parse, assigns `name` something computed, or not at all.

    Examples
    --------
    >>> shader_literal("mirror = 'vec3 mirror() { return vec3(1.0); }'", "mirror")
    'vec3 mirror() { return vec3(1.0); }'
    >>> shader_literal("mirror = 'vec3 ' + 'mirror()'", "mirror")
    Traceback (most recent call last):
    ...
    labkit.grading.shader_exercise.ShaderLiteralError: mirror must be your shader written as one ...
    line 1 computes or rebinds it
    """
    if not isinstance(source, str) or len(source) > MAX_CELL_CHARS:
        raise ShaderLiteralError(f"the cell must be text of at most {MAX_CELL_CHARS} "
                                 "characters")
    try:
        tree = _syntax.parse(source)
    except (SyntaxError, ValueError) as exc:
        line = getattr(exc, "lineno", None)
        raise ShaderLiteralError(f"the cell does not parse as Python (line {line}: "
                                 f"{getattr(exc, 'msg', exc)}); {name} must be one string "
                                 "literal") from None
    except (RecursionError, MemoryError):
        raise ShaderLiteralError("the cell is nested too deeply to read") from None
    bindings = _bindings(tree, name)
    if not bindings:
        raise ShaderLiteralError(f"the cell does not assign {name} (write {name} = "
                                 '"""...""" with your shader)')
    last = bindings[-1]  # what the cell leaves in the name, once it has run
    if last in tree.body and isinstance(last, (ast.Assign, ast.AnnAssign)) and \
            isinstance(last.value, ast.Constant) and isinstance(last.value.value, str):
        return last.value.value
    raise ShaderLiteralError(
        f'{name} must be your shader written as one string literal ({name} = '
        f'"""...""" at the top of the cell), since the grader reads it without '
        f"running the cell; line {last.lineno} computes or rebinds it")


def _bindings(tree: ast.Module, name: str) -> list[ast.stmt]:
    """List the statements of the cell's own scope that bind `name`, in order.

    They are assignments, definitions, imports, loop and ``with`` targets, wherever they
    sit (inside an ``if`` too), but not inside a function or a class, which have scopes
    of their own.
    """
    found: list[ast.stmt] = []

    def binds(node: ast.AST) -> bool:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            return node.name == name
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            return any((a.asname or a.name.split(".")[0]) == name for a in node.names)
        if isinstance(node, (ast.Global, ast.Nonlocal)):
            return name in node.names
        if any(getattr(h, "name", None) == name for h in getattr(node, "handlers", ())):
            return True  # except ... as name
        return any(isinstance(n, ast.Name) and n.id == name and isinstance(n.ctx, ast.Store)
                   for n in ast.walk(node) if not isinstance(n, ast.stmt) or n is node)

    def visit(statements: list[ast.stmt]) -> None:
        for statement in statements:
            if binds(statement):
                found.append(statement)
            if isinstance(statement, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                continue
            for field in ("body", "orelse", "finalbody", "handlers", "cases"):
                inner = getattr(statement, field, None)
                if isinstance(inner, list):
                    visit([s for s in inner if isinstance(s, ast.stmt)] +
                          [s for h in inner if not isinstance(h, ast.stmt)
                           for s in getattr(h, "body", [])])

    visit(tree.body)
    return found


def is_stub_frame(frame: Any, stub_frame: Any) -> bool:
    """Tell whether `frame` is the stub's picture `stub_frame`.

    It is when 99.9% of its pixels are within 2/255 of it: what an untouched stub draws,
    whatever its text says.
    """
    import numpy as np

    got, want = np.asarray(frame), np.asarray(stub_frame)
    if got.shape != want.shape or got.dtype.kind not in "uif":
        return False
    close = np.abs(got.astype(np.float64) - want.astype(np.float64)) <= 2.0
    return bool(np.all(close, axis=-1).mean() >= 0.999)


def _reference(glsl: GLSL, *args: Any, **params: Any) -> Any:
    return glsl.render(glsl.solution, *args, **params)


def reference_of(glsl: GLSL) -> Callable[..., Any]:
    """Make a shader exercise's reference: `glsl`'s renderer with its reference shader."""
    return functools.partial(_reference, glsl)


def student_function(exercise: Any, source: Any, *,
                     render: Callable[..., Any] | None = None) -> Callable[..., Any]:
    """Bind the student's `source` to the function the cases call: ``f(**params) -> frame``.

    Anything but a string is a TypeError naming the variable. Whether it is still the
    stub is decided by the picture it draws (:func:`is_stub_frame`), by the judge, never by
    its text. `render` replaces the exercise's renderer (the notebook passes its helper
    process).
    """
    name = exercise.function
    if not isinstance(source, str):
        raise TypeError(f"{name} must be your GLSL source as a string (\"\"\"...\"\"\"); "
                        f"got {type(source).__name__}")
    draw = exercise.glsl.render if render is None else render

    def shade(*args: Any, **params: Any) -> Any:
        return draw(source, *args, **params)

    shade.__name__ = name
    return shade
