"""A course's own exercises, declared outside labkit: the sample course on every route.

``tests/data/sample_course/`` declares in its ``exercises.py`` one Python exercise, one
shader exercise (drawn in labkit's fractal quad) and a changed shipped one (basics.lambert
at 4 points with one more case); its notebook holds their cells. It is assigned, checked
in a kernel started in its notebooks folder, and graded by ``labkit grade`` and from the
Gradescope zip's bundle, with the same points everywhere.
"""

from __future__ import annotations

import csv
import json
import shutil
import zipfile
from pathlib import Path

import pytest

from labkit.cli import main as cli_main
from labkit.grading.autograde import grade
from labkit.grading.autograde.grader import Bundle
from labkit.grading.autograde.server_handle import Limits
from labkit.grading.registry import CourseError, all_exercises, find_course, get_exercise

SAMPLE = Path(__file__).parents[1] / "data" / "sample_course"
#: The course's points: its Python and shader exercises, and the changed shipped one.
POINTS = {"sample.smoothstep": 2.0, "sample.stripes_glsl": 1.0, "basics.lambert": 4.0}
LIMITS = Limits(timeout=60, memory_mb=1024)

pytestmark = pytest.mark.render


@pytest.fixture(scope="module")
def assigned(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("sample") / "out"
    assert cli_main(["assign", str(SAMPLE / "notebooks"), str(out), "--quiet"]) == 0
    return out / "sample"  # the one assignment: the notebook sample.ipynb


def test_the_course_is_found_from_its_notebooks_folder(monkeypatch) -> None:
    monkeypatch.delenv("LABKIT_COURSE", raising=False)
    monkeypatch.chdir(SAMPLE / "notebooks")
    assert find_course() == SAMPLE.resolve()
    found = all_exercises()
    assert {k: found[k].points for k in POINTS} == POINTS
    assert len(found["basics.lambert"].cases) == len(
        get_exercise("basics.lambert", course=None).cases) + 1
    # the shipped one is left as it was for everyone else
    assert get_exercise("basics.lambert", course=None).points == 2.0
    monkeypatch.setenv("LABKIT_COURSE", "")
    assert find_course() is None and "sample.smoothstep" not in all_exercises()


def test_assign_carries_the_course_and_its_points(assigned: Path) -> None:
    manifest = json.loads((assigned / "autograder" / "manifest.json").read_text())
    (notebook,) = manifest["notebooks"]
    assert {e["id"]: e["points"] for e in notebook["exercises"]} == POINTS
    assert notebook["total_points"] == sum(POINTS.values())
    assert set(manifest["course"]) == {"exercises.py"}
    for folder in ("autograder/course", "student"):
        assert (assigned / folder / "exercises.py").read_bytes() == \
            (SAMPLE / "exercises.py").read_bytes()
    student = json.loads((assigned / "student" / "sample.ipynb").read_text())
    sources = "\n".join("".join(c["source"]) for c in student["cells"])
    assert "BEGIN HIDDEN" not in sources and "BEGIN SOLUTION" not in sources
    assert "return vec4(labkitNotYet(gl_FragCoord.xy), 1.0);" in sources  # the derived stub
    assert 'raise NotImplementedError("write smoothstep here")' in sources


def _rows(results: Path) -> list[dict[str, str]]:
    with open(results / "grades.csv", newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def test_labkit_grade_gives_the_courses_points(assigned: Path, tmp_path: Path,
                                              monkeypatch) -> None:
    subs = tmp_path / "subs"
    subs.mkdir()
    shutil.copy(SAMPLE / "notebooks" / "sample.ipynb", subs / "master.ipynb")
    shutil.copy(assigned / "student" / "sample.ipynb", subs / "student.ipynb")
    monkeypatch.chdir(assigned.parent)  # the bundle named relative to here, as on a shell
    grade(Path(assigned.name) / "autograder", [subs], tmp_path / "results", jobs=1,
          limits=LIMITS, progress=False)
    rows = _rows(tmp_path / "results")
    master = {r["exercise"]: (r["status"], float(r["points"]), float(r["max_points"]))
              for r in rows if r["submission"].startswith("master")}
    assert master == {k: ("passed", v, v) for k, v in POINTS.items()}
    student = {r["exercise"]: (r["status"], float(r["points"]))
               for r in rows if r["submission"].startswith("student")}
    assert student == {k: ("not attempted", 0.0) for k in POINTS}


def test_the_bundle_loads_only_its_own_copy(assigned: Path, tmp_path: Path,
                                            monkeypatch) -> None:
    """The grader reads the course from the bundle, whatever folder it runs in, and
    refuses a course file changed after assign."""
    monkeypatch.chdir(SAMPLE / "notebooks")
    copy = tmp_path / "autograder"
    shutil.copytree(assigned / "autograder", copy)
    assert Bundle(copy).exercises["basics.lambert"].exercise.points == 4.0
    with open(copy / "course" / "exercises.py", "a", encoding="utf-8") as f:
        f.write("\n# changed\n")
    from labkit.grading.autograde.grader import BundleError

    with pytest.raises(BundleError, match="differs from what 'labkit assign' wrote"):
        Bundle(copy)


def test_the_gradescope_zip_carries_the_course(assigned: Path, tmp_path: Path) -> None:
    from labkit.grading.gradescope.package import write_autograder_zip

    archive = write_autograder_zip(assigned / "autograder", tmp_path / "gradescope")
    with zipfile.ZipFile(archive) as zipped:
        assert "autograder/course/exercises.py" in zipped.namelist()
        zipped.extractall(tmp_path / "unzipped")
    bundle = Bundle(tmp_path / "unzipped" / "autograder")
    assert {i: g.exercise.points for i, g in bundle.exercises.items()} == POINTS
    assert bundle.max_points() == sum(POINTS.values())
    # run_autograder's work on the unpacked zip, as Gradescope runs it
    from labkit.grading.gradescope import run as gradescope_run

    root = tmp_path / "gradescope-root"
    (root / "submission").mkdir(parents=True)
    shutil.copytree(tmp_path / "unzipped", root / "source")
    shutil.copy(SAMPLE / "notebooks" / "sample.ipynb", root / "submission" / "sample.ipynb")
    results = gradescope_run.run(root, timeout=60.0, memory_mb=1024.0)
    assert results["score"] == sum(POINTS.values()), results.get("output")
    for exercise_id, points in POINTS.items():
        assert sum(t["score"] for t in results["tests"]
                   if t["name"].startswith(f"{exercise_id}:")) == pytest.approx(points)


def test_the_master_checks_in_a_kernel_started_in_its_folder(tmp_path: Path) -> None:
    """labkit.check in the master, run as Jupyter runs it from mycourse/notebooks/: each
    hidden-tests cell's value is the course's points."""
    import nbformat
    from nbclient import NotebookClient

    course = tmp_path / "mycourse"
    shutil.copytree(SAMPLE, course)
    nb = nbformat.read(course / "notebooks" / "sample.ipynb", as_version=4)
    NotebookClient(nb, timeout=300, kernel_name="python3",
                   resources={"metadata": {"path": str(course / "notebooks")}}).execute()
    got = {}
    for cell in nb.cells:
        name = cell.metadata.get("nbgrader", {}).get("grade_id", "")
        if name.endswith("-hidden"):
            text = "".join(o.get("data", {}).get("text/plain", "") for o in cell.outputs)
            got[name] = float(text)
    assert got == {f"{k.replace('.', '-')}-hidden": v for k, v in POINTS.items()}


def test_a_course_module_that_is_wrong_is_named(tmp_path: Path) -> None:
    (tmp_path / "exercises.py").write_text("EXERCISES = [1]\n")
    with pytest.raises(CourseError, match=r"exercises\.py: EXERCISES\[0\] must be a "):
        all_exercises(tmp_path)
    (tmp_path / "exercises.py").write_text(
        "from labkit.grading import Case, Exercise\n"
        "EXERCISES = [Exercise('c.f', reference=abs, cases=(Case((1,), hidden=True),))]\n")
    with pytest.raises(CourseError, match=r"c\.f, cases\[0\] has hidden=True"):
        all_exercises(tmp_path)
    (tmp_path / "exercises.py").write_text("EXERCISES = []\nLEAVE_OUT = ['basics.nope']\n")
    with pytest.raises(CourseError, match=r"LEAVE_OUT names 'basics\.nope'"):
        all_exercises(tmp_path)
    (tmp_path / "exercises.py").write_text("EXERCISES = []\nLEAVE_OUT = ['basics.lambert']\n")
    assert "basics.lambert" not in all_exercises(tmp_path)


@pytest.mark.slow
@pytest.mark.notebook
def test_labkit_grade_nbgrader_gives_the_courses_points(tmp_path: Path) -> None:
    """An nbgrader course whose folder holds the sample's exercises.py: labkit grade
    --nbgrader finds them from the masters in source/ and fills the gradebook with the
    course's points."""
    import os
    import subprocess
    import sys

    from nbgrader.api import Gradebook
    from samples import submission

    from labkit.grading.autograde.nbgrader_route import main
    from labkit.grading.notebook import cell_role, cell_source, grade_id, split_grade_id

    course = tmp_path / "course"
    (course / "source" / "ps1").mkdir(parents=True)
    shutil.copy(SAMPLE / "exercises.py", course / "exercises.py")
    shutil.copy(SAMPLE / "notebooks" / "sample.ipynb", course / "source" / "ps1")
    (course / "nbgrader_config.py").write_text(
        "c = get_config()\n"
        f"c.CourseDirectory.root = {str(course)!r}\n"
        "c.CourseDirectory.course_id = 'sample'\n"
        f"c.CourseDirectory.db_url = 'sqlite:///{course / 'gradebook.db'}'\n",
        encoding="utf-8")
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}"
                                 f"{os.environ.get('PATH', '')}"}
    done = subprocess.run([sys.executable, "-m", "nbgrader", "generate_assignment", "ps1",
                           "--force"], cwd=course, env=env, capture_output=True, text=True,
                          timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    released = json.loads((course / "release" / "ps1" / "sample.ipynb").read_text("utf-8"))
    master = json.loads((SAMPLE / "notebooks" / "sample.ipynb").read_text("utf-8"))
    solved = {split_grade_id(grade_id(c))[0]: cell_source(c) for c in master["cells"]
              if cell_role(c) == "solution"}
    for student, notebook in (("honest", submission(released, solved)), ("stub", released)):
        folder = course / "submitted" / student / "ps1"
        folder.mkdir(parents=True)
        (folder / "sample.ipynb").write_text(json.dumps(notebook), encoding="utf-8")
    assert main(["--nbgrader", str(course), "ps1", "--quiet", "--memory", "1024"]) == 0
    scores = {}
    with Gradebook(f"sqlite:///{course / 'gradebook.db'}", "sample") as gradebook:
        for handed in gradebook.assignment_submissions("ps1"):
            for notebook in handed.notebooks:
                for cell in notebook.grades:
                    scores[(handed.student.id, cell.name)] = cell.score
    hidden = {k: f"{k.replace('.', '-')}-hidden" for k in POINTS}
    assert {k: scores[("honest", cell)] for k, cell in hidden.items()} == POINTS
    assert {k: scores[("stub", cell)] for k, cell in hidden.items()} == dict.fromkeys(POINTS, 0)


def test_an_installed_package_registers_exercises_by_entry_point(tmp_path: Path,
                                                                  monkeypatch) -> None:
    """A distribution's entry point in the group labkit.exercises names a module whose
    EXERCISES join labkit's (here a package on sys.path, as pip would install it)."""
    import sys

    (tmp_path / "extra_course.py").write_text(
        "from labkit.grading import Case, Exercise\n"
        "EXERCISES = [Exercise('extra.double', reference=lambda x: 2 * x,\n"
        "                      cases=(Case((1.0,)),), points=1.5)]\n", encoding="utf-8")
    info = tmp_path / "extra_course-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: extra-course\nVersion: 1.0\n",
                                   encoding="utf-8")
    (info / "entry_points.txt").write_text("[labkit.exercises]\nextra = extra_course\n",
                                           encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setenv("LABKIT_COURSE", "")
    try:
        assert get_exercise("extra.double").points == 1.5
        assert "extra.double" in all_exercises(None)
    finally:
        sys.modules.pop("extra_course", None)


def test_a_shader_server_that_cannot_load_the_course_stops_the_grader(tmp_path: Path) -> None:
    """Rather than every shader scoring 'missing', the worker does not start and says why."""
    from labkit.grading.autograde.server_handle import ServerHandle

    (tmp_path / "exercises.py").write_text("raise RuntimeError('broken on purpose')\n")
    (tmp_path / "scratch").mkdir()
    worker = ServerHandle(tmp_path / "scratch", shaders=True, course=tmp_path)
    with pytest.raises(RuntimeError, match=r"could not load the shader exercises .*broken on "
                                           r"purpose"):
        worker.start()
    worker.close()
