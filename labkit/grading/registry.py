"""Where exercises are found: one module per lecture in :mod:`labkit.grading.exercises`.

Each module there defines ``EXERCISES``, a list of :class:`~labkit.grading.Exercise`,
whose ids start with the module's name (``labkit/grading/exercises/envmap.py`` holds
``envmap.*``).
"""

from __future__ import annotations

import importlib
import pkgutil

from labkit.grading.exercise import Exercise

__all__ = ["all_exercises", "get_exercise"]


def _load(module: str) -> dict[str, Exercise]:
    try:
        mod = importlib.import_module(f"labkit.grading.exercises.{module}")
    except ModuleNotFoundError as exc:
        if exc.name != f"labkit.grading.exercises.{module}":
            raise
        return {}
    return {ex.id: ex for ex in getattr(mod, "EXERCISES", ())}


def get_exercise(exercise_id: str) -> Exercise:
    """Return the exercise with this id.

    Examples
    --------
    >>> get_exercise("basics.lambert").points
    2.0
    >>> get_exercise("basics.nope")
    Traceback (most recent call last):
    ...
    KeyError: "no exercise 'basics.nope'; known in module 'basics': 'basics.lambert'"
    """
    if not isinstance(exercise_id, str):
        raise TypeError(f"exercise_id must be a str like 'envmap.reflect'; got "
                        f"{exercise_id!r}")
    module = exercise_id.partition(".")[0]
    found = _load(module)
    if exercise_id not in found:
        known = ", ".join(repr(k) for k in sorted(found)) or "none"
        raise KeyError(f"no exercise {exercise_id!r}; known in module {module!r}: {known}")
    return found[exercise_id]


def all_exercises() -> dict[str, Exercise]:
    """Every registered exercise, by id."""
    import labkit.grading.exercises as package

    found: dict[str, Exercise] = {}
    for info in pkgutil.iter_modules(package.__path__):
        found.update(_load(info.name))
    return found
