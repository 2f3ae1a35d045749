"""``labkit new-exercise`` (labkit/grading/scaffold.py): the declaration and the cells
it writes are ones ``labkit assign`` accepts."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from labkit.cli import main as cli_main
from labkit.grading.registry import all_exercises

pytestmark = pytest.mark.render


def test_new_exercise_writes_a_declaration_and_cells_assign_accepts(tmp_path: Path) -> None:
    course = tmp_path / "mycourse"
    notebook = course / "notebooks" / "week1.ipynb"
    assert cli_main(["new-exercise", "week1.clamp", "--notebook", str(notebook),
                     "--points", "3"]) == 0
    assert cli_main(["new-exercise", "week1.tint_glsl", "--notebook", str(notebook),
                     "--glsl"]) == 0
    assert cli_main(["new-exercise", "week1.clamp", "--notebook", str(notebook)]) == 2
    found = all_exercises(course)
    assert found["week1.clamp"].points == 3.0 and found["week1.tint_glsl"].glsl is not None
    nb = json.loads(notebook.read_text())
    hidden = [c for c in nb["cells"] if c["metadata"].get("nbgrader", {}).get("grade")]
    assert [c["metadata"]["nbgrader"]["points"] for c in hidden] == [3.0, 1.0]
    from labkit.grading.assign import assign

    manifest = assign(course / "notebooks", tmp_path / "out")
    assert manifest["notebooks"][0]["total_points"] == 4.0
