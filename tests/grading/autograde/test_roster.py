"""Students: which student a submission belongs to, and a roster's errors by row."""

from __future__ import annotations

from pathlib import Path

import pytest

from labkit.grading.autograde.roster import RosterError, read_roster, student_of


def test_students_from_paths(tmp_path: Path) -> None:
    lab = {"01_environment_maps"}
    nb = tmp_path / "submitted" / "alice" / "ps1" / "x.ipynb"
    nb.parent.mkdir(parents=True)
    nb.touch()
    assert student_of(nb, "alice/ps1/x.ipynb", notebooks=lab)[0] == "alice"
    (nb.parent / "timestamp.txt").write_text("2025-03-01 10:00:00.000000 UTC")
    assert student_of(nb, "x.ipynb", notebooks={"x"})[0] == "alice"  # graded alone
    erin = tmp_path / "erin" / "01_environment_maps.ipynb"
    erin.parent.mkdir()
    erin.touch()
    assert student_of(erin, "01_environment_maps.ipynb", notebooks=lab) == ("erin", "path")
    bob = tmp_path / "bob.ipynb"
    assert student_of(bob, "bob.ipynb", notebooks=lab) == ("bob", "file name")
    meta = {"users": [{"email": "c@x", "sid": "c17", "name": "C"}]}
    assert student_of(bob, "bob.ipynb", meta=meta) == ("c17", "gradescope")


def test_roster_errors_name_the_row(tmp_path: Path) -> None:
    path = tmp_path / "roster.csv"
    path.write_text("name,email\nA,a@x\n")
    with pytest.raises(RosterError, match="'id'"):
        read_roster(path)
    path.write_text("id,name\na,A\na,B\n")
    with pytest.raises(RosterError, match=r"row 3.*already on row 2"):
        read_roster(path)
    path.write_text("id,extension\na,soon\n")
    with pytest.raises(RosterError, match=r"row 2 .a.*extension must be"):
        read_roster(path)
