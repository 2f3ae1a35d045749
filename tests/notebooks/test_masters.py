"""The master notebooks as files: no outputs in git, the course's conventions."""

from __future__ import annotations

import subprocess
from pathlib import Path

import nbformat
import pytest

from labkit.grading import all_exercises
from labkit.grading.notebook import split_grade_id
from labkit.lectures import NOTEBOOKS as LECTURE_NOTEBOOKS

ROOT = Path(__file__).resolve().parents[2]
# labkit/lectures.py is the one list: a notebook missing from notebooks/ fails its tests.
NOTEBOOKS = sorted(ROOT / "notebooks" / f"{name}.ipynb" for name in LECTURE_NOTEBOOKS.values())


def _tracked(path: Path) -> bool:
    done = subprocess.run(["git", "ls-files", "--error-unmatch", str(path)], cwd=ROOT,
                          capture_output=True)
    return done.returncode == 0


def test_there_are_notebooks() -> None:
    assert any(p.name == "00_getting_started.ipynb" for p in NOTEBOOKS)
    missing = [p.name for p in NOTEBOOKS if not p.exists()]
    assert not missing, f"notebooks/ lacks {missing}, which labkit/lectures.py lists"
    unlisted = sorted({p.name for p in (ROOT / "notebooks").glob("*.ipynb")}
                      - {p.name for p in NOTEBOOKS})
    assert not unlisted, f"notebooks/ holds {unlisted}, which labkit/lectures.py does not list"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_is_valid_and_carries_no_outputs(path: Path) -> None:
    nb = nbformat.read(path, as_version=4)
    nbformat.validate(nb)
    dirty = [i for i, c in enumerate(nb.cells) if c.cell_type == "code"
             and (c.outputs or c.execution_count is not None)]
    assert not dirty, f"{path.name}: cells {dirty} carry outputs; clear them before committing"


def test_notebooks_in_git_carry_no_outputs() -> None:
    tracked = [p for p in NOTEBOOKS if _tracked(p)]
    assert tracked, "no notebook is tracked by git"
    for path in tracked:
        blob = subprocess.run(["git", "show", f"HEAD:{path.relative_to(ROOT)}"], cwd=ROOT,
                              capture_output=True, text=True)
        if blob.returncode:  # added but not committed yet
            continue
        nb = nbformat.reads(blob.stdout, as_version=4)
        assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code"), path.name


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_opens_with_what_you_will_do_learn_need(path: Path) -> None:
    first = nbformat.read(path, as_version=4).cells[0]
    assert first.cell_type == "markdown"
    for heading in ("What you'll do", "What you'll learn", "What you'll need"):
        assert heading in first.source, f"{path.name}: first cell lacks {heading!r}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_solution_cells_name_known_exercises_and_are_checked(path: Path) -> None:
    nb = nbformat.read(path, as_version=4)
    known = all_exercises()
    sources = "\n".join(c.source for c in nb.cells)
    for cell in nb.cells:
        meta = cell.metadata.get("nbgrader", {})
        if not meta.get("solution"):
            continue
        exercise_id, part = split_grade_id(meta["grade_id"])
        assert exercise_id in known and not part, (
            f"{path.name}: solution cell {meta['grade_id']!r} is no exercise")
        function = known[exercise_id].function
        glsl = known[exercise_id].glsl is not None  # a shader exercise's cell is a string
        assert (f'{function} = """\n' if glsl else f"def {function}(") in cell.source
        assert "### BEGIN SOLUTION" in cell.source and "### END SOLUTION" in cell.source
        assert f'labkit.check("{exercise_id}", {function})' in sources
