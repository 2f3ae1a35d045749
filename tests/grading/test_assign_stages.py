"""Each stage of ``labkit assign`` on its own (labkit/grading/assign_stages.py)."""

from __future__ import annotations

import nbformat
import pytest

import labkit
from labkit.grading import assign_stages as stages
from labkit.grading.registry import all_exercises

KNOWN = all_exercises(None)


def _code(source: str, cell_id: str, **nbgrader: object) -> dict:
    meta = {"nbgrader": {"schema_version": 3, "grade": False, "solution": False,
                         "locked": False, **nbgrader}} if nbgrader else {}
    return nbformat.from_dict({"cell_type": "code", "id": cell_id, "metadata": meta,
                               "execution_count": 3, "source": source,
                               "outputs": [{"output_type": "stream", "name": "stdout",
                                            "text": "hi"}]})


SOLUTION = _code("def lambert(N, L):\n    ### BEGIN SOLUTION\n    return 1.0\n"
                 "    ### END SOLUTION", "sol", grade_id="basics-lambert", solution=True)
CHECK = _code('labkit.check("basics.lambert", lambert)', "chk",
              grade_id="basics-lambert-check", locked=True)
HIDDEN = _code('### BEGIN HIDDEN TESTS\nlabkit.check("basics.lambert", lambert, hidden=True, '
               "cases=[labkit.Case(([0, 0, 1], [0, 0, 1]))])\n### END HIDDEN TESTS", "hid",
               grade_id="basics-lambert-hidden", grade=True, locked=True, points=2)


def _work(*cells: dict) -> stages.Assignment:
    return stages.Assignment("nb.ipynb", list(cells), KNOWN)


def _all(stage, work: stages.Assignment) -> stages.Assignment:
    for index in range(len(work.cells)):
        stage(work, index)
    return work


def test_check_grade_ids() -> None:
    with pytest.raises(labkit.AssignError, match=r"cell 1 .*duplicate grade_id "
                                                 r"'basics-lambert' \(also cell 0\)"):
        _all(stages.check_grade_ids, _work(SOLUTION, _code("x", "two", grade_id="basics-lambert")))
    with pytest.raises(labkit.AssignError, match="is not valid for nbgrader"):
        _all(stages.check_grade_ids, _work(_code("x", "a", grade_id="basics.lambert")))


def test_check_cell_ids() -> None:
    with pytest.raises(labkit.AssignError, match=r"cell 1 \(id sol.*duplicate cell id 'sol'"):
        _all(stages.check_cell_ids, _work(SOLUTION, _code("x = 1", "sol")))


def test_check_markers() -> None:
    with pytest.raises(labkit.AssignError, match="outside a solution cell"):
        _all(stages.check_markers, _work(_code("### BEGIN SOLUTION\n### END SOLUTION", "a")))
    _all(stages.check_markers, _work(SOLUTION, CHECK, HIDDEN))


def test_drop_hidden_tests_keeps_them_in_the_manifest_only() -> None:
    work = _all(stages.write_stubs, _work(SOLUTION, CHECK, HIDDEN))
    _all(stages.drop_hidden_tests, work)
    assert work.copy[2] is None and work.exercises["basics.lambert"]["hidden"]["cases"] == 1
    assert "only 1 hidden case(s)" in work.warnings[0]
    early = _work(HIDDEN, SOLUTION)
    with pytest.raises(labkit.AssignError, match="no solution cell of that exercise comes "
                                                 "before it"):
        _all(stages.drop_hidden_tests, early)
    wrong = _code(HIDDEN.source, "hid", grade_id="basics-lambert-hidden", grade=True,
                  locked=True, points=5)
    work = _all(stages.write_stubs, _work(SOLUTION, wrong))
    with pytest.raises(labkit.AssignError, match=r"cell 1 .*nbgrader points 5 differ from the "
                                                 r"exercise's points 2 \(field nbgrader\.points; "
                                                 r"the exercise is declared in labkit/grading/"
                                                 r"exercises/basics\.py\)"):
        _all(stages.drop_hidden_tests, work)


def test_clear_outputs() -> None:
    work = _all(stages.clear_outputs, _work(SOLUTION))
    assert work.copy[0].outputs == [] and work.copy[0].execution_count is None
    assert SOLUTION.outputs  # the master is left as it was


def test_write_stubs() -> None:
    work = _all(stages.write_stubs, _work(SOLUTION))
    assert 'raise NotImplementedError("write lambert here")' in work.copy[0].source
    assert work.copy[0].metadata["deletable"] is False
    assert work.exercises["basics.lambert"]["points"] == 2.0
    with pytest.raises(labkit.AssignError, match="not a known exercise"):
        _all(stages.write_stubs, _work(_code(SOLUTION.source, "s", grade_id="basics-nope",
                                             solution=True)))


def test_lock_cells() -> None:
    work = _all(stages.write_stubs, _work(SOLUTION, CHECK))
    _all(stages.lock_cells, work)
    (locked,) = work.locked
    assert locked["exercise"] == "basics.lambert" and len(locked["sha256"]) == 64
    assert work.copy[1].metadata["editable"] is False


def test_note_missing_hidden_and_the_whole_run() -> None:
    work = stages.run_stages(_work(SOLUTION, CHECK))
    assert any("has no hidden-tests cell" in w for w in work.warnings)
    work = stages.run_stages(_work(SOLUTION, CHECK, HIDDEN))
    assert [c is None for c in work.copy] == [False, False, True]


def test_a_shader_cell_must_begin_with_the_declared_signature() -> None:
    cell = _code('mirror_glsl = """\nvec3 mirror(vec3 P, vec3 N)\n{\n  ### BEGIN SOLUTION\n'
                 '  return N;\n  ### END SOLUTION\n}\n"""', "m", grade_id="envmap-mirror_glsl",
                 solution=True)
    with pytest.raises(labkit.AssignError, match=r"cell 0 .*must begin with the declared "
                                                 r"signature 'vec3 mirror\(vec3 P, vec3 N, "
                                                 r"vec3 eye\)' \(field glsl\.signature"):
        _all(stages.write_stubs, _work(cell))
