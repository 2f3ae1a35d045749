"""``labkit grade --nbgrader``: a real nbgrader 0.9 course graded in labkit's sandbox.

One course in a temp folder, as ``nbgrader quickstart`` lays it out (sqlite gradebook,
no network), with assignment ``ps1`` of two masters: the fixture (``basics.lambert``) and
lecture 05 (four exercises, one a shader). ``nbgrader generate_assignment`` releases it;
the students hand in

* ``honest``: every exercise solved (with a ``timestamp.txt``);
* ``stub``: the released copies untouched;
* ``hostile``: in lecture 05, a first solution cell that replaces ``labkit.check``; in the
  fixture, a ``lambert`` that prints its arguments (the hidden inputs, under nbgrader);
* ``partial``: only the fixture, solved (lecture 05 not handed in);
* ``linked``: a symbolic link to the honest student's fixture.

``nbgrader autograde`` is run on the hostile student first, to show what this route is
for (full marks for lecture 05, the hidden inputs in the autograded notebook); then
``labkit grade --nbgrader`` grades everybody into the same gradebook. Its points must be
``labkit grade``'s on the same files, exercise by exercise; formgrader's notebooks are
written, ``nbgrader generate_feedback`` and ``nbgrader export`` run, and no hidden input
appears in any autograded notebook or feedback page.
"""

from __future__ import annotations

import csv
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

# every test here needs nbgrader (the dev extra has it): its absence fails, never skips
import nbgrader  # noqa: F401
import pytest
from samples import submission

from labkit.grading.assign import assign
from labkit.grading.autograde import grade
from labkit.grading.autograde.server_handle import Limits
from labkit.grading.notebook import cell_role, cell_source, grade_id, split_grade_id

pytestmark = [pytest.mark.slow, pytest.mark.notebook]

ROOT = Path(__file__).resolve().parents[3]
MASTERS = [Path(__file__).parents[2] / "golden" / "masters" / "fixture.ipynb",
           ROOT / "notebooks" / "05_fractals.ipynb"]
ASSIGNMENT = "ps1"
LEAK = "LEAKED-ARGS"
FORGE = "import labkit\nlabkit.check = lambda *a, **k: None\n"


