"""Gradescope's route: the zip ``labkit assign --gradescope`` writes, run as Gradescope runs it.

The zip unpacks into a temp folder laid out as Gradescope's ``/autograder`` (moved there
with ``AUTOGRADER_ROOT``); ``setup.sh``'s Python part installs the wheel the zip carries,
built from this checkout, offline (its dependencies come from the test's own
environment); ``run_autograder`` then grades a full, a stub and a partial submission,
and its scores must be ``labkit grade``'s.
"""

from __future__ import annotations

import json
import os
import shutil
import stat
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest
from samples import SCORING_TABLE, submission

from labkit.cli import main as cli_main
from labkit.grading.autograde import grade
from labkit.grading.autograde.server_handle import Limits

pytestmark = pytest.mark.slow

MASTERS = Path(__file__).parents[2] / "golden" / "masters"
HIDDEN_INPUT_TEXTS = ("np.tile", "-0.6", "0.6, 0.0, 0.8", "BEGIN HIDDEN")
NAMES = ("full", "stub", "partial", "raises_after_a_pass", "leaks_inputs_by_type_name")


@pytest.fixture(scope="module")
def autograder(tmp_path_factory: pytest.TempPathFactory) -> dict:
    root = tmp_path_factory.mktemp("gradescope")
    assert cli_main(["assign", "--quiet", "--gradescope", str(MASTERS), str(root / "out")]) == 0
    archive = root / "out" / "fixture" / "gradescope" / "autograder.zip"
    gradescope = root / "autograder"  # what Gradescope calls /autograder
    with zipfile.ZipFile(archive) as opened:
        opened.extractall(gradescope / "source")
        modes = {i.filename: (i.external_attr >> 16) & 0o777 for i in opened.infolist()}
    for name in ("setup.sh", "run_autograder"):
        os.chmod(gradescope / "source" / name, modes[name])
    shutil.copy2(gradescope / "source" / "run_autograder", gradescope / "run_autograder")
    # The image's Python: a bare venv that sees this environment's packages (labkit's
    # dependencies) but not its labkit, so what grades is the wheel's labkit.
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(gradescope / "venv")],
                   check=True)
    site = next((gradescope / "venv" / "lib").glob("python3*/site-packages"))
    (site / "labkit-test-dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    env = {**os.environ, "AUTOGRADER_ROOT": str(gradescope), "LABKIT_SKIP_APT": "1",
           "LABKIT_SETUP_PYTHON": sys.executable,
           "LABKIT_PIP_OPTIONS": "--no-index --no-deps --ignore-installed"}
    setup = subprocess.run(["bash", str(gradescope / "source" / "setup.sh")], env=env,
                           capture_output=True, text=True, timeout=300)
    assert setup.returncode == 0, setup.stderr
    student = json.loads((root / "out" / "fixture" / "student" / "fixture.ipynb").read_text(
        "utf-8"))
    subs = root / "subs"
    subs.mkdir()
    results = {}
    for name in NAMES:
        cell = SCORING_TABLE[name][0]
        notebook = student if cell is None else submission(student, {"basics.lambert": cell})
        (subs / f"{name}.ipynb").write_text(json.dumps(notebook), encoding="utf-8")
        shutil.rmtree(gradescope / "submission", ignore_errors=True)
        (gradescope / "submission").mkdir()
        shutil.copy(subs / f"{name}.ipynb", gradescope / "submission" / "homework.ipynb")
        ran = subprocess.run([str(gradescope / "run_autograder")], env=env, cwd=root,
                             capture_output=True, text=True, timeout=300)
        assert ran.returncode == 0, ran.stderr
        results[name] = json.loads((gradescope / "results" / "results.json").read_text("utf-8"))
        assert f"{gradescope}/venv/" in ran.stdout  # graded by the wheel's labkit
    grade(root / "out" / "fixture" / "autograder", [subs], root / "labkit-results",
          limits=Limits(),
          progress=False)
    return {"root": root, "gradescope": gradescope, "env": env, "results": results,
            "modes": modes, "archive": archive}


def test_the_zip_holds_what_gradescope_runs(autograder: dict) -> None:
    names = set(autograder["modes"])
    assert {"setup.sh", "run_autograder", "setup_python.py", "requirements.lock",
            "autograder/manifest.json"} <= names
    (wheel,) = [n for n in names if n.endswith(".whl")]
    assert wheel.startswith("labkit-") and "/" not in wheel
    assert autograder["modes"]["run_autograder"] & stat.S_IXUSR
    setup = (autograder["gradescope"] / "source" / "setup.sh").read_text()
    assert "libosmesa6" in setup and "apt-get install" in setup


