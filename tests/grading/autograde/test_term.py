"""The instructor's term: a class of 20 with a roster through assign, grade and regrade.

Students by id, deadlines, regrades and honest exits; the class is graded once
(tests/grading/autograde/term_class.py), its gradebook and feedback tested beside
(test_gradebook.py, test_handout.py).
"""

from __future__ import annotations

import json
import shutil
from datetime import timedelta
from pathlib import Path

import pytest
from term_class import (
    CLASS,
    CORRECT,
    DEADLINE,
    MASTERS,
    POLICY,
    UNCLAMPED,
    grade_cli,
    read_csv,
    read_record,
    write_notebook,
)

from labkit.cli import main as cli_main


def test_one_bundle_per_assignment(term: dict) -> None:
    assert sorted(p.name for p in (term["root"] / "dist").iterdir()) == ["fixture"]
    assert sorted(p.name for p in term["bundle"].iterdir()) == ["autograder", "student"]


def test_results_folders_are_the_students_ids(term: dict) -> None:
    assert term["first"] == 0 and term["again"] == 0
    folders = sorted(p.parent.name for p in term["results"].glob("*/grade.json"))
    assert folders == sorted(CLASS)  # 19 students, s20 submitted nothing
    assert all(read_record(term, who)["student"] == who for who in CLASS)
    assert read_record(term, "s03")["student_source"] == "given"
    assert read_record(term, "s04")["student_source"] == "roster"


def test_a_regrade_replaces_the_students_rows(term: dict) -> None:
    assert term["before"]["score"] == 0.0
    assert read_record(term, "s03")["score"] == 2.0
    rows = read_csv(term["results"] / "grades.csv")
    header, body = rows[0], rows[1:]
    assert header[0] == "student"
    per_student = {who: sum(r[0] == who for r in body) for who in CLASS}
    assert set(per_student.values()) == {1}  # one exercise: one row each, none twice
    summary = json.loads((term["results"] / "summary.json").read_text("utf-8"))
    assert summary["submissions"]["total"] == 19


def test_lateness_is_kept_apart_from_the_raw_points(term: dict) -> None:
    on_time, extended = read_record(term, "s01")["late"], read_record(term, "s05")["late"]
    assert on_time["late_seconds"] == 0 and on_time["penalty"] == 0
    assert extended["extension"] == "2d" and extended["penalty"] == 0
    assert extended["source"] == "file time"
    s06, s07 = read_record(term, "s06"), read_record(term, "s07")
    assert s06["score"] == 2.0 and s06["late"]["penalty"] == pytest.approx(0.2)
    assert s06["late"]["penalty_points"] == pytest.approx(0.4)
    assert s07["late"]["penalty"] == pytest.approx(0.3)
    assert s07["late"]["penalty_points"] == pytest.approx(0.3 * s07["score"])




