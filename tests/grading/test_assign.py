"""``labkit assign``: the golden fixture, the student copies of the real masters, errors."""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import nbformat
import numpy as np
import pytest

import labkit
from labkit.cli import main as cli_main
from labkit.grading.assign import MANIFEST_FORMAT, assign
from labkit.grading.notebook import (
    cell_checksum,
    cell_role,
    cell_source,
    collect_hidden_cases,
    split_grade_id,
)

GOLDEN = Path(__file__).parents[1] / "golden"
MASTERS = GOLDEN / "masters"
EXPECTED = GOLDEN / "expected"
NOTEBOOKS = sorted((Path(__file__).parents[2] / "notebooks").glob("*.ipynb"))


def test_golden_output(tmp_path: Path) -> None:
    """The student copy and the manifest of the fixture master are pinned byte for byte.

    Regenerate with ``LABKIT_REGENERATE_GOLDEN=1`` after a deliberate change (and review
    the diff).
    """
    assign(MASTERS, tmp_path)
    pairs = [("student/fixture.ipynb",), ("autograder/manifest.json",)]
    for (relative,) in pairs:
        produced = (tmp_path / relative).read_bytes()
        expected_path = EXPECTED / relative
        if os.environ.get("LABKIT_REGENERATE_GOLDEN"):
            expected_path.parent.mkdir(parents=True, exist_ok=True)
            expected_path.write_bytes(produced)
        assert produced == expected_path.read_bytes(), f"{relative} differs from the golden copy"
    assert sorted(p.name for p in (tmp_path / "student").iterdir()) == ["fixture.ipynb"]
    assert sorted(p.name for p in (tmp_path / "autograder").iterdir()) == ["manifest.json"]


