"""``labkit assign``: student copies and the autograder bundle from master notebooks.

``labkit assign notebooks/ OUT/`` reads every master ``*.ipynb`` and writes

* ``OUT/student/<name>.ipynb`` — each solution region (``### BEGIN SOLUTION`` ...
  ``### END SOLUTION``) replaced by a stub that raises ``NotImplementedError``, the
  hidden-tests cells removed, outputs cleared, nbgrader metadata kept, and Jupyter's
  ``editable: false`` / ``deletable: false`` set on locked cells (``deletable: false`` on
  solution cells) so JupyterLab guards them;
* ``OUT/autograder/manifest.json`` — per notebook its exercises (id, function, points,
  the grade_id and cell id of the solution cell, the hidden-tests cell's source, and the
  grading limits a solution cell asks for in ``metadata.labkit``: ``timeout`` seconds,
  ``memory_mb``) and the sha256 of every locked cell of the student copy, which
  ``labkit grade`` reads;
* with ``--gradescope``, ``OUT/gradescope/autograder.zip`` for Gradescope
  (:mod:`labkit.grading.gradescope.package`).

A malformed master raises :class:`labkit.AssignError` naming the notebook and the cell.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import shutil
import sys
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from labkit._errors import AssignError
from labkit.grading.exercise import Exercise
from labkit.grading.notebook import (
    BEGIN_HIDDEN,
    BEGIN_SOLUTION,
    END_HIDDEN,
    END_SOLUTION,
    GRADE_ID_PATTERN,
    NotebookFormatError,
    cell_checksum,
    cell_role,
    cell_source,
    collect_hidden_cases,
    defines_function,
    exercise_grade_id,
    grade_id,
    has_marker,
    marker_regions,
    nbgrader_meta,
    read_notebook_json,
    split_grade_id,
    stub_solution,
)

__all__ = ["MANIFEST_FORMAT", "assign", "assign_notebook", "main"]

#: The ``format`` field of ``manifest.json``; ``labkit grade`` refuses other formats.
MANIFEST_FORMAT = "labkit-autograder/1"

#: Fewer hidden cases than this earns a warning (the course asks for at least 3).
_MIN_HIDDEN_CASES = 3


def _where(notebook: str, index: int, cell: Mapping[str, Any]) -> str:
    cell_id = cell.get("id")
    name = grade_id(cell)
    label = f"cell {index}"
    if cell_id:
        label += f" (id {cell_id}"
        label += f", grade_id {name!r})" if name else ")"
    elif name:
        label += f" (grade_id {name!r})"
    return f"{notebook}: {label}"


def _check_markers(notebook: str, index: int, cell: Mapping[str, Any], role: str) -> None:
    source = cell_source(cell)
    where = _where(notebook, index, cell)
    if role != "solution":
        marker = has_marker(source, BEGIN_SOLUTION, END_SOLUTION)
        if marker:
            raise AssignError(f"{where}: {marker!r} outside a solution cell (its nbgrader "
                              "metadata must say solution: true)")
    if role != "hidden":
        marker = has_marker(source, BEGIN_HIDDEN, END_HIDDEN)
        if marker:
            raise AssignError(f"{where}: {marker!r} outside a hidden-tests cell (grade: true, "
                              "locked: true, grade_id '<module>-<function>-hidden')")


def _solution_cell(notebook: str, index: int, cell: dict[str, Any],
                   known: Mapping[str, Exercise]) -> tuple[Exercise, str]:
    """Validate a solution cell; return its exercise and the stubbed source."""
    where = _where(notebook, index, cell)
    name = grade_id(cell)
    if name is None:
        raise AssignError(f"{where}: a solution cell needs an nbgrader grade_id naming its "
                          "exercise (e.g. 'envmap-reflect' for envmap.reflect)")
    exercise_id, part = split_grade_id(name)
    if exercise_id is None or part:
        raise AssignError(f"{where}: a solution cell's grade_id is its exercise's id with "
                          f"'-' for '.' (e.g. 'envmap-reflect'); got {name!r}")
    if exercise_id not in known:
        module = exercise_id.partition(".")[0]
        same = sorted(k for k in known if k.partition(".")[0] == module)
        hint = f"; known in module {module!r}: {', '.join(same)}" if same else ""
        raise AssignError(f"{where}: grade_id {name!r} names {exercise_id!r}, which is not a "
                          f"known exercise (declare it in the course's exercises.py, the "
                          f"folder above the notebooks' folder){hint}")
    exercise = known[exercise_id]
    source = cell_source(cell)
    try:
        regions = marker_regions(source, BEGIN_SOLUTION, END_SOLUTION)
    except ValueError as exc:
        raise AssignError(f"{where}: unbalanced solution markers: {exc}") from None
    if not regions:
        raise AssignError(f"{where}: a solution cell must mark its solution with "
                          f"{BEGIN_SOLUTION!r} ... {END_SOLUTION!r}")
    if not defines_function(source, exercise.function):
        wanted = (f"'{exercise.function} = \"\"\"...\"\"\"' (its GLSL)" if exercise.glsl
                  else f"'def {exercise.function}(...)'")
        raise AssignError(f"{where}: the solution cell of {name!r} must define {wanted}")
    glsl_stub = exercise.glsl.stub if exercise.glsl is not None else None
    return exercise, stub_solution(source, exercise.function, glsl_stub=glsl_stub)


def _limits(notebook: str, index: int, cell: Mapping[str, Any]) -> dict[str, float]:
    """A solution cell's own grading limits: ``metadata.labkit.timeout`` (seconds) and
    ``metadata.labkit.memory_mb``, for an exercise that needs more than the default."""
    metadata = cell.get("metadata", {}).get("labkit", {})
    if not isinstance(metadata, Mapping):
        raise AssignError(f"{_where(notebook, index, cell)}: metadata.labkit must be an "
                          f"object; got {metadata!r}")
    limits = {}
    for key in ("timeout", "memory_mb"):
        if key in metadata:
            value = metadata[key]
            if isinstance(value, bool) or not isinstance(value, (int, float)) or value <= 0:
                raise AssignError(f"{_where(notebook, index, cell)}: metadata.labkit.{key} "
                                  f"must be a positive number; got {value!r}")
            limits[key] = float(value)
    return limits


def _hidden_cell(notebook: str, index: int, cell: Mapping[str, Any],
                 exercises: Mapping[str, dict[str, Any]], known: Mapping[str, Exercise]
                 ) -> tuple[str, int]:
    """Validate a hidden-tests cell; return its exercise id and its number of cases."""
    where = _where(notebook, index, cell)
    exercise_id, _ = split_grade_id(grade_id(cell) or "")
    if exercise_id not in exercises:
        raise AssignError(f"{where}: hidden tests for {exercise_id!r}, but no solution cell "
                          f"of that exercise comes before it in this notebook")
    if exercises[exercise_id]["hidden"] is not None:
        raise AssignError(f"{where}: a second hidden-tests cell for {exercise_id!r}")
    source = cell_source(cell)
    try:
        regions = marker_regions(source, BEGIN_HIDDEN, END_HIDDEN)
    except ValueError as exc:
        raise AssignError(f"{where}: unbalanced hidden-tests markers: {exc}") from None
    if not regions:
        raise AssignError(f"{where}: a hidden-tests cell must wrap its tests in "
                          f"{BEGIN_HIDDEN!r} ... {END_HIDDEN!r}")
    exercise = known[exercise_id]
    points = nbgrader_meta(cell).get("points")
    if points is not None and float(points) != float(exercise.points):
        raise AssignError(f"{where}: nbgrader points {points!r} differ from the exercise's "
                          f"points {exercise.points:g} (field nbgrader.points; the exercise "
                          f"is declared in {_declared_in(exercise_id)})")
    try:
        cases = collect_hidden_cases(source, exercise_id, exercise.function)
    except ValueError as exc:
        raise AssignError(f"{where}: {exc}") from None
    return exercise_id, len(cases)


def _declared_in(exercise_id: str) -> str:
    from labkit.grading.registry import declared_in

    try:
        return declared_in(exercise_id, _COURSE[0] if _COURSE else None)
    except Exception:
        return "its declaration"


_COURSE: list[Any] = []  # the course of the assign run in progress (for messages)


def course_of(masters: Sequence[Path]) -> Path | None:
    """The course folder of these master notebooks: the one found from the first one's
    folder (see :func:`labkit.grading.registry.find_course`), or None."""
    from labkit.grading.registry import find_course

    return find_course(masters[0].parent) if masters else None


def assign_notebook(path: str | Path, *, known: Mapping[str, Exercise] | None = None,
                    warn: Any = None) -> tuple[Any, dict[str, Any]]:
    """Turn one master notebook into its student copy and its manifest entry.

    Parameters
    ----------
    path : path
        The master ``.ipynb``.
    known : mapping of str to Exercise, optional
        The exercises a solution cell may name; default: every registered exercise.
    warn : callable, optional
        Called with a message for problems that are not errors (too few hidden cases).

    Returns
    -------
    student : nbformat.NotebookNode
    entry : dict
        ``{"name", "file", "exercises": [...], "locked_cells": [...], "total_points"}``.

    Raises
    ------
    labkit.AssignError
        Naming the notebook and the cell: unbalanced markers, duplicate ids, a marker
        outside a solution or hidden-tests cell, an unknown exercise.
    """
    import nbformat

    from labkit.grading.registry import all_exercises

    path = Path(path)
    notebook = path.name
    known = all_exercises(course_of([path])) if known is None else known
    try:
        # Read the JSON as it is: nbformat.read would silently renumber duplicate ids.
        nb = nbformat.from_dict(read_notebook_json(path))
    except (OSError, NotebookFormatError) as exc:
        raise AssignError(f"{notebook}: not a readable notebook: {exc}") from None
    seen_grade_ids: dict[str, int] = {}
    seen_cell_ids: dict[str, int] = {}
    exercises: dict[str, dict[str, Any]] = {}
    locked: list[dict[str, Any]] = []
    kept = []
    for index, cell in enumerate(nb.cells):
        where = _where(notebook, index, cell)
        role = cell_role(cell)
        name = grade_id(cell)
        if name is not None:
            if not GRADE_ID_PATTERN.fullmatch(name):
                raise AssignError(f"{where}: grade_id {name!r} is not valid for nbgrader, "
                                  "which allows only letters, digits, '_' and '-' (exercise "
                                  f"cells are named like {exercise_grade_id('envmap.reflect')!r})")
            if name in seen_grade_ids:
                raise AssignError(f"{where}: duplicate grade_id {name!r} (also cell "
                                  f"{seen_grade_ids[name]})")
            seen_grade_ids[name] = index
        cell_id = cell.get("id")
        if cell_id:
            if cell_id in seen_cell_ids:
                raise AssignError(f"{where}: duplicate cell id {cell_id!r} (also cell "
                                  f"{seen_cell_ids[cell_id]})")
            seen_cell_ids[cell_id] = index
        _check_markers(notebook, index, cell, role)
        if role == "hidden":
            exercise_id, count = _hidden_cell(notebook, index, cell, exercises, known)
            exercises[exercise_id]["hidden"] = {
                "grade_id": name, "cell_id": cell_id, "source": cell_source(cell),
                "cases": count}
            if count < _MIN_HIDDEN_CASES and warn is not None:
                warn(f"{where}: only {count} hidden case(s); the course asks for at least "
                     f"{_MIN_HIDDEN_CASES}")
            continue  # hidden tests never reach the student copy
        student_cell = nbformat.from_dict(json.loads(json.dumps(cell)))
        if student_cell.cell_type == "code":
            student_cell.outputs = []
            student_cell.execution_count = None
        if role == "solution":
            exercise, stubbed = _solution_cell(notebook, index, cell, known)
            if exercise.id in exercises:
                raise AssignError(f"{where}: a second solution cell for {exercise.id!r}")
            student_cell.source = stubbed
            exercises[exercise.id] = {
                "id": exercise.id, "function": exercise.function,
                "points": float(exercise.points), "solution_cell": name,
                "cell_id": cell_id, "hidden": None}
            limits = _limits(notebook, index, cell)
            if limits:
                exercises[exercise.id]["limits"] = limits
            student_cell.metadata["deletable"] = False  # JupyterLab then refuses to delete it
        elif role in ("check", "locked"):
            owner = split_grade_id(name or "")[0]
            locked.append({"grade_id": name, "cell_id": cell_id, "role": role,
                           "sha256": cell_checksum(cell_source(cell)),
                           "exercise": owner if owner in exercises else None})
            student_cell.metadata["deletable"] = False
            student_cell.metadata["editable"] = False
        kept.append(student_cell)
    for exercise_id, entry in exercises.items():
        if entry["hidden"] is None and warn is not None:
            warn(f"{notebook}: exercise {exercise_id!r} has no hidden-tests cell; only its "
                 "public cases will be graded")
    nb.cells = kept
    entry = {"name": path.stem, "file": notebook, "exercises": list(exercises.values()),
             "locked_cells": locked,
             "total_points": float(sum(e["points"] for e in exercises.values()))}
    return nb, entry


def _masters(sources: Sequence[str | Path]) -> list[Path]:
    found: list[Path] = []
    for source in map(Path, sources):
        if source.is_dir():
            found.extend(sorted(p for p in source.glob("*.ipynb") if p.is_file()))
        elif source.is_file() and source.suffix == ".ipynb":
            found.append(source)
        else:
            raise FileNotFoundError(f"{source} is not a folder or an .ipynb file")
    names = [p.name for p in found]
    for name in names:
        if names.count(name) > 1:
            raise AssignError(f"two master notebooks are both named {name!r}")
    return found


def _replace_dir(staged: Path, target: Path) -> None:
    if target.exists():
        old = target.with_name(f".{target.name}.old")
        if old.exists():
            shutil.rmtree(old)
        target.rename(old)
        staged.rename(target)
        shutil.rmtree(old)
    else:
        staged.rename(target)


def assign(sources: str | Path | Sequence[str | Path], out: str | Path, *,
           known: Mapping[str, Exercise] | None = None, warn: Any = None,
           course: Any = "auto") -> dict[str, Any]:
    """Write ``out/student/`` and ``out/autograder/manifest.json`` from master notebooks.

    Everything is checked before anything is written; the two folders are then
    replaced whole, so a failed run leaves an earlier bundle as it was.

    Parameters
    ----------
    sources : path or sequence of paths
        Folders of masters (their ``*.ipynb``) and/or master notebooks.
    out : path
        Where ``student/`` and ``autograder/`` go (created when missing).
    course : path or None, optional
        The course folder whose ``exercises.py`` (or ``exercises/``) declares exercises
        of its own; default: found from the first master's folder (:func:`course_of`).
        Its files go into ``autograder/course/`` (which ``labkit grade`` and the
        Gradescope zip load them from) and ``student/`` (for ``labkit.check``).

    Returns
    -------
    dict
        The manifest.
    """
    import nbformat

    from labkit.grading.registry import CourseError, all_exercises, course_files

    sources = [sources] if isinstance(sources, (str, Path)) else list(sources)
    masters = _masters(sources)
    course = course_of(masters) if course == "auto" else course
    try:
        known = all_exercises(course) if known is None else known
        carried = course_files(course) if course else {}
    except CourseError as exc:
        raise AssignError(str(exc)) from None
    _COURSE[:] = [course]
    try:
        results = [assign_notebook(path, known=known, warn=warn) for path in masters]
    finally:
        _COURSE.clear()
    manifest = {"format": MANIFEST_FORMAT, "notebooks": [entry for _, entry in results]}
    if carried:
        manifest["course"] = {name: hashlib.sha256(data).hexdigest()
                              for name, data in carried.items()}
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=".assign-", dir=out))
    try:
        student = staging / "student"
        autograder = staging / "autograder"
        student.mkdir()
        autograder.mkdir()
        for (nb, entry) in results:
            with open(student / entry["file"], "w", encoding="utf-8", newline="\n") as f:
                nbformat.write(nb, f)
        for name, data in carried.items():  # the course's exercises, for both
            for folder in (autograder / "course", student):
                (folder / name).parent.mkdir(parents=True, exist_ok=True)
                (folder / name).write_bytes(data)
        text = json.dumps(manifest, indent=1, sort_keys=True, ensure_ascii=False) + "\n"
        (autograder / "manifest.json").write_text(text, encoding="utf-8")
        _replace_dir(student, out / "student")
        _replace_dir(autograder, out / "autograder")
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return manifest


def main(argv: Sequence[str] | None = None) -> int:
    """``labkit assign SOURCE... OUT``: one bundle per master (:mod:`labkit.grading.bundles`);
    returns the exit status."""
    parser = argparse.ArgumentParser(
        prog="labkit assign",
        description="Write, per master notebook (one assignment each), the student copy "
                    "(OUT/<name>/student) and the autograder bundle (OUT/<name>/autograder).",
        epilog="OUT/<name>/autograder holds the hidden tests: keep it private. Inside a git "
               "work tree OUT must be ignored (.gitignore), or nothing is written. Exit "
               "status 0 when written, 1 for a malformed master or an OUT git would "
               "commit, 2 for a missing source.")
    parser.add_argument("sources", nargs="+", metavar="SOURCE",
                        help="a folder of master notebooks, or master .ipynb files")
    parser.add_argument("out", metavar="OUT", help="output folder")
    parser.add_argument("--gradescope", action="store_true",
                        help="also write OUT/<name>/gradescope/autograder.zip for Gradescope, "
                             "one per assignment (needs labkit's source checkout: the zip "
                             "carries a wheel built from it)")
    parser.add_argument("--copied", choices=("flag", "zero"), default="flag",
                        help="with --gradescope: what an answer equal to labkit's reference "
                             "gets there, as 'labkit grade --copied' (default: %(default)s)")
    parser.add_argument("-q", "--quiet", action="store_true", help="print only errors")
    args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))

    def warn(message: str) -> None:
        print(f"labkit assign: warning: {message}", file=sys.stderr)

    from labkit.grading.bundles import assign_each

    try:
        done = assign_each(args.sources, args.out, warn=warn, gradescope=args.gradescope,
                           copied=args.copied)
    except FileNotFoundError as exc:
        print(f"labkit assign: error: {exc}", file=sys.stderr)
        return 2
    except (AssignError, RuntimeError) as exc:
        print(f"labkit assign: error: {exc}", file=sys.stderr)
        return 1
    if not args.quiet:
        for bundle in done:
            notebooks = bundle["manifest"]["notebooks"]
            count = sum(len(n["exercises"]) for n in notebooks)
            points = sum(n["total_points"] for n in notebooks)
            print(f"labkit assign: {bundle['name']}: {count} exercise(s), {points:g} points; "
                  f"hand out {os.fspath(bundle['student'])}, keep "
                  f"{os.fspath(bundle['autograder'])} private")
            if bundle["gradescope"] is not None:
                print(f"labkit assign: {bundle['name']}: Gradescope autograder -> "
                      f"{os.fspath(bundle['gradescope'])}")
    return 0
