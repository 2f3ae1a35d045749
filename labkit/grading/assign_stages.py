"""The stages of ``labkit assign`` on one master notebook, each a small function.

:func:`labkit.grading.assign.assign_notebook` reads the master, makes an
:class:`Assignment` of it and runs :data:`STAGES` in order, as nbgrader runs its
preprocessors, each cell through every stage in the notebook's order
(:func:`run_stages`), so the error said is the first cell's. A stage reads a master cell
and changes its student copy or the manifest entry, and raises
:class:`labkit.AssignError` naming the notebook, the cell and what is wrong:

1. :func:`check_grade_ids` — nbgrader's alphabet, no grade_id twice;
2. :func:`check_cell_ids` — no cell id twice;
3. :func:`check_markers` — solution markers only in solution cells, hidden-tests
   markers only in hidden-tests cells;
4. :func:`drop_hidden_tests` — a hidden-tests cell follows its solution cell, has the
   exercise's points (field ``nbgrader.points``), and stays out of the copy (the
   manifest keeps it);
5. :func:`clear_outputs` — no output or execution count in the copy;
6. :func:`write_stubs` — a solution cell names a known exercise and defines its
   function; its copy gets the stub (Python's ``raise NotImplementedError``, a shader's
   "not yet" line) and cannot be deleted;
7. :func:`lock_cells` — check and locked cells: a sha256 each in the manifest, neither
   editable nor deletable in the copy;

and then :func:`note_missing_hidden` warns of each exercise with no hidden tests.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from labkit._errors import AssignError
from labkit.grading.exercise import Exercise
from labkit.grading.notebook import (
    BEGIN_HIDDEN,
    BEGIN_SOLUTION,
    END_HIDDEN,
    END_SOLUTION,
    GRADE_ID_PATTERN,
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
    split_grade_id,
    stub_solution,
)

__all__ = ["STAGES", "Assignment", "check_cell_ids", "check_grade_ids", "check_markers",
           "clear_outputs", "drop_hidden_tests", "lock_cells", "note_missing_hidden",
           "run_stages", "write_stubs"]


@dataclass
class Assignment:
    """One master notebook on its way to its student copy and manifest entry.

    Parameters
    ----------
    notebook : str
        The master's file name, for messages.
    cells : list
        The master's cells (nbformat nodes), read only.
    known : mapping of str to Exercise
        The exercises a solution cell may name.
    course : path, optional
        The course folder, for messages that say where an exercise is declared.
    """

    notebook: str
    cells: list[Any]
    known: Mapping[str, Exercise]
    course: Any = None
    #: The student copy, cell by cell (None: left out).
    copy: list[Any] = field(default_factory=list)
    #: The manifest's exercises by id (in the order of their solution cells).
    exercises: dict[str, dict[str, Any]] = field(default_factory=dict)
    locked: list[dict[str, Any]] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    #: The cells seen so far by grade_id and by cell id.
    grade_ids: dict[str, int] = field(default_factory=dict)
    cell_ids: dict[str, int] = field(default_factory=dict)

    def __post_init__(self) -> None:
        """Start the student copy as a deep copy of the master's cells (unless given)."""
        if not self.copy:
            import nbformat

            self.copy = [nbformat.from_dict(json.loads(json.dumps(c))) for c in self.cells]

    def where(self, index: int) -> str:
        """Name cell `index` as errors name it: the notebook, the cell's number and id."""
        return _where(self.notebook, index, self.cells[index])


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
    _require_markers(where, source, BEGIN_SOLUTION, END_SOLUTION, "solution",
                     "a solution cell must mark its solution with")
    if not defines_function(source, exercise.function):
        wanted = (f"'{exercise.function} = \"\"\"...\"\"\"' (its GLSL)" if exercise.glsl
                  else f"'def {exercise.function}(...)'")
        raise AssignError(f"{where}: the solution cell of {name!r} must define {wanted}")
    if exercise.glsl is not None:
        _check_signature(where, source, exercise)
    glsl_stub = exercise.glsl.stub if exercise.glsl is not None else None
    return exercise, stub_solution(source, exercise.function, glsl_stub=glsl_stub)


