"""The instructor's term: a class of 20 with a roster through assign, grade, regrade,
gradebook (each LMS layout) and feedback; students by id, deadlines, honest exits."""

from __future__ import annotations

import csv
import json
import os
import shutil
from datetime import datetime, timedelta, timezone
from pathlib import Path

import pytest
from samples import submission

from labkit.cli import main as cli_main

MASTERS = Path(__file__).parents[2] / "golden" / "masters"
HIDDEN_INPUT_TEXTS = ("np.tile", "-0.6", "0.6, 0.0, 0.8", "BEGIN HIDDEN")
_HEAD = "def lambert(N, L):\n    N = np.asarray(N, float)\n    L = np.asarray(L, float)\n"
CORRECT = _HEAD + "    return np.maximum((N * L).sum(-1), 0.0)\n"
UNCLAMPED = _HEAD + "    return (N * L).sum(-1)\n"
DEADLINE = datetime(2025, 3, 1, 23, 59, tzinfo=timezone.utc)
POLICY = "10%/day,max=3d"
#: id -> (answer, submitted this long after the deadline); None: the stub; s20 submits
#: nothing; s05 has a two-day extension; s06 is 1.5 days late (two started days: 20 %),
#: s07 five days (counted as three: 30 %); s03 hands in the stub, then a fixed notebook.
CLASS = {f"s{n:02d}": ((CORRECT if n % 3 else UNCLAMPED) if n not in (3, 11) else None,
                       timedelta(hours=-2)) for n in range(1, 20)}
CLASS["s05"] = (CORRECT, timedelta(days=1))
CLASS["s06"] = (CORRECT, timedelta(days=1, hours=12))
CLASS["s07"] = (UNCLAMPED, timedelta(days=5))


def _roster(path: Path) -> Path:
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f)
        writer.writerow(["id", "name", "email", "extension", "section", "canvas_id"])
        for n in range(1, 21):
            writer.writerow([f"s{n:02d}", f"Ada{n} Student{n}", f"s{n:02d}@uni.example",
                             "2d" if n == 5 else "", "A" if n % 2 else "B", str(1000 + n)])
    return path


def _write(subs: Path, who: str, student: dict, answer: str | None, delay: timedelta) -> None:
    folder = subs / who
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "fixture.ipynb"
    sources = {"basics.lambert": answer} if answer else {}
    path.write_text(json.dumps(submission(student, sources)), encoding="utf-8")
    stamp = (DEADLINE + delay).timestamp()
    os.utime(path, (stamp, stamp))


def _grade(*args: str) -> int:
    return cli_main(["grade", *args, "--quiet", "--jobs", "2", "--timeout", "5",
                     "--deadline", DEADLINE.isoformat(), "--late-penalty", POLICY])


def _csv(path: Path) -> list[list[str]]:
    with open(path, newline="", encoding="utf-8-sig") as f:
        return list(csv.reader(f))


@pytest.fixture(scope="module")
def term(tmp_path_factory: pytest.TempPathFactory) -> dict:
    root = tmp_path_factory.mktemp("term")
    assert cli_main(["assign", "--quiet", str(MASTERS), str(root / "dist")]) == 0
    bundle = root / "dist" / "fixture"
    student = json.loads((bundle / "student" / "fixture.ipynb").read_text("utf-8"))
    roster = _roster(root / "roster.csv")
    subs = root / "submissions"
    for who, (answer, delay) in CLASS.items():
        _write(subs, who, student, answer, delay)
    results = root / "results"
    first = _grade(str(bundle / "autograder"), str(subs), "--out", str(results),
                   "--roster", str(roster))
    before = json.loads((results / "s03" / "grade.json").read_text("utf-8"))
    _write(subs, "s03", student, CORRECT, timedelta(hours=-1))  # the regrade
    again = _grade(str(bundle / "autograder"), str(subs / "s03"), "--out", str(results),
                   "--roster", str(roster), "--student", "s03")
    books = {}
    for layout in ("canvas", "moodle", "csv"):
        out = root / f"gradebook-{layout}.csv"
        assert cli_main(["gradebook", str(results), "--roster", str(roster), "--format",
                         layout, "--out", str(out)]) == 0
        books[layout] = _csv(out)
    assert cli_main(["feedback", str(results), str(root / "feedback"), "--roster",
                     str(roster)]) == 0
    return {"root": root, "results": results, "first": first, "again": again, "books": books,
            "before": before, "bundle": bundle, "roster": roster, "subs": subs,
            "student": student}


