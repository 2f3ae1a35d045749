"""The class report: summary.json's counts for a class with known mistakes, the page's
parts, ``labkit report``, several runs into one folder, and bad or partial inputs."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from grading_class import EXPECTED, HIDDEN_INPUT_TEXTS, INVALID, LIMITS
from samples import synthetic_results

from labkit.cli import main as cli_main
from labkit.grading.autograde import grade
from labkit.grading.autograde.report import write_report
from labkit.grading.autograde.report_data import ReportError


def _summary(folder: Path) -> dict:
    return json.loads((folder / "summary.json").read_text(encoding="utf-8"))


def _exercises(summary: dict) -> dict[str, dict]:
    return {e["id"]: e for e in summary["exercises"]}


def _copy(graded_class: dict, tmp_path: Path) -> Path:
    copy = tmp_path / "results"
    shutil.copytree(graded_class["results"], copy)
    return copy


def test_grade_writes_the_report(graded_class: dict) -> None:
    results = graded_class["results"]
    assert graded_class["stats"].report == results / "report.html"
    assert (results / "report.html").stat().st_size > 10_000
    assert _summary(results)["format"] == "labkit-class-summary/2"


def test_summary_counts_the_known_mistakes(graded_class: dict) -> None:
    summary = _summary(graded_class["results"])
    assert summary["submissions"] == {"total": 60, "graded": 57, "ungradable": 3}
    exercises = _exercises(summary)
    assert list(exercises) == ["basics.lambert", "envmap.reflect"]
    for exercise_id, expected in EXPECTED.items():
        exercise = exercises[exercise_id]
        assert exercise["submissions"] == 57 and exercise["max_points"] == 2.0
        counts = {k: v for k, v in exercise["outcomes"].items() if v}
        assert counts == expected["outcomes"], exercise_id
        assert sum(exercise["shares"].values()) == pytest.approx(1.0)
        cases = {c["name"]: (c["passed"], c["ran"]) for c in exercise["cases"]}
        assert len(cases) == 7 and [c["hidden"] for c in exercise["cases"]] == [False] * 4 + \
            [True] * 3
        for name, passed_ran in expected["cases"].items():
            assert cases[name] == passed_ran, (exercise_id, name)
        failures = {f["pattern"]: f["students"] for f in exercise["failures"]}
        for pattern, students in expected["failures"].items():
            assert failures.get(pattern) == students, (exercise_id, pattern, failures)
        # run times are recorded to 0.1 s (a timing side channel): a fast exercise reads
        # 0.0, and a median just under the limit reads as the limit
        assert 0 <= exercise["median_seconds"] <= LIMITS.timeout
        assert exercise["timed_runs"] > 0
        assert sum(count for _, count in exercise["points"]["counts"]) == 57


def test_failures_are_grouped_with_numbers_normalised(graded_class: dict) -> None:
    exercises = _exercises(_summary(graded_class["results"]))
    lambert = {f["pattern"]: f for f in exercises["basics.lambert"]["failures"]}
    unclamped = lambert["largest difference # (tolerance #)"]
    assert unclamped["cases"] == ["light behind the surface"]
    assert unclamped["message"] == "largest difference 1 (tolerance 1e-06)"
    assert lambert["wrong value"]["cases"] == ["hidden case 2"]
    assert unclamped["example"]["feedback"].endswith("/feedback.html")
    example = graded_class["results"] / unclamped["example"]["feedback"]
    assert "largest difference" in example.read_text(encoding="utf-8")
    (missing,) = [f for f in exercises["envmap.reflect"]["failures"]
                  if f["pattern"].startswith("no cell defines reflect()")]
    assert missing["students"] == 7 and missing["cases"] == []


def test_students_table_puts_the_ungradable_first(graded_class: dict) -> None:
    students = _summary(graded_class["results"])["students"]
    assert len(students) == 60
    first = {s["submission"]: s["ungradable"] for s in students[:3]}
    assert sorted(first) == sorted(INVALID)
    assert first["empty.ipynb"] == "the file is empty"
    assert "invalid JSON" in first["broken_json.ipynb"]
    assert "julia" in first["julia.ipynb"]
    assert all(s["ungradable"] is None for s in students[3:])
    assert sum(s["points"] == 4.0 for s in students) == 18
    for student in students:
        assert (graded_class["results"] / student["feedback"]).is_file()


def test_the_run_is_recorded(graded_class: dict) -> None:
    (run,) = _summary(graded_class["results"])["runs"]
    assert run["graded"] == 60 and run["skipped"] == 0 and run["workers"] == 2
    assert "rlimits" in run["sandbox"] and run["labkit"]
    assert run["limits"] == {"timeout": LIMITS.timeout, "memory_mb": LIMITS.memory_mb,
                             "disk_mb": LIMITS.disk_mb}
    assert 0 < run["seconds"] < 300 and run["started_at"].endswith("Z")


def test_the_page_has_every_part(graded_class: dict) -> None:
    page = (graded_class["results"] / "report.html").read_text(encoding="utf-8")
    for part in ("What is missing", "envmap.reflect: missing from 7 notebook(s)",
                 "basics.lambert", "hidden case 3", "largest difference 1 (",
                 "not graded: the file is empty", "Grading runs", "rlimits",
                 "median run time", "Content-Security-Policy"):
        assert part in page, part
    assert page.count("<img src='data:image/png;base64,") == 3  # 2 exercises, 1 notebook
    assert "http://" not in page and "https://" not in page


def test_report_shows_hidden_inputs_only_in_their_column(graded_class: dict) -> None:
    results = graded_class["results"]
    summary = (results / "summary.json").read_text(encoding="utf-8")
    page = (results / "report.html").read_text(encoding="utf-8")
    # the instructor's page shows each hidden case's input from the bundle, in its column
    shown = re.findall(r"<td class='hidden-input'><code>(.*?)</code></td>", page, re.DOTALL)
    assert any("0.6, -0.8" in cell for cell in shown)
    assert "[0., 0., 1.]" in page or "[0.0, 0.0, 1.0]" in page
    elsewhere = re.sub(r"<td class='hidden-input'><code>.*?</code></td>", "", page,
                       flags=re.DOTALL)
    for name, text in (("report.html", elsewhere), ("summary.json", summary)):
        for hidden in HIDDEN_INPUT_TEXTS:
            assert hidden not in text, (name, hidden)
    # the raising students echo their inputs: public ones may show, hidden ones may not
    page = (results / "report.html").read_text(encoding="utf-8")
    assert "raised ValueError: echo" in page
    assert "<code>raised an exception</code>" in page


def test_a_hidden_exception_type_never_reaches_the_report(tmp_path: Path) -> None:
    """The type name of what a hidden case raised is the student's text: it is dropped."""
    results = synthetic_results(tmp_path / "r", 5, seed=1)
    record_path = next(results.glob("*/grade.json"))
    record = json.loads(record_path.read_text())
    record["invalid"] = None
    record["exercises"] = [{"exercise": "lecture0.exercise0", "status": "error", "points": 0,
                            "max_points": 2, "seconds": 0.1, "message": "", "cases": [
                                {"name": "hidden case 1", "hidden": True, "status": "error",
                                 "message": "raised INPUT_0.1234: (an older labkit kept "
                                            "the type name)"}]}]
    record_path.write_text(json.dumps(record))
    write_report(results)
    for name in ("report.html", "summary.json"):
        assert "INPUT_" not in (results / name).read_text(encoding="utf-8")


