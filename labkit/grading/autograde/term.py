"""What ``labkit grade`` adds around each grade: the student, lateness, regrades.

:class:`Term` is built once per run from the submissions found, the roster, ``--student``,
``--deadline`` and ``--late-penalty``. It names each submission's results folder and,
once the run is over, :meth:`Term.settle` writes into every grade.json of the run who
the student is and how late the file was, and removes what an earlier run left for the
same student and notebook under another folder, so a regrade replaces a student's rows
instead of adding to them (unless the student is known only from the file's name: a file
``hw.ipynb`` graded alone names no student for sure).
"""

from __future__ import annotations

import json
import shutil
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from labkit.grading.autograde.deadlines import (
    lateness,
    parse_penalty,
    parse_time,
    submission_time,
)
from labkit.grading.autograde.results import atomic_write, clean_text, folder_name
from labkit.grading.autograde.roster import (
    Roster,
    duplicates,
    gradescope_metadata,
    read_roster,
    student_of,
)

__all__ = ["Term"]


class Term:
    """Students, folders and deadlines of one ``labkit grade`` run.

    Raises
    ------
    ValueError
        (:class:`~labkit.grading.autograde.roster.RosterError`,
        :class:`~labkit.grading.autograde.deadlines.DeadlineError`) for a roster, deadline
        or policy that cannot be read, a `late_penalty` without a `deadline`, or a
        `student` given for several submissions.
    """

    def __init__(self, bundle: Any, located: Sequence[tuple[Path, str]], *,
                 roster: Roster | str | Path | None = None, student: str | None = None,
                 deadline: str | None = None, late_penalty: str | None = None) -> None:
        if roster is not None and not isinstance(roster, Roster):
            roster = read_roster(roster)
        self.roster = roster
        if student is not None and len(located) != 1:
            raise ValueError(f"--student names the student of one submission; got "
                             f"{len(located)} submissions")
        if student is not None and (not student.strip() or "/" in student):
            raise ValueError(f"--student must be a student's id (no '/'); got {student!r}")
        if late_penalty and not deadline:
            raise ValueError("--late-penalty needs --deadline (the time lateness counts from)")
        self.deadline = parse_time(deadline) if deadline else None
        self.policy = parse_penalty(late_penalty) if late_penalty else None
        notebooks: set[str] = set()
        for notebook in getattr(bundle, "notebooks", ()):
            notebooks.add(str(notebook.get("name", "")))
            notebooks.add(Path(str(notebook.get("file", ""))).stem)
        self.names = {str(n.get("name")) for n in getattr(bundle, "notebooks", ())}
        self.meta: dict[Path, dict[str, Any] | None] = {}
        self.students: dict[Path, tuple[str, str]] = {}
        for path, name in located:
            meta = gradescope_metadata(path)
            self.meta[path] = meta
            self.students[path] = student_of(path, name, notebooks=notebooks, roster=roster,
                                             explicit=student, meta=meta)
        self.warnings: list[str] = []
        several = duplicates([(s, n) for (p, n), (s, _) in zip(
            located, (self.students[p] for p, _ in located), strict=True)])
        self._several = set(several)
        for who, names in sorted(several.items()):
            self.warnings.append(f"student {who!r} has {len(names)} submissions in this run "
                                 f"({', '.join(names[:4])}); each is graded, the gradebook "
                                 "counts the best")
        if roster is not None:
            strangers = sorted(name for path, name in located
                               if self.students[path][0] not in roster)
            if strangers:
                self.warnings.append(
                    f"{len(strangers)} submission(s) match no student of the roster "
                    f"({', '.join(strangers[:5])}{', ...' if len(strangers) > 5 else ''}): "
                    "name the folder or file by the student's id, or grade it with "
                    "--student ID")

    def folder(self, path: Path, name: str) -> str:
        """Return the results folder of the submission at `path` (found as `name`)."""
        who, how = self.students[path]
        if how in ("path", "file name"):
            return folder_name(name)
        return folder_name(f"{who}/{name}" if who in self._several else who)

    def _late(self, path: Path, who: str, score: float) -> dict[str, Any] | None:
        if self.deadline is None:
            return None
        extension = ""
        if self.roster is not None and who in self.roster:
            extension = self.roster.get(who).extension  # type: ignore[union-attr]
        submitted, source = submission_time(path, self.meta.get(path))
        late = lateness(submitted, source, self.deadline, self.policy, extension)
        late["penalty_points"] = round(score * late["penalty"], 6)
        return late

    def settle(self, results: Path, plan: Sequence[tuple[Path, str, str]],
               records: dict[str, dict[str, Any]]) -> list[str]:
        """Record student and lateness in each planned grade.json; return the folders removed.

        The earlier folders of the same students and notebooks are removed.
        """
        mine: dict[str, set[str | None]] = {}
        for path, _, folder in plan:
            target = results / folder / "grade.json"
            try:
                record = json.loads(target.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                continue
            if not isinstance(record, dict):
                continue
            who, how = self.students[path]
            record["student"], record["student_source"] = clean_text(who), how
            for row in record.get("rows") or []:
                if isinstance(row, dict):
                    row["student"] = clean_text(who)
            late = self._late(path, who, float(record.get("score") or 0.0))
            if late is not None:
                record["late"] = late
            atomic_write(target, json.dumps(record, indent=1, ensure_ascii=False).encode(
                "utf-8", "backslashreplace"))
            if folder in records:
                records[folder]["rows"] = record.get("rows") or []
            if how != "file name":  # "hw.ipynb" graded alone names no one for sure
                mine.setdefault(clean_text(who), set()).add(record.get("notebook"))
        removed = []
        planned = {folder for _, _, folder in plan}
        for other in sorted(results.glob("*/grade.json")):
            folder = other.parent.name
            if folder in planned:
                continue
            try:
                record = json.loads(other.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                continue
            if not isinstance(record, dict) or not record.get("student"):
                continue
            notebooks = mine.get(record["student"])
            theirs = record.get("notebook")
            # never a folder of another assignment's notebook (two labs graded into one
            # RESULTS folder keep both); within this bundle, the same notebook, or a
            # record that could not say which (a file that was no notebook)
            if notebooks is not None and theirs in self.names | {None} and (
                    theirs in notebooks or None in notebooks or theirs is None):
                shutil.rmtree(other.parent, ignore_errors=True)
                records.pop(folder, None)
                removed.append(folder)
        return removed
