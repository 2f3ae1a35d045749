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
from labkit.grading.assign_stages import Assignment, run_stages
from labkit.grading.exercise import Exercise
from labkit.grading.notebook import NotebookFormatError, read_notebook_json

__all__ = ["MANIFEST_FORMAT", "assign", "assign_notebook", "main"]

#: The ``format`` field of ``manifest.json``; ``labkit grade`` refuses other formats.
MANIFEST_FORMAT = "labkit-autograder/1"

def course_of(masters: Sequence[Path]) -> Path | None:
    """Return the course folder of these master notebooks, or None.

    It is the one found from the first one's folder (see
    :func:`labkit.grading.registry.find_course`).
    """
    from labkit.grading.registry import find_course

    return find_course(masters[0].parent) if masters else None


def assign_notebook(path: str | Path, *, known: Mapping[str, Exercise] | None = None,
                    warn: Any = None, course: Any = "auto") -> tuple[Any, dict[str, Any]]:
    """Turn one master notebook into its student copy and its manifest entry.

    The stages of :mod:`labkit.grading.assign_stages` run cell by cell.

    Parameters
    ----------
    path : path
        The master ``.ipynb``.
    known : mapping of str to Exercise, optional
        The exercises a solution cell may name; default: every registered exercise
        (labkit's and `course`'s).
    warn : callable, optional
        Called with a message for problems that are not errors (too few hidden cases).
    course : path or None, optional
        The course folder (for `known` and messages); default: found from `path`.

    Returns
    -------
    student : nbformat.NotebookNode
    entry : dict
        ``{"name", "file", "exercises": [...], "locked_cells": [...], "total_points"}``.

    Raises
    ------
    labkit.AssignError
        Naming the notebook, the cell and the field: unbalanced markers, duplicate ids,
        a marker outside a solution or hidden-tests cell, an unknown exercise, points
        that differ from the declaration's.
    """
    import nbformat

    from labkit.grading.registry import all_exercises

    path = Path(path)
    course = course_of([path]) if course == "auto" else course
    known = all_exercises(course) if known is None else known
    try:
        # Read the JSON as it is: nbformat.read would silently renumber duplicate ids.
        nb = nbformat.from_dict(read_notebook_json(path))
    except (OSError, NotebookFormatError) as exc:
        raise AssignError(f"{path.name}: not a readable notebook: {exc}") from None
    work = run_stages(Assignment(path.name, list(nb.cells), known, course=course))
    for message in work.warnings:
        if warn is not None:
            warn(message)
    nb.cells = [cell for cell in work.copy if cell is not None]
    entry = {"name": path.stem, "file": path.name, "exercises": list(work.exercises.values()),
             "locked_cells": work.locked,
             "total_points": float(sum(e["points"] for e in work.exercises.values()))}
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
    results = [assign_notebook(path, known=known, warn=warn, course=course)
               for path in masters]
    manifest: dict[str, Any] = {"format": MANIFEST_FORMAT,
                                "notebooks": [entry for _, entry in results]}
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
    """Run ``labkit assign SOURCE... OUT`` and return its exit status.

    It writes one bundle per master (:mod:`labkit.grading.bundles`).
    """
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
        done = assign_each(_masters(args.sources), args.out, assign=assign, warn=warn,
                           gradescope=args.gradescope, copied=args.copied)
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