def test_a_cut_off_notebook_exits_1_and_says_what_to_do(term: dict, tmp_path: Path) -> None:
    broken = tmp_path / "s09" / "fixture.ipynb"
    broken.parent.mkdir()
    text = json.dumps(term["student"], indent=1)
    broken.write_text(text[: len(text) // 2], encoding="utf-8")
    status = cli_main(["grade", str(term["bundle"] / "autograder"), str(broken.parent),
                       "--out", str(tmp_path / "results"), "--quiet"])
    assert status == 1
    (row,) = read_csv(tmp_path / "results" / "grades.csv")[1:]
    assert row[0] == "s09" and "cut off at line" in row[6]
    assert "ask the student for a new upload" in row[6]


def test_assign_refuses_a_work_tree_that_does_not_ignore_it(tmp_path: Path,
                                                             capsys: pytest.CaptureFixture
                                                             ) -> None:
    if shutil.which("git") is None:
        pytest.skip("git is not installed")
    import subprocess

    subprocess.run(["git", "init", "-q", str(tmp_path)], check=True)
    assert cli_main(["assign", "--quiet", str(MASTERS), str(tmp_path / "dist")]) == 1
    assert "'/dist/'" in capsys.readouterr().err
    assert not (tmp_path / "dist" / "fixture").exists()
    (tmp_path / ".gitignore").write_text("/dist/\n")
    assert cli_main(["assign", "--quiet", str(MASTERS), str(tmp_path / "dist")]) == 0
    assert (tmp_path / "dist" / "fixture" / "autograder" / "manifest.json").is_file()


def test_the_repository_ignores_the_readmes_folders() -> None:
    from labkit.grading.bundles import check_ignored

    root = Path(__file__).resolve().parents[3]
    if not (root / ".git").exists():
        pytest.skip("not a git checkout")
    for folder in ("dist/01_environment_maps/autograder", "results", "submissions",
                   "feedback"):
        check_ignored(root / folder)  # raises when git would commit it


def test_grade_misuse_is_exit_2(term: dict, capsys: pytest.CaptureFixture) -> None:
    auto = str(term["bundle"] / "autograder")
    assert cli_main(["grade", auto, str(term["subs"]), "--out", "/nonexistent/x",
                     "--student", "s01", "--quiet"]) == 2
    assert "--student names the student of one submission" in capsys.readouterr().err
    assert cli_main(["grade", auto, str(term["subs"] / "s01"), "--out", "/nonexistent/x",
                     "--late-penalty", POLICY, "--quiet"]) == 2
    assert "--late-penalty needs --deadline" in capsys.readouterr().err


def test_regrading_one_student_alone_without_a_roster(term: dict, tmp_path: Path) -> None:
    subs = tmp_path / "submissions"
    for who in ("erin", "frank", "gina"):
        write_notebook(subs, who, term["student"], CORRECT, timedelta(hours=-1))
    auto, out = str(term["bundle"] / "autograder"), str(tmp_path / "results")
    assert cli_main(["grade", auto, str(subs), "--out", out, "--quiet"]) == 0
    write_notebook(subs, "erin", term["student"], UNCLAMPED, timedelta(hours=1))
    assert cli_main(["grade", auto, str(subs / "erin"), "--out", out, "--quiet",
                     "--force"]) == 0
    records = [json.loads(p.read_text("utf-8")) for p in Path(out).glob("*/grade.json")]
    assert sorted(r["student"] for r in records) == ["erin", "frank", "gina"]
    summary = json.loads((Path(out) / "summary.json").read_text("utf-8"))
    assert summary["submissions"]["total"] == 3
    rows = read_csv(Path(out) / "grades.csv")[1:]
    assert sorted(r[0] for r in rows) == ["erin", "frank", "gina"]
    erin = next(r for r in records if r["student"] == "erin")
    assert erin["score"] < 2.0  # the new file's grade replaced the old one


def test_gradescope_metadata_and_nbgrader_timestamps(term: dict, tmp_path: Path) -> None:
    """The student and the submission time from Gradescope's submission_metadata.json and
    from nbgrader's timestamp.txt, both beating the file's own time."""
    gradescope = tmp_path / "gs"
    write_notebook(gradescope / "submission", "x", term["student"], CORRECT, timedelta(days=9))
    (gradescope / "submission_metadata.json").write_text(json.dumps({
        "created_at": (DEADLINE + timedelta(hours=30)).isoformat(),
        "users": [{"email": "gs@uni.example", "name": "G S", "sid": "g42"}]}))
    nbgrader = tmp_path / "submitted"
    write_notebook(nbgrader / "nina", "ps1", term["student"], CORRECT, timedelta(days=9))
    (nbgrader / "nina" / "ps1" / "timestamp.txt").write_text(
        "2025-03-01 22:00:00.000000 UTC\n")
    out = tmp_path / "results"
    assert grade_cli(str(term["bundle"] / "autograder"), str(gradescope / "submission"),
                  str(nbgrader), "--out", str(out)) == 0
    g42, nina = (json.loads((out / f / "grade.json").read_text("utf-8"))
                 for f in ("g42", "nina+ps1+fixture"))
    assert (g42["student"], g42["student_source"]) == ("g42", "gradescope")
    assert g42["late"]["source"] == "submission_metadata.json"
    assert g42["late"]["penalty"] == pytest.approx(0.2)  # 30 h: two started days
    assert (nina["student"], nina["late"]["source"]) == ("nina", "timestamp.txt")
    assert nina["late"]["late_seconds"] == 0


def test_a_results_folder_holds_one_assignment(term: dict, tmp_path: Path,
                                               capsys: pytest.CaptureFixture) -> None:
    other = tmp_path / "masters" / "fixture_two.ipynb"
    other.parent.mkdir()
    shutil.copy(MASTERS / "fixture.ipynb", other)
    assert cli_main(["assign", "--quiet", str(other.parent), str(tmp_path / "dist")]) == 0
    copy = json.loads((tmp_path / "dist" / "fixture_two" / "student" / "fixture_two.ipynb"
                       ).read_text("utf-8"))
    subs = tmp_path / "two"
    write_notebook(subs, "s01", copy, CORRECT, timedelta(hours=-1))
    (subs / "s01" / "fixture.ipynb").rename(subs / "s01" / "fixture_two.ipynb")
    status = cli_main(["grade", str(tmp_path / "dist" / "fixture_two" / "autograder"),
                       str(subs), "--out", str(term["results"]), "--roster",
                       str(term["roster"]), "--quiet"])
    assert status == 2
    assert "already holds the grades of fixture" in capsys.readouterr().err
    assert read_record(term, "s01")["notebook"] == "fixture"  # untouched
