"""Reading master and student notebooks: markers, cell roles, checksums, hidden cases.

Shared by ``labkit assign`` (which turns masters into student copies and the autograder
bundle) and ``labkit grade`` (which finds each exercise's cell in a submission). A
notebook here is the plain JSON dictionary of an ``.ipynb`` file, so a student's file is
never handed to anything that might execute it.

Cell roles follow nbgrader's metadata (``cell.metadata.nbgrader``):

=========== ============================================================================
role        what marks it
=========== ============================================================================
solution    ``solution: true`` — the student writes the body between the markers
hidden      ``grade: true, locked: true`` and a grade_id ending in ``-hidden``
check       ``locked: true`` and a grade_id ending in ``-check`` (``labkit.check(...)``;
            nbgrader reads it as a read-only cell, not a grade cell), or any other
            ``grade: true`` cell
locked      ``locked: true`` otherwise (setup cells, given code)
code        any other code cell
markdown    markdown and raw cells
=========== ============================================================================

A grade_id uses nbgrader's alphabet (letters, digits, ``_`` and ``-``), so nbgrader
accepts the masters as they are: exercise ``envmap.reflect`` has the solution cell
``envmap-reflect``, the check cell ``envmap-reflect-check`` and the hidden tests
``envmap-reflect-hidden`` (:func:`exercise_grade_id`, :func:`split_grade_id`); code and
``labkit.check`` keep the readable ``envmap.reflect``.
"""

from __future__ import annotations

import hashlib
import json
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from labkit.grading.exercise import Case

__all__ = [
    "BEGIN_HIDDEN",
    "BEGIN_SOLUTION",
    "END_HIDDEN",
    "END_SOLUTION",
    "GRADE_ID_PATTERN",
    "NotebookFormatError",
    "cell_checksum",
    "cell_role",
    "cell_source",
    "collect_hidden_cases",
    "defines_function",
    "exercise_grade_id",
    "grade_id",
    "has_marker",
    "marker_regions",
    "nbgrader_meta",
    "read_notebook_json",
    "split_grade_id",
    "stub_solution",
]

BEGIN_SOLUTION = "### BEGIN SOLUTION"
END_SOLUTION = "### END SOLUTION"
BEGIN_HIDDEN = "### BEGIN HIDDEN TESTS"
END_HIDDEN = "### END HIDDEN TESTS"

#: What nbgrader's schema accepts as a grade_id.
GRADE_ID_PATTERN = re.compile(r"[a-zA-Z0-9_-]*")

#: The largest notebook file the grader reads (students' notebooks may carry outputs).
MAX_NOTEBOOK_BYTES = 100 * 1024 * 1024


class NotebookFormatError(ValueError):
    """A file that is not a readable Jupyter notebook; the message says why."""


def _json_problem(text: str, exc: json.JSONDecodeError) -> str:
    """Say what is wrong with a notebook's JSON, whole, and what to do about it.

    A file that stops before its last ``}`` was cut off (an upload or a copy that did
    not finish).
    """
    where = f"line {exc.lineno}, column {exc.colno}"
    what = exc.msg[:-len(" starting at")] if exc.msg.endswith(" starting at") else exc.msg
    end = text.count("\n", 0, len(text.rstrip())) + 1
    if not text.rstrip().endswith("}"):
        return (f"invalid JSON: the file is cut off at line {end} (its JSON stops midway: "
                f"{what.lower()} at {where}); the upload or copy did not finish: ask the "
                "student for a new upload")
    return (f"invalid JSON at {where}: {what} (the file was edited outside Jupyter or is "
            "damaged; ask the student to open it in Jupyter, save it and upload it again)")