def test_student_text_is_escaped(tmp_path: Path) -> None:
    """A file name or a public case's message written as markup stays text."""
    results = synthetic_results(tmp_path / "r", 5, seed=1)
    record_path = sorted(results.glob("*/grade.json"))[1]
    record = json.loads(record_path.read_text())
    record["submission"] = "<script>alert('name')</script>.ipynb"
    record["invalid"] = None
    record["exercises"] = [{"exercise": "lecture0.exercise0", "status": "error", "points": 0,
                            "max_points": 2, "seconds": 0.1, "message": "", "cases": [
                                {"name": "case 1", "hidden": False, "status": "error",
                                 "message": "raised ValueError: <img src=x onerror=alert(1)>"}]}]
    record_path.write_text(json.dumps(record))
    write_report(results)
    page = (results / "report.html").read_text(encoding="utf-8")
    assert "<script>alert" not in page and "<img src=x" not in page
    assert "&lt;script&gt;alert(&#x27;name&#x27;)" in page and "&lt;img src=x" in page
    assert page.count("<script>") == 1  # the page's own, allowed by its hash


def test_a_hidden_case_nearly_everybody_fails_stands_out(tmp_path: Path) -> None:
    summary = write_report(synthetic_results(tmp_path / "r", 120, seed=3))
    for exercise in summary["exercises"]:
        flagged = [c["name"] for c in exercise["cases"] if c["stands_out"]]
        # the first exercise of each lecture has an unfair last hidden case
        assert flagged == (["hidden case 3"] if exercise["id"].endswith("exercise0") else [])
    page = (tmp_path / "r" / "report.html").read_text(encoding="utf-8")
    assert page.count("far below the other cases") == 3


