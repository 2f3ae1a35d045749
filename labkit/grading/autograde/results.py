"""What ``labkit grade`` writes: grades.csv, results.json (Gradescope), feedback.html.

Every file is written to a temporary name in its folder and renamed into place, so a
reader (or a grader killed mid-run) never sees half a file. Per submission,
``grade.json`` is written last: it records the rows, each exercise's run time and case
verdicts (what :mod:`~labkit.grading.autograde.report` reads back) and a fingerprint of
the submission and the bundle, and a rerun skips a submission whose fingerprint still
matches.
"""

from __future__ import annotations

import csv
import hashlib
import html
import io
import json
import os
import tempfile
import time
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from labkit.grading.autograde.grader import SubmissionResult

__all__ = ["GRADER_VERSION", "RUN_FILES", "atomic_write", "clean_text", "done_rows",
           "exercise_details", "fingerprint", "folder_name", "remove_temporary_files", "rows_of",
           "write_grades_csv", "write_submission"]

#: Part of every fingerprint: bump it when grading changes, so reruns regrade.
GRADER_VERSION = "5"
_TEMPORARY = (".results.json.", ".feedback.html.", ".grade.json.", ".grades.csv.")


def clean_text(text: object) -> str:
    r"""Return `text` as a string any file can hold.

    What UTF-8 cannot encode (a lone surrogate from a student's message, a file name that is
    not UTF-8) is written as an escape.

    Examples
    --------
    >>> clean_text("caf\u00e9 \ud800")
    'café \\ud800'
    >>> clean_text(os.fsdecode(b"caf\xe9.ipynb"))  # a Latin-1 file name
    'caf\\xe9.ipynb'
    """
    text = str(text)
    try:  # a file name's undecodable bytes come back as themselves, then escaped
        return text.encode("utf-8", "surrogateescape").decode("utf-8", "backslashreplace")
    except UnicodeEncodeError:
        return text.encode("utf-8", "backslashreplace").decode("utf-8")