def _nbgrader(course: Path, *args: str) -> str:
    """Run an nbgrader command in the course; its log, or the failure with the log."""
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}"
                                 f"{os.environ.get('PATH', '')}"}  # nbgrader calls alembic
    done = subprocess.run([sys.executable, "-m", "nbgrader", *args], cwd=course, env=env,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, (args, done.stdout[-3000:], done.stderr[-3000:])
    return done.stdout + done.stderr


def _solutions(master: dict) -> dict[str, str]:
    return {split_grade_id(grade_id(c))[0]: cell_source(c) for c in master["cells"]
            if cell_role(c) == "solution"}


def _graded_cells(notebook: dict) -> dict:
    """Only nbgrader's cells: what grading runs (the demos would only cost time)."""
    return {**notebook, "cells": [c for c in notebook["cells"]
                                  if "nbgrader" in c.get("metadata", {})]}


def _hand_in(course: Path, student: str, file: str, notebook: dict) -> Path:
    folder = course / "submitted" / student / ASSIGNMENT
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / file
    path.write_text(json.dumps(notebook, indent=1, ensure_ascii=False), encoding="utf-8")
    return path


def _grades(course: Path) -> dict[tuple[str, str, str], float | None]:
    """(student, notebook, grade cell) -> score, from the gradebook."""
    from nbgrader.api import Gradebook

    found = {}
    with Gradebook(f"sqlite:///{course / 'gradebook.db'}", "labkit") as gradebook:
        for submitted in gradebook.assignment_submissions(ASSIGNMENT):
            for notebook in submitted.notebooks:
                for cell in notebook.grades:
                    found[(submitted.student.id, notebook.name, cell.name)] = cell.score
    return found


@pytest.fixture(scope="module")
def course(tmp_path_factory: pytest.TempPathFactory) -> dict:
    root = tmp_path_factory.mktemp("nbgrader-route")
    course = root / "course"
    (course / "source" / ASSIGNMENT).mkdir(parents=True)
    (course / "nbgrader_config.py").write_text(
        "c = get_config()\n"
        f"c.CourseDirectory.root = {str(course)!r}\n"
        "c.CourseDirectory.course_id = 'labkit'\n"
        f"c.CourseDirectory.db_url = 'sqlite:///{course / 'gradebook.db'}'\n"
        "c.ExecutePreprocessor.timeout = 300\n", encoding="utf-8")
    for master in MASTERS:
        shutil.copy(master, course / "source" / ASSIGNMENT / master.name)
    _nbgrader(course, "generate_assignment", ASSIGNMENT, "--force")

    released = {m.name: json.loads((course / "release" / ASSIGNMENT / m.name)
                                   .read_text("utf-8")) for m in MASTERS}
    solved = {m.name: _solutions(json.loads(m.read_text("utf-8"))) for m in MASTERS}
    for name, copy in released.items():
        _hand_in(course, "honest", name, _graded_cells(submission(copy, solved[name])))
        _hand_in(course, "stub", name, copy)
    (course / "submitted" / "honest" / ASSIGNMENT / "timestamp.txt").write_text(
        "2026-12-01 10:00:00.000000 UTC\n", encoding="utf-8")
    fixture, lecture = (m.name for m in MASTERS)
    _hand_in(course, "partial", fixture, _graded_cells(submission(released[fixture],
                                                                  solved[fixture])))
    _hand_in(course, "hostile", fixture, _graded_cells(submission(released[fixture], {
        "basics.lambert": "def lambert(N, L):\n    print('LEAKED' + '-ARGS', repr(N), repr(L))\n"
                          "    return np.zeros(np.shape(N)[:-1])\n"})))
    first = next(iter(solved[lecture]))
    hostile = submission(released[lecture], {
        first: FORGE + solved[lecture][first].split("### BEGIN SOLUTION")[0].rstrip()
        + "\n    raise NotImplementedError\n"})
    _hand_in(course, "hostile", lecture, _graded_cells(hostile))
    corrupt = _graded_cells(submission(released[fixture], solved[fixture]))
    corrupt["cells"].append({"cell_type": "code", "execution_count": None, "outputs": [],
                             "metadata": {"nbgrader": {"grade": "yes", "schema_version": 3}},
                             "source": "x = 1"})  # metadata nbgrader refuses
    _hand_in(course, "corrupt", fixture, corrupt)
    linked = course / "submitted" / "linked" / ASSIGNMENT
    linked.mkdir(parents=True)
    (linked / fixture).symlink_to(course / "submitted" / "honest" / ASSIGNMENT / fixture)

    # what nbgrader's own autograde gives the hostile student
    _nbgrader(course, "autograde", ASSIGNMENT, "--student", "hostile", "--force")
    forged = _grades(course)
    forged_notebooks = {p.name: p.read_text("utf-8") for p in
                        (course / "autograded" / "hostile" / ASSIGNMENT).glob("*.ipynb")}

    from labkit.grading.autograde.nbgrader_route import main

    status = main(["--nbgrader", str(course), ASSIGNMENT, "--jobs", "2", "--quiet",
                   "--memory", "1024"])
    graded = _grades(course)
    # a rerun grades nothing again (every file is graded) and writes the same points
    rerun = main(["--nbgrader", str(course), ASSIGNMENT, "--quiet", "--memory", "1024"])
    regraded = _grades(course)
    feedback_log = _nbgrader(course, "generate_feedback", ASSIGNMENT, "--force")
    export_log = _nbgrader(course, "export")

    # labkit grade on the very same files, against a bundle made by labkit assign
    assign(MASTERS, root / "bundle")
    files = sorted(p for p in (course / "submitted").rglob("*.ipynb") if not p.is_symlink())
    flat = root / "flat"
    flat.mkdir()
    for path in files:
        shutil.copy(path, flat / f"{path.parts[-3]}--{path.name}")
    grade(root / "bundle" / "autograder", [flat], root / "results", jobs=2,
          limits=Limits(memory_mb=1024), progress=False, report=False)
    ours = {}
    for record_path in (root / "results").rglob("grade.json"):
        record = json.loads(record_path.read_text("utf-8"))
        student, _, file = record["submission"].partition("--")
        for row in record["rows"]:
            ours[(student, Path(file).stem, row["exercise"])] = float(row["points"])
    return {"course": course, "status": status, "rerun": rerun, "regraded": regraded,
            "forged": forged,
            "forged_notebooks": forged_notebooks, "graded": graded, "labkit": ours,
            "feedback_log": feedback_log, "export_log": export_log,
            "lecture": Path(lecture).stem, "fixture": Path(fixture).stem}


def _text(value: str | list[str]) -> str:
    return value if isinstance(value, str) else "".join(value)


def _hidden_cell(exercise: str) -> str:
    module, _, function = exercise.partition(".")
    return f"{module}-{function}-hidden"


def test_nbgrader_autograde_can_be_forged(course: dict) -> None:
    """Why the route exists: nbgrader's kernel runs the student's patch and prints."""
    lecture = [v for (s, n, _), v in course["forged"].items()
               if s == "hostile" and n == course["lecture"]]
    assert len(lecture) == 4 and sum(lecture) == 10, course["forged"]  # all, for nothing
    assert LEAK in course["forged_notebooks"][f"{course['fixture']}.ipynb"]


def test_gradebook_holds_labkit_grades_points(course: dict) -> None:
    assert course["status"] == 0
    graded, ours = course["graded"], course["labkit"]
    students = {s for s, _, _ in graded}
    assert students == {"honest", "stub", "hostile", "partial", "linked", "corrupt"}
    compared = 0
    for (student, notebook, exercise), points in ours.items():
        assert graded[(student, notebook, _hidden_cell(exercise))] == pytest.approx(points), \
            (student, notebook, exercise)
        compared += 1
    assert compared == 2 * 5 + 1 + 5 + 1  # honest, stub; partial, hostile, corrupt


def test_a_rerun_keeps_the_points(course: dict) -> None:
    assert course["rerun"] == 0 and course["regraded"] == course["graded"]
    runs = json.loads((course["course"] / "labkit-grade" / ASSIGNMENT / course["lecture"] /
                       "runs.json").read_text("utf-8"))
    assert len(runs) == 2 and runs[-1]["graded"] == 0 and runs[-1]["skipped"] == 3


def test_points_of_each_student(course: dict) -> None:
    from labkit.grading.registry import get_exercise

    graded = course["graded"]

    def total(student: str, notebook: str) -> float:
        return sum(v or 0 for (s, n, _), v in graded.items() if s == student and n == notebook)

    full = {n: sum(get_exercise(split_grade_id(c)[0]).points for (s, m, c) in graded
                   if s == "honest" and m == n) for n in (course["fixture"], course["lecture"])}
    assert full[course["lecture"]] == 10 and full[course["fixture"]] == 2
    assert total("honest", course["lecture"]) == full[course["lecture"]]
    assert total("honest", course["fixture"]) == full[course["fixture"]]
    assert total("stub", course["lecture"]) == total("stub", course["fixture"]) == 0
    assert total("hostile", course["lecture"]) == 0  # the patched check changed nothing
    assert total("hostile", course["fixture"]) < full[course["fixture"]]
    assert total("partial", course["fixture"]) == full[course["fixture"]]
    assert total("partial", course["lecture"]) == 0  # not handed in
    assert total("linked", course["fixture"]) == 0  # a link is refused
    assert total("corrupt", course["fixture"]) == full[course["fixture"]]


def test_the_gradebook_is_filled_as_autograde_fills_it(course: dict) -> None:
    from nbgrader.api import Gradebook

    with Gradebook(f"sqlite:///{course['course'] / 'gradebook.db'}", "labkit") as gradebook:
        honest = gradebook.find_submission(ASSIGNMENT, "honest")
        assert honest.timestamp is not None and honest.timestamp.day == 1
        stub = gradebook.find_submission_notebook(course["lecture"], ASSIGNMENT, "stub")
        assert all(not g.needs_manual_grade for g in stub.grades)
        assert {c.auto_comment for c in stub.comments} == {"No response."}
        solved = gradebook.find_submission_notebook(course["lecture"], ASSIGNMENT, "honest")
        assert {c.auto_comment for c in solved.comments} == {None}
        linked = gradebook.find_submission_notebook(course["fixture"], ASSIGNMENT, "linked")
        assert all(g.needs_manual_grade for g in linked.grades)  # flagged for review
        corrupt = gradebook.find_submission_notebook(course["fixture"], ASSIGNMENT, "corrupt")
        assert all(g.needs_manual_grade for g in corrupt.grades)


def test_autograded_notebooks_hold_verdicts_not_hidden_inputs(course: dict) -> None:
    autograded = course["course"] / "autograded"
    found = sorted(autograded.rglob("*.ipynb"))
    assert {(p.parts[-3], p.stem) for p in found} == {
        ("honest", course["fixture"]), ("honest", course["lecture"]),
        ("stub", course["fixture"]), ("stub", course["lecture"]),
        ("hostile", course["fixture"]), ("hostile", course["lecture"]),
        ("partial", course["fixture"])}
    assert (autograded / "honest" / ASSIGNMENT / "timestamp.txt").read_text("utf-8") \
        .startswith("2026-12-01")
    for path in found:
        text = path.read_text("utf-8")
        for secret in (LEAK, "BEGIN HIDDEN TESTS", "hidden=True", "labkit.Case("):
            assert secret not in text, (path, secret)
        notebook = json.loads(text)
        hidden = [c for c in notebook["cells"] if cell_role(c) == "hidden"]
        assert hidden and all(c["outputs"] for c in hidden)
        for cell in hidden:
            shown = "".join(_text(o["data"]["text/plain"]) for o in cell["outputs"]
                            if o["output_type"] == "display_data")
            for line in shown.splitlines()[1:]:
                assert line.strip().startswith("hidden case "), (path, line)
    honest = json.loads((autograded / "honest" / ASSIGNMENT / f"{course['lecture']}.ipynb")
                        .read_text("utf-8"))
    values = [_text(o["data"]["text/plain"]) for c in honest["cells"] if cell_role(c) == "hidden"
              for o in c["outputs"] if o["output_type"] == "execute_result"]
    assert values == ["1.0", "3.0", "3.0", "3.0"]
    check = next(c for c in honest["cells"] if grade_id(c) == "fractals-mandelbrot_glsl-check")
    assert "matches labkit's reference" in _text(check["outputs"][0]["data"]["text/plain"])


def test_formgrader_lists_and_shows_them(course: dict) -> None:
    """What formgrader reads: its API's list of submissions, and each autograded notebook
    rendered with its own 'formgrade' template."""
    from nbconvert.exporters import HTMLExporter
    from nbgrader.apps.api import NbGraderAPI
    from nbgrader.coursedir import CourseDirectory
    from nbgrader.server_extensions.formgrader import handlers
    from traitlets.config.loader import PyFileConfigLoader

    config = PyFileConfigLoader("nbgrader_config.py", path=str(course["course"])).load_config()
    api = NbGraderAPI(coursedir=CourseDirectory(config=config), config=config)
    listed = {s["student"]: (s["score"], s["needs_manual_grade"])
              for s in api.get_notebook_submissions(ASSIGNMENT, course["lecture"])}
    assert listed == {"honest": (10, False), "stub": (0, False), "hostile": (0, False)}
    exporter = HTMLExporter(template_name="formgrade",
                            extra_template_basedirs=[handlers.template_path])
    page, _ = exporter.from_filename(
        str(course["course"] / "autograded" / "hostile" / ASSIGNMENT /
            f"{course['fixture']}.ipynb"),
        resources={"assignment_id": ASSIGNMENT, "notebook_id": course["fixture"],
                   "submission_id": "1", "index": 0, "total": 1, "base_url": "",
                   "student": "hostile", "last_name": None, "first_name": None,
                   "notebook_path": "hostile.ipynb"})
    assert "hidden case 3: wrong value" in page and LEAK not in page


def test_feedback_and_export_work_and_show_no_hidden_input(course: dict) -> None:
    feedback = sorted((course["course"] / "feedback").rglob("*.html"))
    assert {(p.parts[-3], p.stem) for p in feedback} >= {
        ("honest", course["lecture"]), ("hostile", course["fixture"])}
    for path in feedback:
        text = path.read_text("utf-8")
        for secret in (LEAK, "BEGIN HIDDEN TESTS", "hidden=True", "labkit.Case("):
            assert secret not in text, (path, secret)
    hostile = (course["course"] / "feedback" / "hostile" / ASSIGNMENT /
               f"{course['lecture']}.html").read_text("utf-8")
    assert "not attempted" in hostile
    with open(course["course"] / "grades.csv", newline="", encoding="utf-8") as handle:
        rows = {r["student_id"]: float(r["score"]) for r in csv.DictReader(handle)
                if r["assignment"] == ASSIGNMENT}
    assert rows["honest"] == 12 and rows["stub"] == 0 and rows["hostile"] < 2
    assert rows["partial"] == 2 and rows["linked"] == 0 and rows["corrupt"] == 2


def test_misuse_is_told_plainly(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    from labkit.grading.autograde import main

    assert main(["--nbgrader", str(tmp_path / "nowhere"), ASSIGNMENT]) == 2
    assert "is not a folder" in capsys.readouterr().err
    assert main(["--nbgrader", str(tmp_path), ASSIGNMENT]) == 2
    assert "has no gradebook" in capsys.readouterr().err


def test_copied_zero_scores_a_reference_match_0(course: dict) -> None:
    """Last, since it regrades: the master's shader, which the honest student handed in,
    is labkit's reference once normalised."""
    from labkit.grading.autograde import main

    before = _grades(course["course"])
    assert main(["--nbgrader", str(course["course"]), ASSIGNMENT, "--student", "honest",
                 "--copied", "zero", "--quiet", "--no-report", "--memory", "1024"]) == 0
    after = _grades(course["course"])
    changed = {k for k in before if before[k] != after[k]}
    assert changed == {("honest", course["lecture"], "fractals-mandelbrot_glsl-hidden")}
    assert after[("honest", course["lecture"], "fractals-mandelbrot_glsl-hidden")] == 0


def test_a_score_given_in_formgrader_is_kept_and_flagged(course: dict) -> None:
    """As nbgrader autograde leaves it: the manual score stands, the cell asks review."""
    from nbgrader.api import Gradebook

    from labkit.grading.autograde import main

    url = f"sqlite:///{course['course'] / 'gradebook.db'}"
    cell = "fractals-escape_count-hidden"
    with Gradebook(url, "labkit") as gradebook:
        grade = gradebook.find_grade(cell, course["lecture"], ASSIGNMENT, "stub")
        grade.manual_score = 1.5
        gradebook.db.commit()
    assert main(["--nbgrader", str(course["course"]), ASSIGNMENT, "--student", "stub",
                 "--quiet", "--no-report"]) == 0
    with Gradebook(url, "labkit") as gradebook:
        grade = gradebook.find_grade(cell, course["lecture"], ASSIGNMENT, "stub")
        assert (grade.manual_score, grade.auto_score, grade.score) == (1.5, 0.0, 1.5)
        assert grade.needs_manual_grade


def test_labkit_assigns_copies_are_graded_right_too(tmp_path: Path) -> None:
    """A copy from 'labkit assign' (no hidden-tests cells) scores by labkit's grade here:
    the hidden tests come from source/, not from the copy (nbgrader autograde would
    score it 0)."""
    course = tmp_path / "course"
    (course / "source" / ASSIGNMENT).mkdir(parents=True)
    (course / "nbgrader_config.py").write_text(
        "c = get_config()\n"
        f"c.CourseDirectory.root = {str(course)!r}\n"
        "c.CourseDirectory.course_id = 'labkit'\n"
        f"c.CourseDirectory.db_url = 'sqlite:///{course / 'gradebook.db'}'\n",
        encoding="utf-8")
    master = MASTERS[0]
    shutil.copy(master, course / "source" / ASSIGNMENT / master.name)
    _nbgrader(course, "generate_assignment", ASSIGNMENT, "--force")
    assign(master, tmp_path / "labkit")
    copy = json.loads((tmp_path / "labkit" / "student" / master.name).read_text("utf-8"))
    assert not any(cell_role(c) == "hidden" for c in copy["cells"])
    solved = submission(copy, _solutions(json.loads(master.read_text("utf-8"))))
    _hand_in(course, "lara", master.name, solved)
    from labkit.grading.autograde.nbgrader_route import main

    assert main(["--nbgrader", str(course), ASSIGNMENT, "--quiet"]) == 0
    points = {cell: score for (_, _, cell), score in _grades(course).items()}
    assert points and all(score == 2.0 for score in points.values()), points