def _record(term: dict, who: str) -> dict:
    return json.loads((term["results"] / who / "grade.json").read_text("utf-8"))


def test_one_bundle_per_assignment(term: dict) -> None:
    assert sorted(p.name for p in (term["root"] / "dist").iterdir()) == ["fixture"]
    assert sorted(p.name for p in term["bundle"].iterdir()) == ["autograder", "student"]


def test_results_folders_are_the_students_ids(term: dict) -> None:
    assert term["first"] == 0 and term["again"] == 0
    folders = sorted(p.parent.name for p in term["results"].glob("*/grade.json"))
    assert folders == sorted(CLASS)  # 19 students, s20 submitted nothing
    assert all(_record(term, who)["student"] == who for who in CLASS)
    assert _record(term, "s03")["student_source"] == "given"
    assert _record(term, "s04")["student_source"] == "roster"


def test_a_regrade_replaces_the_students_rows(term: dict) -> None:
    assert term["before"]["score"] == 0.0
    assert _record(term, "s03")["score"] == 2.0
    rows = _csv(term["results"] / "grades.csv")
    header, body = rows[0], rows[1:]
    assert header[0] == "student"
    per_student = {who: sum(r[0] == who for r in body) for who in CLASS}
    assert set(per_student.values()) == {1}  # one exercise: one row each, none twice
    summary = json.loads((term["results"] / "summary.json").read_text("utf-8"))
    assert summary["submissions"]["total"] == 19


def test_lateness_is_kept_apart_from_the_raw_points(term: dict) -> None:
    on_time, extended = _record(term, "s01")["late"], _record(term, "s05")["late"]
    assert on_time["late_seconds"] == 0 and on_time["penalty"] == 0
    assert extended["extension"] == "2d" and extended["penalty"] == 0
    assert extended["source"] == "file time"
    s06, s07 = _record(term, "s06"), _record(term, "s07")
    assert s06["score"] == 2.0 and s06["late"]["penalty"] == pytest.approx(0.2)
    assert s06["late"]["penalty_points"] == pytest.approx(0.4)
    assert s07["late"]["penalty"] == pytest.approx(0.3)
    assert s07["late"]["penalty_points"] == pytest.approx(0.3 * s07["score"])


def _expected(term: dict) -> dict[str, float]:
    points = {}
    for who in CLASS:
        record = _record(term, who)
        points[who] = round(record["score"] - record["late"]["penalty_points"], 4)
    points["s20"] = 0.0
    return points


def test_canvas_gradebook_layout(term: dict) -> None:
    book = term["books"]["canvas"]
    assert book[0] == ["Student", "ID", "SIS User ID", "SIS Login ID", "Section", "fixture",
                       "Final Points"]
    assert book[1] == ["Points Possible", "", "", "", "", "2", "2"]
    rows = book[2:]
    assert [r[2] for r in rows] == [f"s{n:02d}" for n in range(1, 21)]  # roster order
    assert rows[0][:5] == ["Student1, Ada1", "1001", "s01", "s01@uni.example", "A"]
    expected = _expected(term)
    for row in rows:
        assert float(row[5]) == pytest.approx(expected[row[2]]) == pytest.approx(float(row[6]))
    assert {r[2]: r[5] for r in rows}["s06"] == "1.6"


def test_moodle_gradebook_layout(term: dict) -> None:
    book = term["books"]["moodle"]
    assert book[0] == ["First name", "Last name", "ID number", "Email address",
                       "Assignment: fixture (Real)", "Course total (Real)"]
    assert len(book) == 21
    expected = _expected(term)
    for row in book[1:]:
        assert float(row[4]) == pytest.approx(expected[row[2]]) == pytest.approx(float(row[5]))
    assert book[20][:4] == ["Ada20", "Student20", "s20", "s20@uni.example"]


def test_csv_gradebook_keeps_raw_penalty_and_notes(term: dict) -> None:
    book = term["books"]["csv"]
    assert book[0] == ["id", "name", "email", "fixture", "fixture raw", "fixture late penalty",
                       "fixture note", "total", "max total"]
    rows = {r[0]: r for r in book[1:]}
    assert len(rows) == 20
    assert rows["s20"][3:7] == ["0", "0", "0", "missing"]
    assert rows["s06"][3:6] == ["1.6", "2", "0.4"] and "late" in rows["s06"][6]
    assert rows["s05"][6] == ""  # the extension covers it
    assert rows["s03"][3] == "2"  # the regrade counts
    assert all(r[8] == "2" for r in rows.values())