def _clean_tree(value: Any) -> Any:
    if isinstance(value, str):
        return clean_text(value)
    if isinstance(value, dict):
        return {clean_text(k): _clean_tree(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_clean_tree(v) for v in value]
    return value


def _json_bytes(value: Any) -> bytes:
    return json.dumps(_clean_tree(value), indent=1, ensure_ascii=False).encode("utf-8")


def remove_temporary_files(results: Path) -> None:
    """Remove what a grader killed while writing left behind (see :func:`atomic_write`)."""
    for folder in (results, *(p for p in results.iterdir() if p.is_dir())):
        for path in folder.glob(".*"):
            if path.name.startswith(_TEMPORARY) and path.is_file():
                path.unlink(missing_ok=True)
_COLUMNS = ("student", "submission", "exercise", "points", "max_points", "status", "message")


def atomic_write(path: Path, data: bytes) -> None:
    """Write `data` to `path` through a temporary file and a rename."""
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(handle, "wb") as f:
            f.write(data)
        os.replace(temporary, path)
    except BaseException:
        try:
            os.unlink(temporary)
        except FileNotFoundError:
            pass
        raise


#: The names of the run's own files in RESULTS, which no submission's folder can take.
RUN_FILES = ("grades.csv", "report.html", "summary.json", "runs.json")
_KEPT = "_.-"


def _escape_char(char: str) -> str:
    if char.isalnum() or char in _KEPT:
        return char
    if char == "/":
        return "+"
    try:
        raw = char.encode("utf-8", "surrogateescape")
    except UnicodeEncodeError:
        raw = char.encode("utf-8", "surrogatepass")
    return "".join(f"%{byte:02X}" for byte in raw)


def folder_name(relative: str) -> str:
    """Name the results folder of the submission found at `relative`.

    `relative` is a path relative to the folder it was found in, with ``/``; distinct paths
    get distinct folders.

    Letters of any script, digits and ``_.-`` stay; ``/`` becomes ``+``; every other
    character is written ``%XX`` per UTF-8 byte (``%`` and ``+`` too), so the mapping is
    one to one; the ``.ipynb`` suffix is dropped. A name that would start with ``.`` or
    be one of the run's own files (:data:`RUN_FILES`) has its first character escaped;
    a long one is cut and ended with ``%%`` and a hash (``%%`` is never an escape).

    Examples
    --------
    >>> folder_name("a b.ipynb"), folder_name("a_b.ipynb"), folder_name("alice/lab01/x.ipynb")
    ('a%20b', 'a_b', 'alice+lab01+x')
    >>> folder_name("grades.csv.ipynb"), folder_name("../../etc")
    ('%67rades.csv', '%2E.+..+etc')
    """
    stem = relative[:-len(".ipynb")] if relative.endswith(".ipynb") else relative
    if not stem:
        return "%00"  # no path holds a NUL: no other name is this
    escaped = [_escape_char(char) for char in stem]
    name = "".join(escaped)
    if stem.startswith(".") or name.lower() in RUN_FILES:
        name = "".join(f"%{byte:02X}" for byte in stem[0].encode("utf-8")) + "".join(
            escaped[1:])
    if len(name.encode("utf-8", "surrogateescape")) > 150:
        digest = hashlib.sha1(name.encode("utf-8", "surrogatepass")).hexdigest()[:16]
        name = name[:100] + "%%" + digest
    return name


def fingerprint(submission: Path, bundle_sha256: str) -> str:
    """sha256 of the submission's bytes, the bundle's manifest and the grader version."""
    digest = hashlib.sha256()
    try:
        with open(submission, "rb") as f:  # in pieces: a big file costs no memory
            while chunk := f.read(1 << 20):
                digest.update(chunk)
    except OSError as exc:
        digest.update(repr(exc).encode("utf-8", "backslashreplace"))
    digest.update(bundle_sha256.encode() + GRADER_VERSION.encode())
    return digest.hexdigest()


def _format_points(value: float) -> str:
    return f"{value:.6g}"


def rows_of(result: SubmissionResult) -> list[dict[str, str]]:
    """Return the grades.csv rows of one submission."""
    if result.error or result.invalid:
        rows = [{"submission": result.name, "exercise": "", "points": "0",
                 "max_points": _format_points(result.max_points),
                 "status": "error" if result.error else "invalid",
                 "message": result.error or result.invalid}]
    else:
        rows = [{"submission": result.name, "exercise": e.exercise,
                 "points": _format_points(e.points), "max_points": _format_points(e.max_points),
                 "status": e.status, "message": e.message} for e in result.exercises]
    return [{key: clean_text(value) for key, value in row.items()} for row in rows]


def _results_json(result: SubmissionResult) -> dict[str, Any]:
    """Write Gradescope's autograder format (results.json).

    Public cases are visible, hidden cases shown once grades are published
    (:mod:`labkit.grading.gradescope.results_json`).
    """
    from labkit.grading.gradescope.results_json import results_json

    return results_json(result)


_STYLE = ("body{font-family:system-ui,sans-serif;max-width:52em;margin:2em auto;color:#222}"
          "h1{font-size:1.4em}.status{font-weight:bold}.passed{color:#1b7f3b}"
          ".partial{color:#9a6700}section{margin:1.2em 0;padding:.4em .8em;"
          "border:1px solid #ddd;border-radius:6px}.note{color:#6b6b6b}")


def _shown_points(value: float) -> str:
    """Points to two decimals at most (1.43, 2), as the check's report shows them."""
    return f"{round(value, 2):g}"


def _feedback_html(result: SubmissionResult) -> str:
    title = html.escape(f"Feedback: {result.name}")
    parts = [f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>{title}"
             f"</title><style>{_STYLE}</style></head><body><h1>{title}</h1>"]
    if result.error or result.invalid:
        parts.append(f"<p class='status'>This file could not be graded: "
                     f"{html.escape(str(result.error or result.invalid))}</p>")
    else:
        parts.append(f"<p class='status'>Score: {_shown_points(result.points)} / "
                     f"{_shown_points(result.max_points)}</p>")
        for note in result.notes:
            parts.append(f"<p class='note'>{html.escape(note)}</p>")
        for exercise in result.exercises:
            if exercise.feedback is not None and exercise.feedback.outcomes:
                # the check's report opens with the exercise's one summary line
                parts.append(f"<section><h2>{html.escape(exercise.exercise)}</h2>"
                             f"{exercise.feedback._repr_html_()}</section>")
                continue
            parts.append(f"<section><h2>{html.escape(exercise.exercise)} — "
                         f"<span class='status {exercise.status}'>{exercise.status}</span> "
                         f"({_shown_points(exercise.points)} / "
                         f"{_shown_points(exercise.max_points)})</h2>"
                         f"<p>{html.escape(exercise.message)}</p></section>")
        parts.append("<p class='note'>Hidden cases are graded but their inputs are not "
                     "shown.</p>")
    parts.append("</body></html>\n")
    return "".join(parts)


def exercise_details(result: SubmissionResult) -> list[dict[str, Any]]:
    """List per exercise what the class report needs.

    Status, points, seconds, each case's verdict with the message feedback shows (never a
    case's inputs or expected value), and the answer's canonical digest
    (:mod:`labkit.grading.similarity`; never its text).
    """
    details = []
    for exercise in result.exercises:
        outcomes = exercise.feedback.outcomes if exercise.feedback is not None else []
        details.append({
            "exercise": exercise.exercise, "status": exercise.status,
            "points": exercise.points, "max_points": exercise.max_points,
            "seconds": round(exercise.seconds, 4), "message": exercise.message,
            "cases": [{"name": o.case.label(o.index), "hidden": o.case.hidden,
                       "status": o.status, "message": o.message} for o in outcomes],
            "answer": exercise.answer.record() if exercise.answer is not None else None})
    return details


def write_submission(folder: Path, result: SubmissionResult, fingerprint_: str) -> None:
    """Write results.json, feedback.html and (last) grade.json into `folder`.

    A submission the grader could not grade (`result.error`) gets no fingerprint, so the
    next run grades it again.
    """
    folder.mkdir(parents=True, exist_ok=True)
    atomic_write(folder / "results.json", _json_bytes(_results_json(result)))
    atomic_write(folder / "feedback.html",
                 _feedback_html(result).encode("utf-8", "backslashreplace"))
    record = {"submission": result.name, "path": result.path,
              "fingerprint": None if result.error else fingerprint_,
              "notebook": result.notebook, "score": result.points,
              "max_points": result.max_points, "rows": rows_of(result),
              "seconds": result.seconds, "invalid": result.invalid, "error": result.error,
              "graded_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
              "exercises": exercise_details(result)}
    atomic_write(folder / "grade.json", _json_bytes(record))


def done_rows(folder: Path, fingerprint_: str) -> dict[str, Any] | None:
    """Return the grade.json record of an already graded submission, if its fingerprint matches."""
    try:
        record = json.loads((folder / "grade.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(record, dict) or record.get("fingerprint") != fingerprint_:
        return None
    return record


def write_grades_csv(results: Path, records: Iterable[dict[str, Any]]) -> None:
    """Write grades.csv from grade.json records, sorted by submission."""
    buffer = io.StringIO(newline="")
    writer = csv.DictWriter(buffer, fieldnames=_COLUMNS, lineterminator="\n")
    writer.writeheader()
    for record in sorted(records, key=lambda r: r["submission"]):
        writer.writerows(record["rows"])
    atomic_write(results / "grades.csv", buffer.getvalue().encode("utf-8", "backslashreplace"))
