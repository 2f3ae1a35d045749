"""While an exercise is checked or graded, labkit's own answer to it is not available.

Every exercise's reference ships in the package (``labkit.envmap.reflect`` is the
reference of ``envmap.reflect``), so a student's function could just call it. A guard
swaps the reference function's code object for a trap: every way of reaching that one
function object — any module path, the registry, ``solution_or_reference``, an alias
saved before grading — then runs the trap instead, which reports the call and raises
:class:`UsesReferenceError`. Other exercises' references are untouched, so they stay
usable as building blocks.

In the notebook, :func:`guarded` installs it around the student's calls: while they run,
the reference refuses on every thread (a thread the student started cannot answer for
them), and no working copy of it is kept anywhere a student's code could look; outside
them it works as usual. (The grader's sandbox needs no trap: nothing of labkit but the
exercise's building blocks is there.)

Examples
--------
>>> from labkit import basics
>>> import threading
>>> with guarded("basics.lambert") as calls:
...     def other_thread():
...         try:
...             basics.lambert([0, 0, 1], [0, 0, 1])
...         except UsesReferenceError as exc:
...             print(exc)
...     thread = threading.Thread(target=other_thread)
...     thread.start(); thread.join()
labkit's reference basics.lambert cannot answer while basics.lambert is checked
>>> calls, float(basics.lambert([0, 0, 1], [0, 0, 1]))
([1], 1.0)
"""

from __future__ import annotations

import threading
import types
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

__all__ = ["UsesReferenceError", "guarded", "reference_copy"]

_HOOK = "__labkit_reference_trap__"
_TRAP_SOURCE = f"def trap(*args, **kwargs):\n    return {_HOOK}(KEY, args, kwargs)\n"
_lock = threading.Lock()
_active: dict[str, list[int]] = {}


class UsesReferenceError(Exception):
    """Raised by labkit's reference of the exercise being checked or graded."""


def _functions(exercise_id: str) -> list[types.FunctionType]:
    from labkit.grading.registry import get_exercise

    found, function = [], get_exercise(exercise_id).reference
    while isinstance(function, types.FunctionType) and function not in found:
        found.append(function)
        function = getattr(function, "__wrapped__", None)
    return found


def _trap_code(original: types.CodeType, key: str) -> types.CodeType:
    namespace: dict[str, Any] = {}
    exec(compile(_TRAP_SOURCE.replace("KEY", repr(key)), original.co_filename, "exec"),
         namespace)
    names = {"co_name": original.co_name, "co_firstlineno": original.co_firstlineno}
    if hasattr(original, "co_qualname"):  # Python 3.11+
        names["co_qualname"] = original.co_qualname
    return namespace["trap"].__code__.replace(**names)


def _is_trapped(function: types.FunctionType) -> bool:
    return _HOOK in function.__code__.co_names


def reference_copy(exercise_id: str) -> types.FunctionType:
    """Copy the exercise's reference so that the guard does not refuse the copy.

    It is for a test that checks the reference against its own cases:
    ``labkit.check(id, reference)`` is, by design, "uses labkit's reference".

    Examples
    --------
    >>> import labkit
    >>> labkit.check("basics.lambert", reference_copy("basics.lambert")).status
    'passed'
    """
    function = _functions(exercise_id)[0]
    copy = types.FunctionType(function.__code__, function.__globals__, function.__name__,
                              function.__defaults__, function.__closure__)
    copy.__kwdefaults__ = function.__kwdefaults__
    copy.__doc__ = function.__doc__
    # a marker on the function object (typeshed knows no such attribute): not a solution
    copy._labkit_reference_copy = True  # type: ignore[attr-defined]
    return copy


@contextmanager
def guarded(exercise_id: str) -> Iterator[list[int]]:
    """Make the exercise's reference raise :class:`UsesReferenceError` within the block.

    The refusal holds on every thread; the yielded list counts the calls refused.
    """
    functions = _functions(exercise_id)
    calls: list[int] = []
    saved = []
    with _lock:
        for number, function in enumerate(functions):
            if _is_trapped(function):  # already guarded (a check inside a check)
                continue
            key = f"{exercise_id}#{number}"
            _active[key] = calls
            function.__globals__[_HOOK] = _notebook_hook
            saved.append((key, function, function.__code__))
            function.__code__ = _trap_code(function.__code__, key)
    try:
        yield calls
    finally:
        with _lock:
            for key, function, code in saved:
                function.__code__ = code
                _active.pop(key, None)


def _notebook_hook(key: str, args: tuple, kwargs: dict) -> Any:
    _active[key].append(1)
    exercise_id = key.partition("#")[0]
    raise UsesReferenceError(f"labkit's reference {exercise_id} cannot answer while "
                             f"{exercise_id} is checked")