def read_notebook_json(path: str | Path, *, max_bytes: int = MAX_NOTEBOOK_BYTES
                       ) -> dict[str, Any]:
    """Read an ``.ipynb`` file as JSON and check just enough of its structure.

    This never executes anything and is cheaper than full nbformat validation: the
    notebook must be a JSON object with ``nbformat`` 4 and a list of cells, each a
    dictionary with a ``cell_type`` and a string (or list of strings) ``source``.

    Raises
    ------
    NotebookFormatError
        Naming what is wrong (empty file, invalid JSON at line L, not nbformat 4, ...).

    Examples
    --------
    >>> import tempfile, os
    >>> path = os.path.join(tempfile.mkdtemp(), "empty.ipynb")
    >>> _ = open(path, "w").close()
    >>> read_notebook_json(path)
    Traceback (most recent call last):
    ...
    labkit.grading.notebook.NotebookFormatError: the file is empty
    """
    path = Path(path)
    size = path.stat().st_size
    if size == 0:
        raise NotebookFormatError("the file is empty")
    if size > max_bytes:
        raise NotebookFormatError(f"the file is {size / 2**20:.0f} MB; notebooks over "
                                  f"{max_bytes / 2**20:.0f} MB are not graded")
    raw = path.read_bytes()
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise NotebookFormatError(f"the file is not UTF-8 text (byte {exc.start})") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise NotebookFormatError(_json_problem(text, exc)) from None
    except RecursionError:
        raise NotebookFormatError("invalid notebook: JSON nested too deeply") from None
    if not isinstance(data, dict):
        raise NotebookFormatError(f"a notebook is a JSON object; got a JSON "
                                  f"{type(data).__name__}")
    if data.get("nbformat") != 4:
        raise NotebookFormatError(f"nbformat must be 4; got {data.get('nbformat')!r}")
    cells = data.get("cells")
    if not isinstance(cells, list):
        raise NotebookFormatError("a notebook must have a list of cells")
    for index, cell in enumerate(cells):
        if not isinstance(cell, dict) or not isinstance(cell.get("cell_type"), str):
            raise NotebookFormatError(f"cell {index} is not a cell (no cell_type)")
        source = cell.get("source", "")
        if not (isinstance(source, str) or (isinstance(source, list)
                                             and all(isinstance(s, str) for s in source))):
            raise NotebookFormatError(f"cell {index}: source must be text")
        if not isinstance(cell.get("metadata", {}), dict):
            raise NotebookFormatError(f"cell {index}: metadata must be an object")
    if not isinstance(data.get("metadata", {}), dict):
        raise NotebookFormatError("the notebook's metadata must be an object")
    return data


def cell_source(cell: Mapping[str, Any]) -> str:
    r"""Return a cell's source as one string (nbformat allows a list of lines).

    Examples
    --------
    >>> cell_source({"source": ["a = 1\n", "b = 2"]})
    'a = 1\nb = 2'
    """
    source = cell.get("source", "")
    return source if isinstance(source, str) else "".join(source)


def nbgrader_meta(cell: Mapping[str, Any]) -> dict[str, Any]:
    """Return the cell's ``metadata.nbgrader`` dictionary (empty when absent or malformed)."""
    metadata = cell.get("metadata")
    meta = metadata.get("nbgrader") if isinstance(metadata, Mapping) else None
    return dict(meta) if isinstance(meta, Mapping) else {}


def grade_id(cell: Mapping[str, Any]) -> str | None:
    """Return the cell's nbgrader ``grade_id``, or None."""
    value = nbgrader_meta(cell).get("grade_id")
    return value if isinstance(value, str) and value else None


def exercise_grade_id(exercise_id: str, part: str = "") -> str:
    """Return the grade_id of an exercise's cell.

    `part` is ``""`` (the solution), ``"check"`` or ``"hidden"``.

    Examples
    --------
    >>> exercise_grade_id("envmap.cube_face_uv", "hidden")
    'envmap-cube_face_uv-hidden'
    """
    name = exercise_id.replace(".", "-", 1)
    return f"{name}-{part}" if part else name


def split_grade_id(name: str) -> tuple[str | None, str]:
    """Split a grade_id shaped like an exercise cell's into ``(exercise id, part)``.

    See :func:`exercise_grade_id`; other grade_ids give ``(None, "")``. Whether that
    exercise exists is the caller's to check.

    Examples
    --------
    >>> split_grade_id("envmap-reflect-check")
    ('envmap.reflect', 'check')
    >>> split_grade_id("envmap-reflect")
    ('envmap.reflect', '')
    >>> split_grade_id("01_environment_maps-setup")
    (None, '')
    """
    pieces = name.split("-")
    if len(pieces) not in (2, 3) or not all(p.isidentifier() for p in pieces[:2]):
        return None, ""
    part = pieces[2] if len(pieces) == 3 else ""
    if part not in ("", "check", "hidden"):
        return None, ""
    return f"{pieces[0]}.{pieces[1]}", part


