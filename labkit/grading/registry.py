"""Where exercises are found: labkit's own, an installed package's, and a course's.

Three places declare exercises, each as ``EXERCISES``, a list of
:class:`~labkit.grading.Exercise`:

1. **labkit's own**: one module per lecture in :mod:`labkit.grading.exercises` (the
   module ``envmap`` holds ``envmap.*``);
2. **installed packages**: each entry point of the group ``labkit.exercises`` names a
   module (its ``EXERCISES``) or a list;
3. **the course**: the folder that holds the course's notebooks folder (``mycourse/``
   for ``mycourse/notebooks/``) may hold ``exercises.py`` or an ``exercises/`` package.

A later place wins: an exercise of the course with a shipped id replaces the shipped one
(how a course changes points or adds cases, see :meth:`Exercise.changed`), and a
course's ``LEAVE_OUT`` list of ids removes shipped exercises from it.

Which course: the `course` argument (a folder, or None for none); by default the folder
named by the environment variable ``LABKIT_COURSE`` (empty: none), else the first of the
working folder and the two above it that holds ``exercises.py`` or
``exercises/__init__.py`` (a kernel started in ``mycourse/notebooks/`` finds
``mycourse/``). The grader never guesses: it passes the course its bundle carries.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import os
import pkgutil
import sys
from pathlib import Path
from typing import Any

from labkit.grading.exercise import Exercise

__all__ = ["COURSE_ENV", "ENTRY_POINT_GROUP", "CourseError", "all_exercises", "course_files",
           "declared_in", "find_course", "get_exercise", "shipped"]

#: The environment variable that names the course folder ("" for none).
COURSE_ENV = "LABKIT_COURSE"
#: The entry point group an installed package registers its exercises under.
ENTRY_POINT_GROUP = "labkit.exercises"

AUTO: Any = "auto"  # find the course from the environment and the working folder

class CourseError(ValueError):
    """A course's exercises module cannot be loaded, or declares something wrong."""


def _load(module: str) -> dict[str, Exercise]:
    try:
        mod = importlib.import_module(f"labkit.grading.exercises.{module}")
    except ModuleNotFoundError as exc:
        if exc.name != f"labkit.grading.exercises.{module}":
            raise
        return {}
    return {ex.id: ex for ex in getattr(mod, "EXERCISES", ())}


def shipped() -> dict[str, Exercise]:
    """Return labkit's own exercises, by id (what a course may change)."""
    import labkit.grading.exercises as package

    found: dict[str, Exercise] = {}
    for info in pkgutil.iter_modules(package.__path__):
        if not info.name.startswith("_"):
            found.update(_load(info.name))
    return found


