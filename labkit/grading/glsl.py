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

import functools
import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

__all__ = ["GLSL", "glsl_exercise", "is_stub", "student_function"]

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

    A stub raises ``NotImplementedError`` (so it is "not attempted", 0 points, as a
    Python stub is); anything but a string is a TypeError naming the variable.
    `render` replaces the exercise's renderer (the notebook passes its helper process).
    """
    name = exercise.function
    if not isinstance(source, str):
        raise TypeError(f"{name} must be your GLSL source as a string (\"\"\"...\"\"\"); "
                        f"got {type(source).__name__}")
    draw = exercise.glsl.render if render is None else render

    def shade(*args: Any, **params: Any) -> Any:
        if is_stub(source):
            raise NotImplementedError(f"{name} is still the stub (it draws 'not yet')")
        return draw(source, *args, **params)

    shade.__name__ = name
    return shade