def cell_role(cell: Mapping[str, Any]) -> str:
    """One of ``solution, hidden, check, locked, code, markdown`` (see the module doc).

    Examples
    --------
    >>> cell_role({"cell_type": "code", "metadata": {"nbgrader": {"solution": True}}})
    'solution'
    >>> cell_role({"cell_type": "code", "metadata": {"nbgrader": {
    ...     "grade": True, "locked": True, "grade_id": "basics-lambert-hidden"}}})
    'hidden'
    >>> cell_role({"cell_type": "markdown", "metadata": {}})
    'markdown'
    """
    if cell.get("cell_type") != "code":
        return "markdown"
    meta = nbgrader_meta(cell)
    if meta.get("solution") is True:
        return "solution"
    name = grade_id(cell) or ""
    if meta.get("grade") is True:
        return "hidden" if name.endswith("-hidden") else "check"
    if meta.get("locked") is True:
        return "check" if name.endswith("-check") else "locked"
    return "code"


def cell_checksum(source: str) -> str:
    r"""Hash a cell's source (sha256), ignoring line endings and trailing whitespace.

    Jupyter may add or drop a final newline or trailing spaces when it saves; those are
    not edits.

    Examples
    --------
    >>> cell_checksum("x = 1  \r\n") == cell_checksum("x = 1")
    True
    >>> cell_checksum("x = 1") == cell_checksum("x = 2")
    False
    """
    lines = [line.rstrip() for line in source.replace("\r\n", "\n").split("\n")]
    while lines and not lines[-1]:
        lines.pop()
    return hashlib.sha256("\n".join(lines).encode("utf-8")).hexdigest()


def _is_marker(line: str, marker: str) -> bool:
    return line.strip() == marker


def marker_regions(source: str, begin: str, end: str) -> list[tuple[int, int]]:
    r"""Find the (begin line, end line) pairs of `begin` ... `end` regions, 0-based.

    Raises
    ------
    ValueError
        For an unbalanced region: an end without a begin, a begin inside a region, or
        a region never closed; the message names the line.

    Examples
    --------
    >>> marker_regions("def f():\n    ### BEGIN SOLUTION\n    return 1\n"
    ...                "    ### END SOLUTION", BEGIN_SOLUTION, END_SOLUTION)
    [(1, 3)]
    >>> marker_regions("### END SOLUTION", BEGIN_SOLUTION, END_SOLUTION)
    Traceback (most recent call last):
    ...
    ValueError: line 1: '### END SOLUTION' without a '### BEGIN SOLUTION' before it
    """
    regions: list[tuple[int, int]] = []
    opened: int | None = None
    for number, line in enumerate(source.split("\n")):
        if _is_marker(line, begin):
            if opened is not None:
                raise ValueError(f"line {number + 1}: {begin!r} inside the region opened on "
                                 f"line {opened + 1} (missing {end!r})")
            opened = number
        elif _is_marker(line, end):
            if opened is None:
                raise ValueError(f"line {number + 1}: {end!r} without a {begin!r} before it")
            regions.append((opened, number))
            opened = None
    if opened is not None:
        raise ValueError(f"line {opened + 1}: {begin!r} is never closed by {end!r}")
    return regions


def has_marker(source: str, *markers: str) -> str | None:
    """Return the first of `markers` that appears as a line of `source`, or None."""
    for line in source.split("\n"):
        for marker in markers:
            if _is_marker(line, marker):
                return marker
    return None


def stub_solution(source: str, function: str, *, glsl_stub: str | None = None) -> str:
    r"""Replace every solution region (markers included) with a stub that raises.

    The stub is indented like the ``### BEGIN SOLUTION`` line it replaces. For a shader
    exercise (the region lies inside a GLSL string) `glsl_stub` is the stub instead: GLSL
    that compiles and draws "not yet", under a ``// YOUR CODE HERE`` line.

    Examples
    --------
    >>> print(stub_solution("def f(x):\n    '''Twice x.'''\n    ### BEGIN SOLUTION\n"
    ...                     "    return 2 * x\n    ### END SOLUTION", "f"))
    def f(x):
        '''Twice x.'''
        # YOUR CODE HERE
        raise NotImplementedError("write f here")
    """
    lines = source.split("\n")
    out: list[str] = []
    regions = marker_regions(source, BEGIN_SOLUTION, END_SOLUTION)
    position = 0
    for start, stop in regions:
        out.extend(lines[position:start])
        marker_line = lines[start]
        indent = marker_line[: len(marker_line) - len(marker_line.lstrip())]
        if glsl_stub is not None:
            out.append(f"{indent}// YOUR CODE HERE")
            out.extend(f"{indent}{line}" for line in glsl_stub.strip().split("\n"))
        else:
            out.append(f"{indent}# YOUR CODE HERE")
            out.append(f'{indent}raise NotImplementedError("write {function} here")')
        position = stop + 1
    out.extend(lines[position:])
    return "\n".join(out)