def test_labkit_report_rebuilds_the_same_figures(graded_class: dict, tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    results = _copy(graded_class, tmp_path)
    before = _summary(results)
    (results / "report.html").unlink()
    (results / "summary.json").unlink()
    assert cli_main(["report", str(results)]) == 0
    assert "60 submission(s), 3 not graded, 2 exercise(s)" in capsys.readouterr().out
    after = _summary(results)
    before.pop("generated_at"), after.pop("generated_at")
    assert after == before
    assert (results / "report.html").is_file()


def test_no_report_leaves_the_report_alone(graded_class: dict, tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    one = next(graded_class["submissions"].glob("s01_*.ipynb"))
    out = tmp_path / "one"
    assert cli_main(["grade", str(graded_class["autograder"]), str(one), "--out", str(out),
                     "--jobs", "1", "--no-report", "--quiet"]) == 0
    assert (out / "grades.csv").is_file()
    assert not [p for p in ("report.html", "summary.json", "runs.json") if (out / p).exists()]
    assert cli_main(["report", str(out), "--quiet"]) == 0  # later, from what is there
    assert _summary(out)["submissions"]["graded"] == 1
    assert "no runs.json" in "\n".join(_summary(out)["missing"])
    capsys.readouterr()


def test_labkit_report_misuse(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert cli_main(["report", str(tmp_path / "nowhere")]) == 2
    assert "does not exist" in capsys.readouterr().err
    (tmp_path / "empty").mkdir()
    assert cli_main(["report", str(tmp_path / "empty")]) == 2
    assert "holds no graded submission" in capsys.readouterr().err
    (tmp_path / "a_file").write_text("x")
    with pytest.raises(ReportError, match="is a file"):
        write_report(tmp_path / "a_file")


def test_several_runs_into_one_folder(graded_class: dict, tmp_path: Path) -> None:
    results = _copy(graded_class, tmp_path)
    late = tmp_path / "late"
    late.mkdir()
    for source in sorted(graded_class["submissions"].glob("s0[12]_*.ipynb")):
        shutil.copy(source, late / f"late_{source.name}")
    stats = grade(graded_class["autograder"], [late], results, jobs=1, limits=LIMITS,
                  progress=False)
    assert stats.graded == 2
    summary = _summary(results)
    assert summary["submissions"]["total"] == 62
    assert [r["graded"] for r in summary["runs"]] == [60, 2]
    assert _exercises(summary)["basics.lambert"]["outcomes"]["passed"] == 29
    page = (results / "report.html").read_text(encoding="utf-8")
    assert page.count("already graded</td>") == 2


def test_bad_and_partial_inputs_still_give_a_whole_report(graded_class: dict,
                                                          tmp_path: Path) -> None:
    results = _copy(graded_class, tmp_path)
    folders = sorted(p for p in results.iterdir() if p.is_dir() and p.name.startswith("s"))
    (folders[0] / "grade.json").write_text('{"rows": [')  # cut short
    (folders[1] / "grade.json").unlink()  # grading never finished
    old = json.loads((folders[2] / "grade.json").read_text())
    del old["exercises"], old["invalid"], old["graded_at"]  # an older labkit's record
    (folders[2] / "grade.json").write_text(json.dumps(old))
    (results / "runs.json").unlink()
    (results / "notes").mkdir()  # not a submission
    summary = write_report(results)
    assert summary["submissions"] == {"total": 60, "graded": 55, "ungradable": 5}
    missing = "\n".join(summary["missing"])
    assert "no runs.json" in missing
    assert "5 submission(s) could not be graded" in missing
    assert "basics.lambert: 1 record(s) hold no case verdicts" in missing
    reasons = {s["folder"]: s["ungradable"] for s in summary["students"]}
    assert "is not valid JSON" in reasons[folders[0].name]
    assert "grading did not finish" in reasons[folders[1].name]
    lambert = _exercises(summary)["basics.lambert"]
    assert sum(lambert["outcomes"].values()) == 55
    assert lambert["without_case_verdicts"] == 1 and lambert["median_seconds"] is not None
    page = (results / "report.html").read_text(encoding="utf-8")
    assert "No run is recorded" in page and "grading did not finish" in page


def test_matplotlib_stays_out_of_the_grader_and_the_fork_server() -> None:
    code = ("import sys\nfrom labkit.grading.autograde import fork_server, report\n"
            "import labkit.grading.autograde.cli\n"
            "for name in fork_server.PRELOADED:\n    __import__(name)\n"
            "print([m for m in sys.modules if m.split('.')[0] == 'matplotlib'])")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120, check=True)
    assert done.stdout.strip() == "[]"
