"""Students: the class roster, and which student a submission belongs to.

A roster is a CSV file with a header row. Its ``id`` column is required (the student's
id, unique); ``name``, ``email`` and ``extension`` are read when present, and so are the
columns an LMS's grade import wants (``canvas_id``, ``sis_login_id``, ``section``,
``first_name``, ``last_name``, ``username``; :mod:`~labkit.grading.autograde.gradebook`).
``extension`` is a duration (``2d``, ``36h``) or a new deadline (an ISO 8601 time);
:mod:`~labkit.grading.autograde.deadlines` applies it.

A submission's student comes from, in this order: ``labkit grade --student ID``;
Gradescope's ``submission_metadata.json`` (in the file's folder or one above it); the
roster (an id that is one of the file's folders, its name, or one ``_``-separated part
of its name, as Canvas names downloads); its path: nbgrader's
``<student>/<assignment>/x.ipynb`` and a folder per student (``<student>/x.ipynb``) name
the student by their first folder, ``<student>.ipynb`` by its name. A file graded alone
whose name is the assignment's own notebook (``alice/01_environment_maps.ipynb`` given
as that file) is named by its folder, or, beside nbgrader's ``timestamp.txt``, by the
folder above.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

__all__ = ["Roster", "RosterError", "Student", "gradescope_metadata", "read_roster",
           "student_of"]

#: The roster's columns labkit reads (others are kept but not used).
COLUMNS = ("id", "name", "email", "extension", "section", "canvas_id", "sis_login_id",
           "first_name", "last_name", "username")


class RosterError(ValueError):
    """A roster that cannot be read: the message names the file, the row and the rule."""


@dataclass(frozen=True)
class Student:
    """One row of the roster."""

    id: str
    name: str = ""
    email: str = ""
    extension: str = ""
    extra: Mapping[str, str] = field(default_factory=dict)

    def get(self, column: str) -> str:
        """Return the value of `column` (one of :data:`COLUMNS`), ``""`` when absent."""
        if column in ("id", "name", "email", "extension"):
            return getattr(self, column)
        return self.extra.get(column, "")

    def names(self) -> tuple[str, str]:
        """(first name, last name): the roster's columns, else `name` split at its last space."""
        first, last = self.get("first_name"), self.get("last_name")
        if first or last:
            return first, last
        head, _, tail = self.name.strip().rpartition(" ")
        return (head, tail) if head else (tail, "")


@dataclass(frozen=True)
class Roster:
    """The students of a class, in the roster's order."""

    students: tuple[Student, ...]
    source: str = ""

    def __post_init__(self) -> None:
        """Index the students by id."""
        object.__setattr__(self, "_by_id", {s.id: s for s in self.students})

    def get(self, student_id: str) -> Student | None:
        """Return the student with id `student_id`, or None."""
        return self._by_id.get(student_id)  # type: ignore[attr-defined]

    def __contains__(self, student_id: object) -> bool:
        """Tell whether a student has id `student_id`."""
        return student_id in self._by_id  # type: ignore[attr-defined]

    def __iter__(self) -> Iterator[Student]:
        """Iterate over the students in the roster's order."""
        return iter(self.students)

    def __len__(self) -> int:
        """Count the students."""
        return len(self.students)

    def match(self, path: Path) -> Student | None:
        """Return the one student whose id matches `path`; None when none or several match.

        The id may be a folder of `path`, its name or a ``_``-part of its name (nearest
        first).
        """
        candidates = [path.stem, *(p for p in reversed(path.parent.parts))]
        for candidate in candidates:
            student = self.get(candidate)
            if student is not None:
                return student
        parts = set(path.stem.split("_")) - {""}
        found = {s.id for s in self.students if s.id in parts
                 or (s.get("canvas_id") and s.get("canvas_id") in parts)}
        return self.get(found.pop()) if len(found) == 1 else None