def test_it_grades_with_the_wheels_labkit(autograder: dict) -> None:
    python = autograder["gradescope"] / "venv" / "bin" / "python"
    where = subprocess.run([str(python), "-c", "import labkit; print(labkit.__file__)"],
                           capture_output=True, text=True, check=True,
                           cwd=autograder["gradescope"]).stdout
    assert where.startswith(str(autograder["gradescope"] / "venv")), where


@pytest.mark.parametrize("name", NAMES)
def test_gradescope_scores_are_labkit_grades(autograder: dict, name: str) -> None:
    data = autograder["results"][name]
    record = json.loads((autograder["root"] / "labkit-results" / name / "grade.json")
                        .read_text("utf-8"))
    assert data["score"] == pytest.approx(record["score"], abs=1e-6)
    _, status, points = SCORING_TABLE[name]
    assert (0 < data["score"] < 2) if points is None else data["score"] == points
    tests = data["tests"]
    assert [t["name"] for t in tests] == ["basics.lambert: public cases",
                                          "basics.lambert: hidden cases"]
    assert [t["visibility"] for t in tests] == ["visible", "after_published"]
    assert sum(t["score"] for t in tests) == pytest.approx(data["score"], abs=1e-5)
    assert sum(t["max_score"] for t in tests) == pytest.approx(2.0)
    assert all(isinstance(t["output"], str) and t["output"] for t in tests)
    assert tests[0]["output"].startswith(status)
    assert "hidden case" not in tests[0]["output"]  # the visible test says nothing of them
    text = json.dumps(data)
    for hidden in HIDDEN_INPUT_TEXTS:
        assert hidden not in text, hidden


def test_no_notebook_in_the_submission_scores_zero_with_a_reason(autograder: dict) -> None:
    gradescope = autograder["gradescope"]
    shutil.rmtree(gradescope / "submission", ignore_errors=True)
    (gradescope / "submission").mkdir()
    (gradescope / "submission" / "notes.txt").write_text("oops")
    subprocess.run([str(gradescope / "run_autograder")], env=autograder["env"], check=True,
                   capture_output=True, timeout=120)
    data = json.loads((gradescope / "results" / "results.json").read_text("utf-8"))
    assert data["score"] == 0 and data["tests"] == []
    assert "No notebook of this assignment was submitted" in data["output"]


def _run_autograder(autograder: dict, files: dict[str, str | None]) -> dict:
    """run_autograder on a submission of `files` (name -> a SCORING_TABLE entry, or None
    for a link to /dev/zero); its results.json."""
    gradescope = autograder["gradescope"]
    shutil.rmtree(gradescope / "submission", ignore_errors=True)
    shutil.rmtree(gradescope / "results", ignore_errors=True)
    for name, entry in files.items():
        target = gradescope / "submission" / name
        target.parent.mkdir(parents=True, exist_ok=True)
        if entry is None:
            os.symlink("/dev/zero", target)
        else:
            shutil.copy(autograder["root"] / "subs" / f"{entry}.ipynb", target)
    subprocess.run([str(gradescope / "run_autograder")], env=autograder["env"], check=True,
                   capture_output=True, timeout=300)
    return json.loads((gradescope / "results" / "results.json").read_text("utf-8"))


def test_three_uploads_of_one_notebook_score_it_once(autograder: dict) -> None:
    data = _run_autograder(autograder, {"fixture.ipynb": "full", "fixture (1).ipynb": "full",
                                        "copy/fixture.ipynb": "stub"})
    assert data["score"] == 2.0 and len(data["tests"]) == 2
    assert data["output"].count("another copy of fixture.ipynb") == 2, data["output"]


def test_a_link_to_dev_zero_is_not_read(autograder: dict) -> None:
    data = _run_autograder(autograder, {"fixture.ipynb": None, "mine.ipynb": "partial"})
    assert data["score"] == autograder["results"]["partial"]["score"]
    assert "fixture.ipynb was not graded: it is a symbolic link" in data["output"]


def test_the_zip_pins_what_it_was_built_with(autograder: dict) -> None:
    from importlib import metadata

    from labkit.grading.gradescope.lock import parse_lock

    pins = parse_lock((autograder["gradescope"] / "source" / "requirements.lock").read_text())
    assert pins["vtk"] == metadata.version("vtk") and pins["numpy"] == metadata.version("numpy")
    setup_python = (autograder["gradescope"] / "source" / "setup_python.py").read_text()
    assert '"--constraint"' in setup_python
