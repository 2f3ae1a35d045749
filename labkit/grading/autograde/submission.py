"""A student's notebook as the grader sees it: which assignment, which cells, what changed.

Nothing here executes the student's code; it reads the JSON, decides which notebook of
the bundle the submission is, finds each exercise's cell (by its nbgrader grade_id, or by
the ``def <function>(`` it contains when the metadata was lost) and compares the locked
cells with the checksums ``labkit assign`` recorded.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from labkit.grading.notebook import (
    MAX_NOTEBOOK_BYTES,
    NotebookFormatError,
    cell_checksum,
    cell_source,
    defines_function,
    grade_id,
    nbgrader_meta,
    read_notebook_json,
)

__all__ = ["MAX_VALUES", "Located", "Submission", "count_values", "load_submission"]

#: The most JSON values (counted by their separators) a notebook may hold: about 25 MB
#: of Python objects at worst. Cells, sources and ordinary outputs (a picture is one
#: string) stay far below; nested lists cost many times their size once parsed, so the
#: values are counted before anything is parsed.
MAX_VALUES = 400_000
_CHUNK = 1 << 20


@dataclass(frozen=True)
class Located:
    """Where an exercise's solution was found: its source, and how it was found."""

    source: str
    how: str  # "metadata" or "content"
    cell_index: int


@dataclass
class Submission:
    """A parsed submission.

    `invalid` says why it cannot be graded (then nothing else is set).
    """

    path: Path
    invalid: str | None = None
    notebook: Mapping[str, Any] | None = None
    cells: dict[str, Located | None] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    exercise_notes: dict[str, list[str]] = field(default_factory=dict)


def _kernel_problem(metadata: Mapping[str, Any]) -> str | None:
    kernelspec = metadata.get("kernelspec")
    kernelspec = kernelspec if isinstance(kernelspec, Mapping) else {}
    info = metadata.get("language_info")
    info = info if isinstance(info, Mapping) else {}
    language = kernelspec.get("language") or info.get("name")
    name = kernelspec.get("name")
    if isinstance(language, str) and language.lower() != "python":
        return f"the notebook's kernel is {name or language!r} ({language}), not Python"
    if not language and isinstance(name, str) and not name.lower().startswith("python"):
        return f"the notebook's kernel is {name!r}, not Python"
    return None


def _match(cells: Sequence[Mapping[str, Any]], path: Path,
           notebooks: Sequence[Mapping[str, Any]]) -> Mapping[str, Any] | None:
    if len(notebooks) == 1:
        return notebooks[0]
    ids = {grade_id(c) for c in cells}
    sources = [cell_source(c) for c in cells if c.get("cell_type") == "code"]

    def score(entry: Mapping[str, Any]) -> tuple[int, int, int]:
        by_metadata = sum(e["solution_cell"] in ids for e in entry["exercises"])
        by_name = int(entry["name"] in path.stem)
        by_content = sum(any(defines_function(s, e["function"]) for s in sources)
                         for e in entry["exercises"])
        return by_metadata, by_name, by_content

    best = max(notebooks, key=score)
    return best if any(score(best)) else None


def _locate(cells: Sequence[Mapping[str, Any]], exercise: Mapping[str, Any]) -> Located | None:
    function = exercise["function"]
    tagged = [i for i, c in enumerate(cells)
              if c.get("cell_type") == "code" and grade_id(c) == exercise["solution_cell"]
              and nbgrader_meta(c).get("solution") is True]
    defining = [i for i, c in enumerate(cells)
                if c.get("cell_type") == "code" and defines_function(cell_source(c), function)]
    for index in reversed(tagged):
        if index in defining:
            return Located(cell_source(cells[index]), "metadata", index)
    if defining:  # the metadata was lost, or the function moved to another cell
        index = defining[-1]
        return Located(cell_source(cells[index]), "content", index)
    if tagged:  # the cell is there but defines no such function: let the run say so
        return Located(cell_source(cells[tagged[-1]]), "metadata", tagged[-1])
    return None


def _check_locked(cells: Sequence[Mapping[str, Any]], notebook: Mapping[str, Any],
                  submission: Submission) -> None:
    by_grade_id = {grade_id(c): c for c in cells if grade_id(c)}
    by_cell_id = {c.get("id"): c for c in cells if isinstance(c.get("id"), str)}
    for locked in notebook["locked_cells"]:
        name = locked.get("grade_id") or locked.get("cell_id")
        cell = by_grade_id.get(locked.get("grade_id")) or by_cell_id.get(locked.get("cell_id"))
        if cell is None:
            note = f"the locked cell {name!r} was deleted"
        elif cell_checksum(cell_source(cell)) != locked["sha256"]:
            note = f"the locked cell {name!r} was edited (it does not count towards grading)"
        else:
            continue
        submission.notes.append(note)
        owner = locked.get("exercise")
        if owner is not None:
            submission.exercise_notes.setdefault(owner, []).append(note)


def count_values(path: str | Path, stop: int = MAX_VALUES) -> int:
    """Count at most how many JSON values the file holds (its ``,``, ``[`` and ``{``).

    It is read in 1 MB pieces and stopped past `stop`: bounded memory whatever the file.
    """
    count = 0
    with open(path, "rb") as f:
        while count <= stop and (chunk := f.read(_CHUNK)):
            count += chunk.count(b",") + chunk.count(b"[") + chunk.count(b"{")
    return count


def load_submission(path: str | Path, notebooks: Sequence[Mapping[str, Any]]) -> Submission:
    """Read and inspect a submission against the bundle's `notebooks` (manifest entries).

    Never raises for a bad file: an unreadable, malformed or non-Python notebook comes
    back with `invalid` set to the reason.
    """
    submission = Submission(Path(path))
    try:
        if Path(path).stat().st_size <= MAX_NOTEBOOK_BYTES and count_values(path) > MAX_VALUES:
            submission.invalid = (f"the notebook holds more than {MAX_VALUES} JSON values "
                                  "(huge outputs?); clear its outputs and submit it again")
            return submission
        data = read_notebook_json(path)
    except NotebookFormatError as exc:
        submission.invalid = str(exc)
        return submission
    except OSError as exc:
        submission.invalid = f"the file cannot be read: {exc.strerror or exc}"
        return submission
    problem = _kernel_problem(data.get("metadata", {}))
    if problem:
        submission.invalid = problem
        return submission
    cells = data["cells"]
    notebook = _match(cells, submission.path, notebooks)
    if notebook is None:
        submission.invalid = ("none of the assignment's exercises were found in it (is it the "
                              "right notebook?)")
        return submission
    submission.notebook = notebook
    for exercise in notebook["exercises"]:
        located = _locate(cells, exercise)
        submission.cells[exercise["id"]] = located
        if located is not None and located.how == "content":
            submission.exercise_notes.setdefault(exercise["id"], []).append(
                f"found by its code in cell {located.cell_index} (its grade_id metadata was "
                "missing)")
    _check_locked(cells, notebook, submission)
    return submission