def defines_function(source: str, function: str) -> bool:
    r"""Tell whether `source` defines `function` at its top level, read as text.

    That is a ``def function(``, or ``function = ...`` (a shader exercise's GLSL
    string); the source is never executed.

    Examples
    --------
    >>> defines_function("import numpy\ndef reflect(I, N):\n    pass", "reflect")
    True
    >>> defines_function("def reflect2(I, N): pass", "reflect")
    False
    >>> defines_function("mandelbrot_glsl = '''\nvec4 mandelbrot(vec2 p)'''", "mandelbrot_glsl")
    True
    """
    name = re.escape(function)
    pattern = rf"^(?:(?:async\s+)?def\s+{name}\s*\(|{name}\s*=[^=])"
    return re.search(pattern, source, flags=re.MULTILINE) is not None


#: :class:`Case` under a second name for the collector's annotations: inside the
#: collector, ``Case`` is the class attribute the cell's ``labkit.Case(...)`` reads.
_CaseClass = Case


class _CaseCollector:
    """Stands in for ``labkit`` while a hidden-tests cell is evaluated: records cases."""

    Case = Case

    def __init__(self) -> None:
        self.calls: list[tuple[str, tuple[_CaseClass, ...]]] = []

    def check(self, exercise_id: str, func: Any = None, *,
              cases: Sequence[_CaseClass] | None = None, hidden: bool = False,
              timeout: float | None = None) -> None:
        self.calls.append((exercise_id, tuple(cases or ())))


class _FunctionStandIn:
    """The student's function while hidden cases are collected; never called."""

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        raise RuntimeError("a hidden-tests cell must only call labkit.check")


def collect_hidden_cases(source: str, exercise_id: str, function: str) -> tuple[Case, ...]:
    r"""Evaluate a hidden-tests cell (trusted, the instructor's) and return its cases.

    The cell runs with ``np`` and a stand-in ``labkit`` whose ``check`` records the
    cases instead of running them. Every case comes back with ``hidden=True``.

    Raises
    ------
    ValueError
        When the cell fails, checks another exercise or gives no cases.

    Examples
    --------
    >>> cases = collect_hidden_cases(
    ...     'labkit.check("basics.lambert", lambert, hidden=True, cases=[\n'
    ...     '    labkit.Case(([1.0, 0, 0], [0, 1.0, 0])),\n])', "basics.lambert", "lambert")
    >>> len(cases), cases[0].hidden
    (1, True)
    """
    collector = _CaseCollector()
    namespace: dict[str, Any] = {"np": np, "numpy": np, "labkit": collector,
                                 function: _FunctionStandIn(), "__name__": "__hidden__"}
    try:
        exec(compile(source, f"<hidden tests of {exercise_id}>", "exec"), namespace)
    except Exception as exc:
        raise ValueError(f"the hidden-tests cell failed: {type(exc).__name__}: {exc}") from exc
    cases: list[Case] = []
    for called_id, called_cases in collector.calls:
        if called_id != exercise_id:
            raise ValueError(f"the hidden-tests cell of {exercise_id!r} checks {called_id!r}")
        for case in called_cases:
            if not isinstance(case, Case):
                raise ValueError(f"hidden cases must be labkit.Case; got "
                                 f"{type(case).__name__}")
            cases.append(Case(case.args, case.kwargs, case.name, case.hint, case.raises, True))
    if not cases:
        raise ValueError(f"the hidden-tests cell of {exercise_id!r} gives no cases (it must "
                         "call labkit.check(..., hidden=True, cases=[...]))")
    return tuple(cases)
