"""nbgrader (0.9.6) takes labkit's masters as they are and gives the points labkit grade does.

Course folders in a temp dir, as ``nbgrader quickstart`` lays them out, each with a
sqlite gradebook, no network: every master in ``notebooks/`` plus the fixture master
(whose submissions are the table `SCORING_TABLE` of tests/grading/autograde/samples.py)
is one assignment, the lectures split over two courses that run side by side. ``nbgrader
generate_assignment`` makes the student copies. The submissions: the masters, the
untouched copies, partly solved copies (every other exercise solved) and the table's
fixture notebooks; the masters, the partly solved copies and the table's notebooks hold
only their nbgrader cells (grading runs no demo, and the table's infinite loop would hang
its demo cell until nbgrader's 300 s cell timeout; the untouched copies show that whole
notebooks run).
``nbgrader autograde`` grades them, and ``labkit grade`` grades the very same files.
Then, exercise by exercise, the points must agree.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from samples import SCORING_TABLE, submission

from labkit.grading.assign import assign
from labkit.grading.autograde import grade
from labkit.grading.autograde.server_handle import Limits
from labkit.grading.notebook import cell_role, cell_source, grade_id, split_grade_id

pytestmark = [pytest.mark.slow, pytest.mark.notebook]

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
FIXTURE = Path(__file__).parents[1] / "golden" / "masters" / "fixture.ipynb"
ASSIGNMENT = "labkit"
TIMEOUT = 2.0  # the fixture's own limit, in labkit grade and in its check calls


def _start(course: Path, *args: str) -> tuple[subprocess.Popen, Path]:
    # nbgrader calls alembic by name: the environment's scripts must be on PATH
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}"
                                 f"{os.environ.get('PATH', '')}"}
    log = course / f"nbgrader-{args[0]}.log"
    with open(log, "w") as handle:
        process = subprocess.Popen([sys.executable, "-m", "nbgrader", *args], cwd=course,
                                   env=env, stdout=handle, stderr=subprocess.STDOUT)
    return process, log


def _finish(*started: tuple[subprocess.Popen, Path]) -> None:
    """Wait for nbgrader runs; kill what is left if one fails or the test is interrupted."""
    try:
        for process, _ in started:
            process.wait(timeout=900)
    finally:
        for process, _ in started:
            if process.poll() is None:
                process.kill()
                process.wait()
    for process, log in started:
        assert process.returncode == 0, log.read_text("utf-8")[-4000:]


def _timed_fixture(path: Path) -> None:
    """The fixture master with a short time limit, the same for every route."""
    notebook = json.loads(FIXTURE.read_text("utf-8"))
    for cell in notebook["cells"]:
        role, source = cell_role(cell), cell_source(cell)
        if role == "solution":
            cell["metadata"]["labkit"] = {"timeout": TIMEOUT}
        elif role == "check":
            cell["source"] = source.replace(")", f", timeout={TIMEOUT})")
        elif role == "hidden":
            cell["source"] = source.replace("hidden=True,", f"hidden=True, timeout={TIMEOUT},")
    path.write_text(json.dumps(notebook, indent=1, ensure_ascii=False), encoding="utf-8")


def _solutions(master: dict) -> dict[str, str]:
    return {split_grade_id(grade_id(c))[0]: cell_source(c) for c in master["cells"]
            if cell_role(c) == "solution"}


def _graded_cells(notebook: dict) -> dict:
    """Only the cells nbgrader knows (setup, solution, check, hidden tests): what grading
    runs, since solution cells stand alone; the demos are left to the untouched copies,
    which run whole, and to nbmake."""
    kept = dict(notebook)
    kept["cells"] = [c for c in notebook["cells"] if "nbgrader" in c.get("metadata", {})]
    return kept


def _course(folder: Path) -> Path:
    """An nbgrader course folder, as 'nbgrader quickstart' makes it, with a sqlite gradebook."""
    (folder / "source" / ASSIGNMENT).mkdir(parents=True)
    (folder / "nbgrader_config.py").write_text(
        "c = get_config()\n"
        f"c.CourseDirectory.root = {str(folder)!r}\n"
        "c.CourseDirectory.course_id = 'labkit'\n"
        f"c.CourseDirectory.db_url = 'sqlite:///{folder / 'gradebook.db'}'\n"
        "c.ExecutePreprocessor.timeout = 300\n", encoding="utf-8")
    return folder


@pytest.fixture(scope="module")
def course(tmp_path_factory: pytest.TempPathFactory) -> dict:
    import nbgrader  # noqa: F401  (the dev extra has it: its absence fails, not skips)
    root = tmp_path_factory.mktemp("nbgrader")
    # Two courses run side by side (2 cores): lectures split between them, each with its
    # own gradebook; the fixture master, whose submissions are small, goes with the first.
    half = (len(NOTEBOOKS) + 1) // 2
    courses = [_course(root / "course-a"), _course(root / "course-b")]
    for course, masters in zip(courses, (NOTEBOOKS[:half], NOTEBOOKS[half:]), strict=True):
        for path in masters:
            shutil.copy(path, course / "source" / ASSIGNMENT / path.name)
    _timed_fixture(courses[0] / "source" / ASSIGNMENT / "fixture.ipynb")
    _finish(*(_start(c, "generate_assignment", ASSIGNMENT, "--force") for c in courses))

    # The same files go to nbgrader (submitted/<student>/<assignment>/) and labkit grade.
    flat = root / "flat"
    flat.mkdir()
    students: set[str] = set()

    def hand_in(course: Path, student: str, file: str, notebook: dict) -> None:
        folder = course / "submitted" / student / ASSIGNMENT
        folder.mkdir(parents=True, exist_ok=True)
        text = json.dumps(notebook, indent=1, ensure_ascii=False)
        (folder / file).write_text(text, encoding="utf-8")
        (flat / f"{student}--{file}").write_text(text, encoding="utf-8")
        students.add(student)

    for course in courses:
        for path in sorted((course / "source" / ASSIGNMENT).glob("*.ipynb")):
            master = json.loads(path.read_text("utf-8"))
            released = json.loads((course / "release" / ASSIGNMENT / path.name)
                                  .read_text("utf-8"))
            hand_in(course, "master", path.name, _graded_cells(master))
            hand_in(course, "untouched", path.name, released)
            solved = dict(list(_solutions(master).items())[::2])  # every other exercise
            hand_in(course, "partly", path.name, _graded_cells(submission(released, solved)))
    fixture = json.loads((courses[0] / "release" / ASSIGNMENT / "fixture.ipynb")
                         .read_text("utf-8"))
    for name, (cell, _, _) in SCORING_TABLE.items():
        if cell is not None:  # graded cells only: the timeout row's demo would hang 300 s
            hand_in(courses[0], f"table-{name}", "fixture.ipynb",
                    _graded_cells(submission(fixture, {"basics.lambert": cell})))

    _finish(*(_start(c, "autograde", ASSIGNMENT, "--force") for c in courses))
    masters = [*NOTEBOOKS, courses[0] / "source" / ASSIGNMENT / "fixture.ipynb"]
    assign(masters, root / "bundle")
    grade(root / "bundle" / "autograder", [flat], root / "results", jobs=2,
          limits=Limits(timeout=10, memory_mb=1024), progress=False)
    theirs: dict[tuple[str, str, str], float] = {}
    for course in courses:
        theirs.update(_nbgrader_points(course))
    return {"courses": courses, "root": root, "students": students, "nbgrader": theirs,
            "labkit": _labkit_points(root / "results")}


def _nbgrader_points(course: Path) -> dict[tuple[str, str, str], float]:
    from nbgrader.api import Gradebook

    points = {}
    with Gradebook(f"sqlite:///{course / 'gradebook.db'}") as gradebook:
        for submitted in gradebook.assignment_submissions(ASSIGNMENT):
            for notebook in submitted.notebooks:
                for cell in notebook.grades:
                    exercise, part = split_grade_id(cell.name)
                    if part == "hidden":
                        key = (submitted.student.id, f"{notebook.name}.ipynb", exercise)
                        points[key] = float(cell.score)
    return points


def _labkit_points(results: Path) -> dict[tuple[str, str, str], tuple[float, str]]:
    points = {}
    for record_path in results.glob("*/grade.json"):
        record = json.loads(record_path.read_text("utf-8"))
        student, _, file = record["submission"].partition("--")
        for row in record["rows"]:
            points[(student, file, row["exercise"])] = (float(row["points"]), row["status"])
    return points


def test_every_master_validates_and_generates(course: dict) -> None:
    released = [p for c in course["courses"] for p in (c / "release" / ASSIGNMENT).glob("*.ipynb")]
    assert sorted(p.name for p in released) == sorted(
        [p.name for p in NOTEBOOKS] + ["fixture.ipynb"])
    for path in released:
        text = path.read_text("utf-8")
        assert "BEGIN SOLUTION" not in text and "BEGIN HIDDEN TESTS" not in text, path.name


def test_nbgrader_and_labkit_grade_agree_exercise_by_exercise(course: dict) -> None:
    ours, theirs = course["labkit"], course["nbgrader"]
    wanted = set(ours)
    assert {key[0] for key in wanted} == course["students"] and set(theirs) >= wanted
    for key in sorted(wanted):
        assert theirs[key] == pytest.approx(ours[key][0], abs=1e-5), (key, ours[key])


def test_masters_full_marks_untouched_copies_zero(course: dict) -> None:
    from labkit.grading.registry import all_exercises

    known = all_exercises()
    for (student, file, exercise), score in course["nbgrader"].items():
        if student == "master":
            assert score == known[exercise].points, (file, exercise)
        elif student == "untouched":
            assert score == 0, (file, exercise)
    partly = [v for (s, _, _), v in course["nbgrader"].items() if s == "partly"]
    assert 0 < sum(partly) < sum(v for (s, _, _), v in course["nbgrader"].items()
                                 if s == "master")


@pytest.mark.parametrize("name", [n for n, (cell, _, _) in SCORING_TABLE.items() if cell])
def test_the_scoring_table_under_nbgrader(course: dict, name: str) -> None:
    _, status, points = SCORING_TABLE[name]
    key = (f"table-{name}", "fixture.ipynb", "basics.lambert")
    assert course["labkit"][key][1] == status
    score = course["nbgrader"][key]
    assert score == pytest.approx(course["labkit"][key][0], abs=1e-5)
    assert (0 < score < 2) if points is None else score == points


def test_student_copies_run_top_to_bottom_with_friendly_feedback(course: dict) -> None:
    """The untouched copies, as nbgrader executed them: no cell failed but those tagged
    ``raises-exception``, and each check cell shows labkit's feedback, no traceback."""
    autograded = [p for c in course["courses"]
                  for p in (c / "autograded" / "untouched" / ASSIGNMENT).glob("*.ipynb")]
    assert len(autograded) == len(NOTEBOOKS) + 1
    for path in sorted(autograded):
        for cell in json.loads(path.read_text("utf-8"))["cells"]:
            if cell["cell_type"] != "code":
                continue
            errors = [o for o in cell["outputs"] if o["output_type"] == "error"]
            if "raises-exception" not in cell["metadata"].get("tags", []):
                assert not errors, (path.name, cell_source(cell)[:80], errors[:1])
            if cell_role(cell) == "check":
                shown = [o for o in cell["outputs"] if o["output_type"] == "execute_result"]
                page = shown[0]["data"]["text/html"] if shown else ""
                page = page if isinstance(page, str) else "".join(page)
                assert "labkit-feedback not-attempted" in page, (path.name, grade_id(cell))