def test_cli(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert cli_main(["assign", str(MASTERS), str(tmp_path / "out")]) == 0
    assert "1 exercise(s), 2 points" in capsys.readouterr().out
    assert cli_main(["assign", str(tmp_path / "nowhere"), str(tmp_path / "out")]) == 2
    assert "nowhere is not a folder" in capsys.readouterr().err


def test_student_copy_and_manifest(tmp_path: Path) -> None:
    manifest = assign(MASTERS / "fixture.ipynb", tmp_path)
    student = nbformat.read(tmp_path / "student" / "fixture.ipynb", as_version=4)
    nbformat.validate(student)
    text = (tmp_path / "student" / "fixture.ipynb").read_text(encoding="utf-8")
    assert "HIDDEN" not in text and "np.tile" not in text and "BEGIN SOLUTION" not in text
    assert [c.id for c in student.cells] == ["intro", "setup", "solution", "check", "demo",
                                             "outro"]
    for cell in student.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None
    assert student.cells[2].metadata.nbgrader.grade_id == "basics-lambert"
    assert student.cells[2].metadata.nbgrader.solution is True
    assert student.cells[2].metadata.deletable is False
    assert "editable" not in student.cells[2].metadata
    for locked in (student.cells[1], student.cells[3]):  # setup and check cells
        assert locked.metadata.editable is False and locked.metadata.deletable is False
    assert student.cells[4].metadata == {}  # the demo cell is the student's to play with

    (notebook,) = manifest["notebooks"]
    assert manifest["format"] == MANIFEST_FORMAT
    assert notebook["total_points"] == 2.0
    (exercise,) = notebook["exercises"]
    assert exercise["solution_cell"] == "basics-lambert" and exercise["points"] == 2.0
    assert exercise["hidden"]["cases"] == 3
    cases = collect_hidden_cases(exercise["hidden"]["source"], "basics.lambert", "lambert")
    assert all(c.hidden for c in cases) and cases[2].args[0].shape == (2, 3, 3)
    by_id = {c.get("id"): c for c in student.cells}
    for locked in notebook["locked_cells"]:
        assert locked["sha256"] == cell_checksum(cell_source(by_id[locked["cell_id"]]))
    assert [c["grade_id"] for c in notebook["locked_cells"]] == ["fixture-setup",
                                                                 "basics-lambert-check"]


def test_stub_runs_and_is_not_attempted(tmp_path: Path) -> None:
    assign(MASTERS, tmp_path)
    student = nbformat.read(tmp_path / "student" / "fixture.ipynb", as_version=4)
    namespace: dict = {"np": np}
    exec(student.cells[2].source, namespace)
    with pytest.raises(NotImplementedError, match="write lambert here"):
        namespace["lambert"]([0, 0, 1], [0, 0, 1])
    assert labkit.check("basics.lambert", namespace["lambert"]).status == "not attempted"


def _mutated(tmp_path: Path, change) -> Path:
    nb = nbformat.read(MASTERS / "fixture.ipynb", as_version=4)
    change(nb.cells)
    folder = tmp_path / "masters"
    folder.mkdir(exist_ok=True)
    path = folder / "broken.ipynb"
    path.write_text(json.dumps(nb, indent=1), encoding="utf-8")  # nbformat would repair ids
    return path


def _set(index: int, text: str):
    def change(cells):
        cells[index].source = text
    return change


def _drop_line(index: int, line: str):
    def change(cells):
        cells[index].source = "\n".join(x for x in cells[index].source.split("\n")
                                        if x.strip() != line)
    return change


def _meta(index: int, **values):
    def change(cells):
        cells[index].metadata.setdefault("nbgrader", {}).update(values)
    return change


def _set_metadata(index: int, key: str, value):
    def change(cells):
        cells[index].metadata[key] = value
    return change


def _cell_id(index: int, value: str):
    def change(cells):
        cells[index].id = value
    return change


def _move_hidden_first(cells) -> None:
    cells.insert(1, cells.pop(4))


BAD = {
    "end missing": (_drop_line(2, "### END SOLUTION"), r"cell 2 \(id solution, grade_id "
                    r"'basics-lambert'\): unbalanced solution markers: line 7: '### BEGIN "
                    r"SOLUTION' inside the region opened on line 5"),
    "never closed": (_set(2, "def lambert(N, L):\n    ### BEGIN SOLUTION\n    return 1"),
                     r"cell 2 .*never closed"),
    "end first": (_set(2, "def lambert(N, L):\n    ### END SOLUTION\n    ### BEGIN SOLUTION"),
                  r"cell 2 .*line 2: '### END SOLUTION' without"),
    "hidden unbalanced": (_drop_line(4, "### END HIDDEN TESTS"), r"cell 4 .*hidden-tests markers"),
    "no markers": (_set(2, "def lambert(N, L):\n    return 1"), r"cell 2 .*must mark its solution"),
    "no def": (_set(2, "### BEGIN SOLUTION\nx = 1\n### END SOLUTION"),
               r"cell 2 .*must define 'def lambert"),
    "duplicate grade_id": (_meta(5, grade_id="fixture-setup"),
                           r"cell 5 \(id demo, grade_id 'fixture-setup'\): duplicate grade_id "
                           r"'fixture-setup' \(also cell 1\)"),
    "grade_id nbgrader refuses": (_meta(5, grade_id="fixture.demo"),
                                  r"cell 5 .*grade_id 'fixture.demo' is not valid for nbgrader"),
    "dotted exercise grade_id": (_meta(2, grade_id="basics.lambert"),
                                 r"cell 2 .*'basics.lambert' is not valid for nbgrader, .*"
                                 r"'envmap-reflect'"),
    "solution grade_id of a check": (_meta(2, grade_id="basics-lambert-check"),
                                     r"cell 2 .*a solution cell's grade_id is its exercise's id"),
    "duplicate cell id": (_cell_id(6, "intro"), r"cell 6 \(id intro\): duplicate cell id"),
    "marker in code cell": (_set(5, "x = 1\n### BEGIN SOLUTION\n### END SOLUTION"),
                            r"cell 5 \(id demo\): '### BEGIN SOLUTION' outside a solution cell"),
    "marker in markdown": (_set(6, "### END SOLUTION"), r"cell 6 .*outside a solution cell"),
    "marker in check cell": (_set(3, "### BEGIN SOLUTION\n### END SOLUTION"),
                             r"cell 3 .*outside a solution cell"),
    "hidden marker elsewhere": (_set(5, "### BEGIN HIDDEN TESTS"),
                                r"cell 5 .*outside a hidden-tests cell"),
    "unknown exercise": (_meta(2, grade_id="basics-lambertt"),
                         r"cell 2 .*grade_id 'basics-lambertt' names 'basics.lambertt', which is "
                         r"not a known exercise .*known in module 'basics': basics.lambert"),
    "no grade_id": (_meta(2, grade_id=""), r"cell 2 .*needs an nbgrader grade_id"),
    "hidden before solution": (_move_hidden_first, r"cell 1 .*no solution cell of that exercise "
                               r"comes before it"),
    "points differ": (_meta(4, points=5), r"cell 4 .*points 5 differ from the exercise's points 2"),
    "hidden cell fails": (_set(4, "### BEGIN HIDDEN TESTS\n1 / 0\n### END HIDDEN TESTS"),
                          r"cell 4 .*ZeroDivisionError"),
    "hidden cell checks another": (
        _set(4, "### BEGIN HIDDEN TESTS\nlabkit.check('basics.x', lambert, cases=["
                "labkit.Case((1,))])\n### END HIDDEN TESTS"), r"cell 4 .*checks 'basics.x'"),
    "bad limits": (_set_metadata(2, "labkit", {"timeout": -1}),
                   r"cell 2 .*metadata.labkit.timeout must be a positive number; got -1"),
    "no hidden cases": (_set(4, "### BEGIN HIDDEN TESTS\n### END HIDDEN TESTS"),
                        r"cell 4 .*gives no cases"),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_masters_name_notebook_and_cell(tmp_path: Path, name: str) -> None:
    change, pattern = BAD[name]
    path = _mutated(tmp_path, change)
    out = tmp_path / "out"
    assign(MASTERS, out)  # an earlier good bundle ...
    before = (out / "autograder" / "manifest.json").read_bytes()
    with pytest.raises(labkit.AssignError, match=r"^broken\.ipynb: " + pattern):
        assign(path.parent, out)
    assert (out / "autograder" / "manifest.json").read_bytes() == before  # ... is untouched


def test_bad_master_cli_exit_status(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _mutated(tmp_path, _meta(2, grade_id="basics-nope"))
    assert cli_main(["assign", str(path), str(tmp_path / "out")]) == 1
    assert "broken.ipynb: cell 2" in capsys.readouterr().err


def test_limits_reach_the_manifest(tmp_path: Path) -> None:
    path = _mutated(tmp_path, _set_metadata(2, "labkit", {"timeout": 30, "memory_mb": 2048}))
    (notebook,) = assign(path, tmp_path / "out")["notebooks"]
    assert notebook["exercises"][0]["limits"] == {"timeout": 30.0, "memory_mb": 2048.0}


def test_warns_about_few_hidden_cases(tmp_path: Path) -> None:
    warnings: list[str] = []
    assign(MASTERS, tmp_path / "good", warn=warnings.append)
    assert warnings == []
    path = _mutated(tmp_path, _set(4, "### BEGIN HIDDEN TESTS\nlabkit.check('basics.lambert', "
                                      "lambert, cases=[labkit.Case(([0, 0, 1], [0, 1, 0]))])\n"
                                      "### END HIDDEN TESTS"))
    assign(path, tmp_path / "bad", warn=warnings.append)
    assert len(warnings) == 1 and "only 1 hidden case(s)" in warnings[0]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_real_masters(tmp_path: Path, path: Path) -> None:
    """Every master assigns; the master solutions pass public and hidden cases; the stubs
    are 'not attempted'."""
    shutil.copy(path, tmp_path / path.name)
    manifest = assign(tmp_path / path.name, tmp_path / "out")
    master = nbformat.read(path, as_version=4)
    student = nbformat.read(tmp_path / "out" / "student" / path.name, as_version=4)
    assert "### BEGIN HIDDEN TESTS" not in json.dumps(student)
    solutions = {split_grade_id(c.metadata.nbgrader.grade_id)[0]: c for c in master.cells
                 if cell_role(c) == "solution"}
    stubs = {split_grade_id(c.metadata.nbgrader.grade_id)[0]: c for c in student.cells
             if cell_role(c) == "solution"}
    (entry,) = manifest["notebooks"]
    assert {e["id"] for e in entry["exercises"]} == set(solutions) == set(stubs)
    for exercise in entry["exercises"]:
        function = exercise["function"]
        namespace: dict = {"np": np}
        exec(cell_source(solutions[exercise["id"]]), namespace)
        assert labkit.check(exercise["id"], namespace[function]).passed
        if exercise["hidden"]:
            cases = collect_hidden_cases(exercise["hidden"]["source"], exercise["id"], function)
            feedback = labkit.check(exercise["id"], namespace[function], cases=cases, hidden=True)
            assert feedback.passed, str(feedback)
        namespace = {"np": np}
        exec(cell_source(stubs[exercise["id"]]), namespace)
        assert labkit.check(exercise["id"], namespace[function]).status == "not attempted"
