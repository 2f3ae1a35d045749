"""The statement is the contract: what an exercise's markdown says is all a student needs.

* every public or hidden case that expects an exception names, in its ``name``, the
  rejected input as the statement words it, and the statement says which exception in
  the same sentence;
* one answer per exercise written from its statement alone
  (``tests/grading/statement_answers.py``) earns full marks on the public and hidden cases,
  through ``labkit.check`` (the notebook's and nbgrader's route) and through
  ``labkit grade`` (the sandbox, which Gradescope runs too).
"""

from __future__ import annotations

import json
import re
import runpy
from pathlib import Path

import numpy as np
import pytest

import labkit
from labkit.grading import Case, all_exercises, get_exercise
from labkit.grading.notebook import (
    cell_role,
    cell_source,
    collect_hidden_cases,
    exercise_grade_id,
    grade_id,
    split_grade_id,
)

NOTEBOOKS = sorted((Path(__file__).parents[2] / "notebooks").glob("*.ipynb"))
ANSWERS = runpy.run_path(str(Path(__file__).with_name("statement_answers.py")))["ANSWERS"]


def _exercises_in(path: Path) -> dict[str, tuple[str, tuple[Case, ...]]]:
    """Exercise id -> (its statement, its hidden cases), from one master notebook.

    The statement is the run of markdown cells just before the solution cell."""
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    found = {}
    for index, cell in enumerate(cells):
        if cell_role(cell) != "solution":
            continue
        exercise_id = split_grade_id(grade_id(cell) or "")[0]
        before = index
        while before > 0 and cells[before - 1]["cell_type"] == "markdown":
            before -= 1
        statement = "\n".join(cell_source(c) for c in cells[before:index])
        hidden_id = exercise_grade_id(exercise_id, "hidden")
        hidden_cell = next(c for c in cells if grade_id(c) == hidden_id)
        exercise = get_exercise(exercise_id)
        hidden = collect_hidden_cases(cell_source(hidden_cell), exercise_id,
                                      exercise.function)
        found[exercise_id] = (statement, hidden)
    return found


EXERCISES = {eid: found for path in NOTEBOOKS for eid, found in _exercises_in(path).items()}


def _plain(text: str) -> str:
    """Markdown as words: no code ticks, maths dollars, emphasis or backslashes."""
    text = re.sub(r"[`$*\\]", "", text).replace("−", "-").lower()
    return re.sub(r"\s+", " ", text).strip()


def _sentences(statement: str) -> list[str]:
    return [_plain(s) for s in re.split(r"(?<=[.!?])\s+(?=[A-Z(`*$])", statement)]


def _rule(case: Case) -> str:
    """The rejected input a raising case tests: its name up to an example in brackets."""
    rule = _plain(case.name.split(" (")[0])
    return re.sub(r"^(a|an|the) ", "", rule)


def unstated(statement: str, cases: tuple[Case, ...]) -> list[str]:
    """The raising cases whose rule and exception no sentence of `statement` names."""
    sentences = _sentences(statement)
    missing = []
    for case in cases:
        if case.raises is None:
            continue
        exception = case.raises.lower()
        if not case.name or not any(
                _rule(case) in s and re.search(rf"\b{exception}\b", s) for s in sentences):
            missing.append(f"{case.name or '(no name)'}: {case.raises}")
    return missing


def test_every_exercise_has_a_statement_and_an_answer() -> None:
    assert set(EXERCISES) == set(all_exercises()) == set(ANSWERS)


@pytest.mark.parametrize("exercise_id", sorted(EXERCISES))
def test_every_rejected_input_is_in_the_statement(exercise_id: str) -> None:
    statement, hidden = EXERCISES[exercise_id]
    cases = get_exercise(exercise_id).cases + hidden
    assert unstated(statement, cases) == [], statement


def test_the_contract_check_finds_an_unstated_rule() -> None:
    """The statement of normal_matrix before it named the matrices of the wrong shape."""
    _, hidden = EXERCISES["envmap.normal_matrix"]
    old = ("**Exercise.** Write `normal_matrix(M)` for a 3×3 or 4×4 model(-view) matrix `M`: "
           "return the 3×3 $(M_{3\\times3}^{-1})^{\\mathsf T}$; raise `ValueError` if the "
           "3×3 cannot be inverted.")
    assert unstated(old, hidden) == ["a singular matrix (two rows parallel): ValueError",
                                     "not 3×3 or 4×4 (a 2×2): ValueError"]
    unnamed = (Case((np.eye(2),), raises="ValueError"),)
    assert unstated("Raise `ValueError` for anything.", unnamed) == ["(no name): ValueError"]
    assert unstated("A wrong shape raises `TypeError`.",
                    (Case(name="a wrong shape", raises="ValueError"),)) != []


def _answer(exercise_id: str):
    namespace = {"np": np, "__name__": "answer"}
    exec(compile(ANSWERS[exercise_id], f"<answer to {exercise_id}>", "exec"), namespace)
    return namespace[get_exercise(exercise_id).function]


@pytest.mark.parametrize("exercise_id", sorted(EXERCISES))
def test_an_answer_from_the_statement_earns_full_marks(exercise_id: str) -> None:
    """labkit.check with the hidden cases is the master's hidden-tests cell: nbgrader's
    grade and the notebook's check both come from it."""
    _, hidden = EXERCISES[exercise_id]
    feedback = labkit.check(exercise_id, _answer(exercise_id), hidden=True, cases=hidden)
    assert feedback.points == get_exercise(exercise_id).points, str(feedback)


@pytest.mark.slow
def test_answers_from_the_statements_earn_full_marks_in_labkit_grade(tmp_path: Path) -> None:
    """The same answers in student copies, graded in the sandbox: every exercise in full,
    and none of them the reference's code in another layout."""
    import csv

    from samples import submission

    from labkit.grading.assign import assign
    from labkit.grading.autograde import grade
    from labkit.grading.autograde.server_handle import Limits
    from labkit.grading.similarity import MATCHES_REFERENCE

    assign(NOTEBOOKS, tmp_path / "bundle")
    subs = tmp_path / "subs"
    subs.mkdir()
    for path in NOTEBOOKS:
        student = json.loads((tmp_path / "bundle" / "student" / path.name).read_text("utf-8"))
        notebook = submission(student, ANSWERS)
        (subs / path.name).write_text(json.dumps(notebook), encoding="utf-8")
    stats = grade(tmp_path / "bundle" / "autograder", [subs], tmp_path / "results", jobs=2,
                  limits=Limits(timeout=30, memory_mb=1024), progress=False)
    assert stats.graded == len(NOTEBOOKS)
    rows = list(csv.DictReader((tmp_path / "results" / "grades.csv").read_text(
        encoding="utf-8").splitlines()))
    assert {row["exercise"] for row in rows} == set(ANSWERS)
    for row in rows:
        assert row["status"] == "passed" and row["points"] == row["max_points"], row
        assert MATCHES_REFERENCE not in row["message"], row   # written, not copied