def test_feedback_one_file_per_student(term: dict) -> None:
    out = term["root"] / "feedback"
    assert sorted(p.name for p in out.glob("*.html")) == sorted(f"{w}.html" for w in CLASS)
    index = _csv(out / "index.csv")
    assert index[0] == ["id", "name", "email", "file", "points", "max_points"]
    assert len(index) == 20
    page = (out / "s06.html").read_text("utf-8")
    assert "penalty" in page and "1.6" in page
    for path in out.glob("*.html"):
        text = path.read_text("utf-8")
        assert "<script src" not in text and "http://" not in text and "https://" not in text
        for hidden in HIDDEN_INPUT_TEXTS:
            assert hidden not in text, (path.name, hidden)
        others = {f"Ada{n} " for n in range(1, 21)} - {f"Ada{int(path.stem[1:])} "}
        assert not any(other in text for other in others)


def test_a_cut_off_notebook_exits_1_and_says_what_to_do(term: dict, tmp_path: Path) -> None:
    broken = tmp_path / "s09" / "fixture.ipynb"
    broken.parent.mkdir()
    text = json.dumps(term["student"], indent=1)
    broken.write_text(text[: len(text) // 2], encoding="utf-8")
    status = cli_main(["grade", str(term["bundle"] / "autograder"), str(broken.parent),
                       "--out", str(tmp_path / "results"), "--quiet"])
    assert status == 1
    (row,) = _csv(tmp_path / "results" / "grades.csv")[1:]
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
        _write(subs, who, term["student"], CORRECT, timedelta(hours=-1))
    auto, out = str(term["bundle"] / "autograder"), str(tmp_path / "results")
    assert cli_main(["grade", auto, str(subs), "--out", out, "--quiet"]) == 0
    _write(subs, "erin", term["student"], UNCLAMPED, timedelta(hours=1))
    assert cli_main(["grade", auto, str(subs / "erin"), "--out", out, "--quiet",
                     "--force"]) == 0
    records = [json.loads(p.read_text("utf-8")) for p in Path(out).glob("*/grade.json")]
    assert sorted(r["student"] for r in records) == ["erin", "frank", "gina"]
    summary = json.loads((Path(out) / "summary.json").read_text("utf-8"))
    assert summary["submissions"]["total"] == 3
    rows = _csv(Path(out) / "grades.csv")[1:]
    assert sorted(r[0] for r in rows) == ["erin", "frank", "gina"]
    erin = next(r for r in records if r["student"] == "erin")
    assert erin["score"] < 2.0  # the new file's grade replaced the old one


def test_gradescope_metadata_and_nbgrader_timestamps(term: dict, tmp_path: Path) -> None:
    """The student and the submission time from Gradescope's submission_metadata.json and
    from nbgrader's timestamp.txt, both beating the file's own time."""
    gradescope = tmp_path / "gs"
    _write(gradescope / "submission", "x", term["student"], CORRECT, timedelta(days=9))
    (gradescope / "submission_metadata.json").write_text(json.dumps({
        "created_at": (DEADLINE + timedelta(hours=30)).isoformat(),
        "users": [{"email": "gs@uni.example", "name": "G S", "sid": "g42"}]}))
    nbgrader = tmp_path / "submitted"
    _write(nbgrader / "nina", "ps1", term["student"], CORRECT, timedelta(days=9))
    (nbgrader / "nina" / "ps1" / "timestamp.txt").write_text(
        "2025-03-01 22:00:00.000000 UTC\n")
    out = tmp_path / "results"
    assert _grade(str(term["bundle"] / "autograder"), str(gradescope / "submission"),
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
    _write(subs, "s01", copy, CORRECT, timedelta(hours=-1))
    (subs / "s01" / "fixture.ipynb").rename(subs / "s01" / "fixture_two.ipynb")
    status = cli_main(["grade", str(tmp_path / "dist" / "fixture_two" / "autograder"),
                       str(subs), "--out", str(term["results"]), "--roster",
                       str(term["roster"]), "--quiet"])
    assert status == 2
    assert "already holds the grades of fixture" in capsys.readouterr().err
    assert _record(term, "s01")["notebook"] == "fixture"  # untouched
