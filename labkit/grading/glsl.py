"""Shader exercises: the student's answer is GLSL source, judged by the frames it renders.

A shader exercise is an :class:`~labkit.grading.Exercise` with a :class:`GLSL` part. Its
cases are parameter settings of the lecture's scene; the student's "function" is their
source bound to the exercise's renderer (:func:`student_function`), the reference is
the same renderer with the reference source, and the frames are compared as images.
So the one scoring rule of :mod:`labkit.grading.scoring` scores shaders too.

The renderer is reached only through the exercise's data (``GLSL.render``, a function
of a ``labkit.render.<lecture>`` module), so this module imports nothing of the
render layer. In the notebook, :func:`labkit.check` renders in a helper process
(:mod:`labkit.grading._glsl_child`), so that a shader that never ends is stopped by the
time limit; ``labkit grade`` renders inside the sandboxed exercise process.
"""

from __future__ import annotations

import ast
import functools
import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

__all__ = ["GLSL", "ShaderLiteralError", "glsl_exercise", "is_not_yet", "is_stub",
           "not_yet_source", "shader_literal", "student_function"]

#: Longest cell the grader parses for a shader's string literal.
MAX_CELL_CHARS = 200_000

# A stub still calls labkit's "not yet" picture, or still holds nbgrader's Python stub.
_STUB = re.compile(r"labkitNotYet|^\s*raise NotImplementedError\(.*\)\s*$", re.M)


@dataclass(frozen=True)
class GLSL:
    """The shader part of an exercise.

    Parameters
    ----------
    render : callable
        ``render(source, **params) -> (H, W, 3) uint8``, a module-level function (the
        notebook's helper process finds it by name); raises ``labkit.ShaderError`` with
        the driver's message in the student's line numbers when `source` does not compile.
    solution : str
        The reference GLSL.
    stub : str
        The GLSL lines that replace the solution in a student copy; they compile and
        draw labkit's "not yet" stripes (they call ``labkitNotYet``).
    scene : callable
        ``scene(source) -> Scene``: the lecture's live scene running `source`.
    """

    render: Callable[..., Any]
    solution: str
    stub: str
    scene: Callable[[str], Any]

    def __post_init__(self) -> None:
        if not _STUB.search(self.stub):
            raise ValueError("a GLSL stub must call labkitNotYet(...), the 'not yet' picture; "
                             f"got {self.stub!r}")


def is_stub(source: str) -> bool:
    """Whether `source` is an untouched stub (labkit's, or nbgrader's Python line).

    Examples
    --------
    >>> is_stub("vec4 f(vec2 p) {\\n  return vec4(labkitNotYet(p), 1.0);\\n}")
    True
    >>> is_stub("vec4 f(vec2 p) {\\n  # YOUR CODE HERE\\n  raise NotImplementedError()\\n}")
    True
    >>> is_stub("vec4 f(vec2 p) { return vec4(1.0); }")
    False
    """
    return _STUB.search(source) is not None


class ShaderLiteralError(ValueError):
    """A shader cell whose GLSL is not one string literal the grader can read."""


def shader_literal(source: str, name: str) -> str:
    r"""The GLSL of a shader cell: the string literal assigned to `name` at its top level.

    The grader reads the shader from the cell's syntax tree and never runs the cell, so
    the answer must be a literal (``name = '...'`` with triple quotes; adjacent literals
    are one). The last such assignment counts, as it would when the cell runs.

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
    labkit.grading.glsl.ShaderLiteralError: mirror must be your shader written as one ...
    line 1 computes it
    """
    if not isinstance(source, str) or len(source) > MAX_CELL_CHARS:
        raise ShaderLiteralError(f"the cell must be text of at most {MAX_CELL_CHARS} "
                                 "characters")
    try:
        tree = ast.parse(source)
    except (SyntaxError, ValueError) as exc:
        line = getattr(exc, "lineno", None)
        raise ShaderLiteralError(f"the cell does not parse as Python (line {line}: "
                                 f"{getattr(exc, 'msg', exc)}); {name} must be one string "
                                 "literal") from None
    except (RecursionError, MemoryError):
        raise ShaderLiteralError("the cell is nested too deeply to read") from None
    found: ast.expr | None = None
    for node in tree.body:
        targets: list[ast.expr] = []
        if isinstance(node, ast.Assign):
            targets = node.targets
        elif isinstance(node, (ast.AnnAssign, ast.AugAssign)) and node.value is not None:
            targets = [node.target]
        if any(isinstance(t, ast.Name) and t.id == name for t in targets):
            found = node.value if not isinstance(node, ast.AugAssign) else node  # type: ignore[assignment]
    if found is None:
        raise ShaderLiteralError(f"the cell does not assign {name} (write {name} = "
                                 '"""...""" with your shader)')
    if not (isinstance(found, ast.Constant) and isinstance(found.value, str)):
        raise ShaderLiteralError(f'{name} must be your shader written as one string literal '
                                 f'({name} = """..."""), since the grader reads it without '
                                 f"running the cell; line {found.lineno} computes it")
    return found.value


def not_yet_source(glsl: GLSL) -> str:
    r"""The stub shader: the reference's signature with the stub as its body, which
    draws labkit's "not yet" picture.

    Examples
    --------
    >>> g = GLSL(render=print, solution="vec3 f(vec2 p)\n{\n  return vec3(p, 0.0);\n}\n",
    ...          stub="return labkitNotYet(p);", scene=print)
    >>> print(not_yet_source(g))
    vec3 f(vec2 p)
    {
      return labkitNotYet(p);
    }
    <BLANKLINE>
    """
    signature = glsl.solution[:glsl.solution.index("{")].rstrip()
    return f"{signature}\n{{\n  {glsl.stub.strip()}\n}}\n"


def is_not_yet(frame: Any, not_yet: Any) -> bool:
    """Whether `frame` is the "not yet" picture `not_yet` (99.9% of its pixels within
    2/255): what an untouched stub draws, whatever its text says."""
    import numpy as np

    got, want = np.asarray(frame), np.asarray(not_yet)
    if got.shape != want.shape or got.dtype.kind not in "uif":
        return False
    close = np.abs(got.astype(np.float64) - want.astype(np.float64)) <= 2.0
    return bool(np.all(close, axis=-1).mean() >= 0.999)


def _reference(render: Callable[..., Any], solution: str, *args: Any, **params: Any) -> Any:
    return render(solution, *args, **params)


def glsl_exercise(exercise_id: str, *, glsl: GLSL, cases: tuple, points: float = 1.0,
                  pixel_tolerance: float = 8 / 255, pixel_fraction: float = 0.99,
                  hint: str = "") -> Any:
    """An :class:`~labkit.grading.Exercise` whose answer is GLSL, judged as images."""
    from labkit.grading.exercise import Exercise

    return Exercise(exercise_id, reference=functools.partial(_reference, glsl.render,
                                                             glsl.solution),
                    cases=cases, points=points, compare="image",
                    pixel_tolerance=pixel_tolerance, pixel_fraction=pixel_fraction,
                    hint=hint, glsl=glsl)


def student_function(exercise: Any, source: Any, *,
                     render: Callable[..., Any] | None = None) -> Callable[..., Any]:
    """The student's `source` as the function the cases call: ``f(**params) -> frame``.

    Anything but a string is a TypeError naming the variable. Whether it is still the
    stub is decided by the picture it draws (:func:`is_not_yet`), by the judge, never by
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