def _check_signature(where: str, source: str, exercise: Exercise) -> None:
    """Check that a shader solution cell's literal is the declared function.

    It must begin with the declaration's signature, which the host scene calls.
    """
    from labkit.grading.shader_exercise import ShaderLiteralError, shader_literal

    try:
        text = shader_literal(source, exercise.function)
    except ShaderLiteralError as exc:
        raise AssignError(f"{where}: {exc}") from None
    head = " ".join(text.split("{", 1)[0].split())
    wanted = " ".join(exercise.glsl.signature.split())
    if head != wanted:
        raise AssignError(f"{where}: the GLSL of {exercise.function} must begin with the "
                          f"declared signature {wanted!r} (field glsl.signature of "
                          f"{exercise.id}); the cell's begins {head[:80]!r}")


def _require_markers(where: str, source: str, begin: str, end: str, kind: str,
                     needs: str) -> None:
    """Check that `source` has balanced `begin` ... `end` regions, one at least."""
    try:
        regions = marker_regions(source, begin, end)
    except ValueError as exc:
        raise AssignError(f"{where}: unbalanced {kind} markers: {exc}") from None
    if not regions:
        raise AssignError(f"{where}: {needs} {begin!r} ... {end!r}")


def _limits(notebook: str, index: int, cell: Mapping[str, Any]) -> dict[str, float]:
    """Read a solution cell's own grading limits.

    They are ``metadata.labkit.timeout`` (seconds) and ``metadata.labkit.memory_mb``,
    for an exercise that needs more than the default.
    """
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
                 exercises: Mapping[str, dict[str, Any]], known: Mapping[str, Exercise],
                 course: Any = None) -> tuple[str, int]:
    """Validate a hidden-tests cell; return its exercise id and its number of cases."""
    where = _where(notebook, index, cell)
    exercise_id, _ = split_grade_id(grade_id(cell) or "")
    if exercise_id is None or exercise_id not in exercises:
        raise AssignError(f"{where}: hidden tests for {exercise_id!r}, but no solution cell "
                          f"of that exercise comes before it in this notebook")
    if exercises[exercise_id]["hidden"] is not None:
        raise AssignError(f"{where}: a second hidden-tests cell for {exercise_id!r}")
    source = cell_source(cell)
    _require_markers(where, source, BEGIN_HIDDEN, END_HIDDEN, "hidden-tests",
                     "a hidden-tests cell must wrap its tests in")
    exercise = known[exercise_id]
    points = nbgrader_meta(cell).get("points")
    if points is not None and float(points) != float(exercise.points):
        raise AssignError(f"{where}: nbgrader points {points!r} differ from the exercise's "
                          f"points {exercise.points:g} (field nbgrader.points; the exercise "
                          f"is declared in {_declared_in(exercise_id, course)})")
    try:
        cases = collect_hidden_cases(source, exercise_id, exercise.function)
    except ValueError as exc:
        raise AssignError(f"{where}: {exc}") from None
    return exercise_id, len(cases)


def _declared_in(exercise_id: str, course: Any) -> str:
    from labkit.grading.registry import declared_in

    try:
        return declared_in(exercise_id, course)
    except Exception:
        return "its declaration"


def check_grade_ids(work: Assignment, index: int) -> None:
    """Check that the cell's grade_id is in nbgrader's alphabet and no earlier cell's."""
    name = grade_id(work.cells[index])
    if name is None:
        return
    if not GRADE_ID_PATTERN.fullmatch(name):
        raise AssignError(f"{work.where(index)}: grade_id {name!r} is not valid for "
                          "nbgrader, which allows only letters, digits, '_' and '-' "
                          "(exercise cells are named like "
                          f"{exercise_grade_id('envmap.reflect')!r})")
    if name in work.grade_ids:
        raise AssignError(f"{work.where(index)}: duplicate grade_id {name!r} (also cell "
                          f"{work.grade_ids[name]})")
    work.grade_ids[name] = index