def read_roster(path: str | Path) -> Roster:
    """Read a roster CSV (UTF-8, a byte-order mark allowed).

    Raises
    ------
    RosterError
        When the file cannot be read, has no ``id`` column, or a row's id is empty or
        repeated; the message names the row.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise RosterError(f"roster {path}: cannot be read ({getattr(exc, 'strerror', None) or exc})"
                          ) from None
    reader = csv.DictReader(text.splitlines())
    header = [(h or "").strip().lower() for h in (reader.fieldnames or [])]
    if "id" not in header:
        raise RosterError(f"roster {path}: its first row must name the columns, one of them "
                          f"'id'; got {', '.join(map(repr, header)) or 'an empty file'}")
    students: list[Student] = []
    seen: dict[str, int] = {}
    for number, raw in enumerate(reader, start=2):
        row = {(k or "").strip().lower(): (v or "").strip() for k, v in raw.items()
               if isinstance(v, str)}
        if not any(row.values()):
            continue
        student_id = row.get("id", "")
        if not student_id:
            raise RosterError(f"roster {path}, row {number}: the id is empty")
        if "/" in student_id or student_id in (".", ".."):
            raise RosterError(f"roster {path}, row {number}: an id cannot contain '/' or be "
                              f"'.' or '..'; got {student_id!r}")
        if student_id in seen:
            raise RosterError(f"roster {path}, row {number}: id {student_id!r} is already "
                              f"on row {seen[student_id]}; ids must be unique")
        seen[student_id] = number
        extension = row.get("extension", "")
        if extension:
            from labkit.grading.autograde.deadlines import DeadlineError, parse_extension

            try:
                parse_extension(extension)
            except DeadlineError as exc:
                raise RosterError(f"roster {path}, row {number} ({student_id}): {exc}"
                                  ) from None
        students.append(Student(student_id, row.get("name", ""), row.get("email", ""),
                                extension, {k: v for k, v in row.items() if k not in
                                            ("id", "name", "email", "extension")}))
    if not students:
        raise RosterError(f"roster {path}: no student rows under the header")
    return Roster(tuple(students), str(path))


def gradescope_metadata(path: Path) -> dict[str, Any] | None:
    """Read Gradescope's ``submission_metadata.json`` for the file at `path`, or None.

    It is looked for in the file's folder or up to three above.
    """
    folder = path.resolve().parent
    for candidate in (folder, *list(folder.parents)[:3]):
        meta = candidate / "submission_metadata.json"
        if meta.is_file():
            try:
                data = json.loads(meta.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                return None
            return data if isinstance(data, dict) else None
    return None


def _gradescope_student(meta: Mapping[str, Any] | None) -> str | None:
    users = (meta or {}).get("users")
    if isinstance(users, list) and users and isinstance(users[0], dict):
        for key in ("sid", "email", "id"):
            value = users[0].get(key)
            if value not in (None, ""):
                return str(value)
    return None


def student_of(path: Path, relative: str, *, notebooks: Iterable[str] = (),
               roster: Roster | None = None, explicit: str | None = None,
               meta: Mapping[str, Any] | None = None) -> tuple[str, str]:
    """(student id, how it was found) for the submission at `path`, found at `relative`.

    `notebooks` are the assignment's notebook names (their stems), which name no
    student. How: ``"given"``, ``"gradescope"``, ``"roster"``, ``"path"`` (a folder) or
    ``"file name"`` (``<student>.ipynb``: the weakest, as a file graded alone may be
    named anything).
    """
    if explicit:
        return explicit, "given"
    found = _gradescope_student(meta)
    if found is not None:
        if roster is not None and found not in roster:
            matched = next((s.id for s in roster if found in (s.email, s.get("sis_login_id"))),
                           None)
            found = matched or found
        return found, "gradescope"
    if roster is not None:
        student = roster.match(path)
        if student is not None:
            return student.id, "roster"
    parts = relative.split("/")
    if len(parts) >= 2:
        return parts[0], "path"
    stem = path.stem
    if stem not in set(notebooks):
        return stem, "file name"
    folder = path.resolve().parent
    if (folder / "timestamp.txt").is_file() and folder.parent.name:
        return folder.parent.name, "path"
    return folder.name or stem, "path"


def duplicates(pairs: Sequence[tuple[str, str]]) -> dict[str, list[str]]:
    """Return the students of (student, submission) `pairs` who have several submissions."""
    by: dict[str, list[str]] = {}
    for student, name in pairs:
        by.setdefault(student, []).append(name)
    return {s: names for s, names in by.items() if len(names) > 1}