def _holds_exercises(folder: Path) -> Path | None:
    for candidate in (folder / "exercises.py", folder / "exercises" / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def find_course(start: str | Path | None = None) -> Path | None:
    """Find the course folder for work in `start` (default: the working folder).

    It is `start` or one of the two folders above it that holds ``exercises.py`` or an
    ``exercises/`` package; ``LABKIT_COURSE`` decides when `start` is not given.
    """
    if start is None:
        named = os.environ.get(COURSE_ENV)
        if named is not None:
            return Path(named).resolve() if named else None
        try:
            start = Path.cwd()
        except OSError:
            return None
    folder = Path(start).resolve()
    for candidate in [folder, *folder.parents][:3]:
        if _holds_exercises(candidate):
            return candidate
    return None


def course_files(course: str | Path) -> dict[str, bytes]:
    """Read the course's exercises module as files, by path relative to `course`.

    That is ``exercises.py``, or every ``.py`` of ``exercises/``: what a bundle carries.
    """
    course = Path(course)
    module = _holds_exercises(course)
    if module is None:
        raise CourseError(f"{course} holds neither exercises.py nor exercises/__init__.py")
    if module.name == "exercises.py":
        return {"exercises.py": module.read_bytes()}
    return {p.relative_to(course).as_posix(): p.read_bytes()
            for p in sorted((course / "exercises").rglob("*.py"))
            if "__pycache__" not in p.parts}


def _import_course(course: Path) -> Any:
    module = _holds_exercises(course)
    if module is None:
        raise CourseError(f"course folder {course} holds neither exercises.py nor "
                          "exercises/__init__.py")
    digest = hashlib.sha256(b"".join(course_files(course).values())).hexdigest()[:12]
    name = f"labkit_course_{digest}"
    if name in sys.modules:
        return sys.modules[name]
    package = module.name == "__init__.py"
    spec = importlib.util.spec_from_file_location(
        name, module, submodule_search_locations=[str(module.parent)] if package else None)
    if spec is None or spec.loader is None:
        raise CourseError(f"course folder {course}: {module.name} cannot be loaded as a "
                          "Python module")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    try:
        spec.loader.exec_module(mod)
    except Exception as exc:
        del sys.modules[name]
        raise CourseError(f"{module}: loading it raised {type(exc).__name__}: {exc}") from exc
    return mod


def _declared(source: str, value: Any) -> list[Exercise]:
    """`value`'s ``EXERCISES`` (a module) or `value` itself (a list), checked."""
    listed = getattr(value, "EXERCISES", value)
    if not isinstance(listed, (list, tuple)):
        raise CourseError(f"{source}: EXERCISES must be a list of labkit.grading.Exercise; "
                          f"got {type(listed).__name__}")
    for index, item in enumerate(listed):
        if not isinstance(item, Exercise):
            raise CourseError(f"{source}: EXERCISES[{index}] must be a "
                              f"labkit.grading.Exercise; got {item!r:.80}")
        for number, case in enumerate(item.cases):
            if case.hidden:
                raise CourseError(f"{source}: {item.id}, cases[{number}] has hidden=True; "
                                  "hidden cases go in the notebook's hidden-tests cell (the "
                                  "exercises module is handed to students)")
    return list(listed)


#: The entry points' exercises, found once for each sys.path: scanning the installed
#: distributions is slow next to a case, and labkit.check looks exercises up per case.
_ENTRY_POINTS: dict[tuple[str, ...], list[tuple[str, Any]]] = {}


def _entry_points() -> list[tuple[str, Any]]:
    key = tuple(sys.path)
    if key in _ENTRY_POINTS:
        return _ENTRY_POINTS[key]
    from importlib.metadata import entry_points

    found = []
    for point in entry_points(group=ENTRY_POINT_GROUP):
        try:
            found.append((f"entry point {point.name} ({point.value})", point.load()))
        except Exception as exc:
            raise CourseError(f"entry point {point.name} ({point.value}) of group "
                              f"{ENTRY_POINT_GROUP!r} cannot be loaded: "
                              f"{type(exc).__name__}: {exc}") from exc
    _ENTRY_POINTS[key] = found
    return found


def _course_exercises(course: Path) -> tuple[list[Exercise], list[str], str]:
    module = _import_course(course)
    where = str(_holds_exercises(course))
    leave_out = getattr(module, "LEAVE_OUT", [])
    if not isinstance(leave_out, (list, tuple)) or not all(isinstance(i, str)
                                                           for i in leave_out):
        raise CourseError(f"{where}: LEAVE_OUT must be a list of exercise ids; got "
                          f"{leave_out!r:.80}")
    return _declared(where, module), list(leave_out), where


def declared_in(exercise_id: str, course: Any = AUTO) -> str:
    """Say where the exercise `exercise_id` is declared, for messages to an instructor.

    It is the course's file, an entry point, or labkit's own module: what to edit.
    """
    course = find_course() if course is AUTO else course
    if course:
        declared, _, where = _course_exercises(Path(course))
        if any(ex.id == exercise_id for ex in declared):
            return where
    for source, value in _entry_points():
        if any(ex.id == exercise_id for ex in _declared(source, value)):
            return source
    return f"labkit/grading/exercises/{exercise_id.partition('.')[0]}.py"


def all_exercises(course: Any = AUTO) -> dict[str, Exercise]:
    """Every exercise, by id: labkit's, installed packages', then the course's.

    Parameters
    ----------
    course : path, None, optional
        The course folder; None for none; default: found (:func:`find_course`).

    Raises
    ------
    CourseError
        Naming the file and the entry: a module that does not load, an ``EXERCISES``
        that is not a list of Exercise, a hidden case declared there, a ``LEAVE_OUT``
        id that is no exercise.
    """
    course = find_course() if course is AUTO else course
    found = shipped()
    for source, value in _entry_points():
        found.update((ex.id, ex) for ex in _declared(source, value))
    if course:
        declared, leave_out, where = _course_exercises(Path(course))
        for exercise_id in leave_out:
            if exercise_id not in found:
                raise CourseError(f"{where}: LEAVE_OUT names {exercise_id!r}, which is not "
                                  "an exercise")
            del found[exercise_id]
        found.update((ex.id, ex) for ex in declared)
    return found


def get_exercise(exercise_id: str, course: Any = AUTO) -> Exercise:
    """Return the exercise with this id (see :func:`all_exercises` for `course`).

    Examples
    --------
    >>> get_exercise("basics.lambert", course=None).points
    2.0
    >>> get_exercise("basics.nope", course=None)
    Traceback (most recent call last):
    ...
    KeyError: "no exercise 'basics.nope'; known in module 'basics': 'basics.lambert'"
    """
    if not isinstance(exercise_id, str):
        raise TypeError(f"exercise_id must be a str like 'envmap.reflect'; got "
                        f"{exercise_id!r}")
    course = find_course() if course is AUTO else course
    module = exercise_id.partition(".")[0]
    if course is None and not _entry_points():
        found = _load(module)  # labkit's own: only this lecture's module is imported
    else:
        found = all_exercises(course)
    if exercise_id not in found:
        same = sorted(k for k in found if k.partition(".")[0] == module)
        known = ", ".join(repr(k) for k in same) or "none"
        raise KeyError(f"no exercise {exercise_id!r}; known in module {module!r}: {known}")
    return found[exercise_id]