def check_cell_ids(work: Assignment, index: int) -> None:
    """Check that the cell's id is no earlier cell's (nbformat would renumber it)."""
    cell_id = work.cells[index].get("id")
    if not cell_id:
        return
    if cell_id in work.cell_ids:
        raise AssignError(f"{work.where(index)}: duplicate cell id {cell_id!r} (also "
                          f"cell {work.cell_ids[cell_id]})")
    work.cell_ids[cell_id] = index


def check_markers(work: Assignment, index: int) -> None:
    """Solution and hidden-tests markers only in cells of their role."""
    cell = work.cells[index]
    _check_markers(work.notebook, index, cell, cell_role(cell))


def drop_hidden_tests(work: Assignment, index: int) -> None:
    """Move a hidden-tests cell into its exercise's manifest entry, out of the copy.

    The exercise's solution cell comes before it; its points are checked.
    """
    cell = work.cells[index]
    if cell_role(cell) != "hidden":
        return
    exercise_id, count = _hidden_cell(work.notebook, index, cell, work.exercises, work.known,
                                      work.course)
    work.exercises[exercise_id]["hidden"] = {
        "grade_id": grade_id(cell), "cell_id": cell.get("id"),
        "source": cell_source(cell), "cases": count}
    if count < _MIN_HIDDEN_CASES:
        work.warnings.append(f"{work.where(index)}: only {count} hidden case(s); the "
                             f"course asks for at least {_MIN_HIDDEN_CASES}")
    work.copy[index] = None  # hidden tests never reach the student copy


def clear_outputs(work: Assignment, index: int) -> None:
    """No outputs and no execution count in the copy."""
    cell = work.copy[index]
    if cell is not None and cell.cell_type == "code":
        cell.outputs = []
        cell.execution_count = None


def write_stubs(work: Assignment, index: int) -> None:
    """Enter a solution cell's exercise in the manifest; stub it and lock its deletion."""
    cell = work.cells[index]
    if cell_role(cell) != "solution" or work.copy[index] is None:
        return
    exercise, stubbed = _solution_cell(work.notebook, index, cell, work.known)
    if exercise.id in work.exercises:
        raise AssignError(f"{work.where(index)}: a second solution cell for "
                          f"{exercise.id!r}")
    work.copy[index].source = stubbed
    work.exercises[exercise.id] = {
        "id": exercise.id, "function": exercise.function,
        "points": float(exercise.points), "solution_cell": grade_id(cell),
        "cell_id": cell.get("id"), "hidden": None}
    limits = _limits(work.notebook, index, cell)
    if limits:
        work.exercises[exercise.id]["limits"] = limits
    work.copy[index].metadata["deletable"] = False  # JupyterLab then refuses to delete it


def lock_cells(work: Assignment, index: int) -> None:
    """Enter a check or locked cell's sha256 in the manifest; make it read-only."""
    cell = work.cells[index]
    role = cell_role(cell)
    if role not in ("check", "locked") or work.copy[index] is None:
        return
    name = grade_id(cell)
    owner = split_grade_id(name or "")[0]
    work.locked.append({"grade_id": name, "cell_id": cell.get("id"), "role": role,
                        "sha256": cell_checksum(cell_source(cell)),
                        "exercise": owner if owner in work.exercises else None})
    work.copy[index].metadata["deletable"] = False
    work.copy[index].metadata["editable"] = False


def note_missing_hidden(work: Assignment) -> None:
    """Warn of each exercise with no hidden-tests cell (once every cell is done)."""
    for exercise_id, entry in work.exercises.items():
        if entry["hidden"] is None:
            work.warnings.append(f"{work.notebook}: exercise {exercise_id!r} has no "
                                 "hidden-tests cell; only its public cases will be graded")


#: The stages each cell goes through, in order (a cell's first error is the one said).
STAGES: tuple[Callable[[Assignment, int], None], ...] = (
    check_grade_ids, check_cell_ids, check_markers, drop_hidden_tests, clear_outputs,
    write_stubs, lock_cells)


def run_stages(work: Assignment) -> Assignment:
    """Pass every cell through :data:`STAGES`, then :func:`note_missing_hidden`.

    The cells go in the notebook's order.
    """
    for index in range(len(work.cells)):
        for stage in STAGES:
            stage(work, index)
    note_missing_hidden(work)
    return work
