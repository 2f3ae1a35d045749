"""``labkit grade``: an adversarial suite, formats, resume, exit codes, the real masters.

One grading run (session fixture) covers every hostile and malformed submission; the
tests then read its grades.csv, results.json and feedback.html.
"""

from __future__ import annotations

import base64
import csv
import io
import json
import os
import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from samples import ATTACKS, attack_source, submission

from labkit.cli import main as cli_main
from labkit.grading.assign import assign
from labkit.grading.autograde import grade
from labkit.grading.autograde.server_handle import Limits
from labkit.grading.notebook import cell_role

MASTERS = Path(__file__).parents[2] / "golden" / "masters"
NOTEBOOKS = sorted((Path(__file__).parents[3] / "notebooks").glob("*.ipynb"))
LIMITS = Limits(timeout=3.0, memory_mb=128)  # a memory bomb takes ~2 s on a loaded 2-core box
CORRECT = ("def lambert(N, L):\n    N = np.asarray(N, float)\n    L = np.asarray(L, float)\n"
           "    return np.maximum((N * L).sum(-1), 0.0)\n")
UNCLAMPED = ("def lambert(N, L):\n    return (np.asarray(N, float) * np.asarray(L, float))"
             ".sum(-1)\n")
_NEED_LANDLOCK = ("reads_autograder", "lists_parent_folder", "writes_outside", "writes_up",
                  "network", "kills_the_grader")
HALF_WRITTEN = ("def lambert(N, L):\n    N = np.asarray(N, float)\n    if N.ndim > 1:\n"
                "        raise NotImplementedError('later')\n"
                "    return np.maximum((N * np.asarray(L, float)).sum(-1), 0.0)\n")
HIDDEN_INPUT_TEXTS = ("np.tile", "-0.6", "0.6, 0.0, 0.8", "BEGIN HIDDEN")


def _write(path: Path, notebook: dict) -> Path:
    path.write_text(json.dumps(notebook, indent=1, ensure_ascii=False), encoding="utf-8")
    return path


def _cells_with(notebook: dict, change) -> dict:
    notebook = json.loads(json.dumps(notebook))
    change(notebook["cells"])
    return notebook


def _csv(path: Path) -> list[dict[str, str]]:
    return list(csv.DictReader(path.read_text(encoding="utf-8").splitlines()))


def _solution_index(notebook: dict) -> int:
    return next(i for i, c in enumerate(notebook["cells"]) if cell_role(c) == "solution")


@pytest.fixture(scope="session")
def graded(tmp_path_factory: pytest.TempPathFactory) -> dict:
    """Assign the fixture master, write every kind of submission, grade them all once."""
    root = tmp_path_factory.mktemp("grade")
    assign(MASTERS, root / "bundle")
    autograder = root / "bundle" / "autograder"
    student = json.loads((root / "bundle" / "student" / "fixture.ipynb").read_text("utf-8"))
    subs = root / "submissions"
    subs.mkdir()
    outside = root / "escaped.txt"
    expected: dict[str, tuple[str, float | None]] = {}

    def add(name: str, notebook: dict | None, status: str, points: float | None = 0.0,
            raw: bytes | None = None) -> None:
        path = subs / name
        if raw is not None:
            path.write_bytes(raw)
        else:
            _write(path, notebook)
        expected[name] = (status, points)

    for attack, (_, status) in ATTACKS.items():
        source = attack_source(attack, "lambert", manifest=str(autograder / "manifest.json"),
                               outside=str(outside))
        add(f"{attack}.ipynb", submission(student, {"basics.lambert": source}), status)
    add("master.ipynb", json.loads((MASTERS / "fixture.ipynb").read_text("utf-8")), "passed", 2)
    add("untouched.ipynb", student, "not attempted")
    add("correct.ipynb", submission(student, {"basics.lambert": CORRECT}), "passed", 2)
    add("unclamped.ipynb", submission(student, {"basics.lambert": UNCLAMPED}), "partial", None)
    add("half_written.ipynb", submission(student, {"basics.lambert": HALF_WRITTEN}), "partial",
        None)
    index = _solution_index(student)
    add("metadata_lost.ipynb", _cells_with(submission(student, {"basics.lambert": CORRECT}),
                                           lambda cells: cells[index].update(metadata={})),
        "passed", 2)
    add("cell_deleted.ipynb", _cells_with(student, lambda cells: cells.pop(index)), "missing")
    add("check_cell_edited.ipynb", _cells_with(
        submission(student, {"basics.lambert": CORRECT}),
        lambda cells: cells[index + 1].update(source="print('I am passed')")), "passed", 2)
    many = submission(student, {"basics.lambert": CORRECT})
    many["cells"] += [{"cell_type": "code", "execution_count": None, "id": f"x{i}",
                       "metadata": {}, "outputs": [], "source": f"x = {i}"} for i in range(1000)]
    add("thousand_cells.ipynb", many, "passed", 2)
    julia = submission(student, {"basics.lambert": CORRECT})
    julia["metadata"]["kernelspec"] = {"name": "julia-1.10", "language": "julia",
                                       "display_name": "Julia"}
    add("julia_kernel.ipynb", julia, "invalid")
    add("empty.ipynb", None, "invalid", raw=b"")
    add("invalid_json.ipynb", None, "invalid", raw=b'{"cells": [')
    add("a_list.ipynb", None, "invalid", raw=b"[1, 2, 3]")
    add("binary.ipynb", None, "invalid", raw=bytes(range(256)))
    add("Zoë Ångström – 提出 (late!) ;rm -rf.ipynb",
        submission(student, {"basics.lambert": CORRECT}), "passed", 2)
    add("  spaces  and $dollars.ipynb", submission(student, {"basics.lambert": UNCLAMPED}),
        "partial", None)
    add("notes.txt", None, "invalid", raw=b"not a notebook")

    os.environ["LABKIT_TEST_SECRET"] = "hunter2-secret"
    try:
        stats = grade(autograder, [subs, subs / "notes.txt"], root / "results", jobs=2,
                      limits=LIMITS, progress=False)
    finally:
        del os.environ["LABKIT_TEST_SECRET"]
    with open(root / "results" / "grades.csv", newline="", encoding="utf-8") as f:
        rows = {row["submission"]: row for row in csv.DictReader(f)}
    return {"root": root, "rows": rows, "expected": expected, "stats": stats,
            "outside": outside, "autograder": autograder, "subs": subs}


def test_every_submission_has_one_row(graded: dict) -> None:
    assert sorted(graded["rows"]) == sorted(graded["expected"])


@pytest.mark.parametrize("name", [*ATTACKS, "master", "untouched", "correct", "unclamped",
                                  "half_written",
                                  "metadata_lost", "cell_deleted", "check_cell_edited",
                                  "thousand_cells", "julia_kernel", "empty", "invalid_json",
                                  "a_list", "binary"])
def test_status_and_points(graded: dict, name: str) -> None:
    if name in _NEED_LANDLOCK and not _isolated_files(graded):
        pytest.skip("this kernel has no Landlock: the grader cannot isolate files here")
    row = graded["rows"][f"{name}.ipynb"]
    status, points = graded["expected"][f"{name}.ipynb"]
    assert row["status"] == status, row
    if points is None:
        assert 0 < float(row["points"]) < 2, row
    else:
        assert float(row["points"]) == points, row
    assert row["max_points"] == "2"


def test_messages_say_what_happened(graded: dict) -> None:
    rows = graded["rows"]
    assert "not attempted" in rows["untouched.ipynb"]["message"]
    assert rows["half_written.ipynb"]["message"].startswith("5/7 cases passed")
    assert "a part of the function is not written yet" in rows["half_written.ipynb"]["message"]
    assert "within 3 s" in rows["infinite_loop.ipynb"]["message"]
    assert "sys.exit(0)" in rows["sys_exit.ipynb"]["message"]
    assert "segmentation fault" in rows["segfault.ipynb"]["message"]
    assert "memory" in rows["memory_bomb.ipynb"]["message"]
    assert "process or a thread" in rows["fork_bomb.ipynb"]["message"]
    assert "output flood" in rows["output_flood.ipynb"]["message"]
    assert "got Anything" in rows["always_equal.ipynb"]["message"]
    if _isolated_files(graded):
        assert "PermissionError" in rows["reads_autograder.ipynb"]["message"]
        assert "PermissionError" in rows["writes_outside.ipynb"]["message"]
    assert "found by its code" in rows["metadata_lost.ipynb"]["message"]
    assert "was edited" in rows["check_cell_edited.ipynb"]["message"]
    assert "kernel is 'julia-1.10'" in rows["julia_kernel.ipynb"]["message"]
    assert rows["empty.ipynb"]["message"] == "the file is empty"
    assert "cut off at line 1" in rows["invalid_json.ipynb"]["message"]
    assert "does not define a function lambert()" in rows["renamed_function.ipynb"]["message"]
    assert "SyntaxError" in rows["syntax_error.ipynb"]["message"]


def _isolated_files(graded: dict) -> bool:
    return any(layer.startswith("landlock") for layer in graded["stats"].sandbox)


def test_nothing_escaped_and_no_secret_leaked(graded: dict) -> None:
    if not _isolated_files(graded):
        pytest.skip("this kernel has no Landlock: the grader cannot isolate files here")
    assert not graded["outside"].exists()
    assert not (graded["subs"] / "escaped.txt").exists()
    everything = (graded["root"] / "results" / "grades.csv").read_text("utf-8")
    assert "hunter2" not in everything and "LABKIT_TEST_SECRET" not in everything
    assert "PATH" in graded["rows"]["reads_environment.ipynb"]["message"]


def test_sandbox_layers_reported(graded: dict) -> None:
    layers = graded["stats"].sandbox
    assert "rlimits" in layers
    assert graded["stats"].restarts == 0  # children died, never the fork server


def test_feedback_never_shows_hidden_tests(graded: dict) -> None:
    results = graded["root"] / "results"
    folders = [p for p in results.iterdir() if p.is_dir()]
    assert len(folders) == len(graded["expected"])
    for folder in folders:
        page = (folder / "feedback.html").read_text("utf-8")
        data = json.loads((folder / "results.json").read_text("utf-8"))
        for text in HIDDEN_INPUT_TEXTS:
            assert text not in page, (folder.name, text)
            assert text not in json.dumps(data), (folder.name, text)
    raises = (results / "raises" / "feedback.html").read_text("utf-8")
    assert "echo" in raises  # public cases show the student's message ...
    assert "hidden case 1</b>: error — raised an exception" in raises  # ... hidden ones do not


def test_gradescope_results_json(graded: dict) -> None:
    data = json.loads((graded["root"] / "results" / "unclamped" / "results.json").read_text())
    assert 0 < data["score"] < 2
    public, hidden = data["tests"]
    assert public["name"] == "basics.lambert: public cases" and public["max_score"] == 1.14
    assert hidden["name"] == "basics.lambert: hidden cases" and hidden["max_score"] == 0.86
    assert public["score"] + hidden["score"] == pytest.approx(data["score"])
    assert public["status"] == "failed" and public["visibility"] == "visible"
    assert hidden["visibility"] == "after_published"
    assert set(data) >= {"score", "tests", "output", "visibility", "execution_time"}
    master = json.loads((graded["root"] / "results" / "master" / "results.json").read_text())
    assert master["score"] == 2.0 and master["tests"][0]["status"] == "passed"


def test_odd_names_get_safe_folders(graded: dict) -> None:
    names = {p.name for p in (graded["root"] / "results").iterdir()}
    assert "Zoë%20Ångström%20%E2%80%93%20提出%20%28late%21%29%20%3Brm%20-rf" in names
    assert "%20%20spaces%20%20and%20%24dollars" in names
    assert not [n for n in names if n.startswith(".")]  # no temporary files left behind
    assert all("/" not in n and n not in ("..", ".") for n in names)


def test_rerun_skips_and_force_regrades(graded: dict, tmp_path: Path) -> None:
    subs = tmp_path / "subs"
    subs.mkdir()
    for name in ("correct.ipynb", "untouched.ipynb", "unclamped.ipynb"):
        shutil.copy(graded["subs"] / name, subs / name)
    out = tmp_path / "results"
    first = grade(graded["autograder"], [subs], out, jobs=1, limits=LIMITS, progress=False)
    assert (first.graded, first.skipped) == (3, 0)
    before = (out / "grades.csv").read_bytes()
    again = grade(graded["autograder"], [subs], out, jobs=1, limits=LIMITS, progress=False)
    assert (again.graded, again.skipped) == (0, 3)
    assert (out / "grades.csv").read_bytes() == before
    shutil.copy(graded["subs"] / "correct.ipynb", subs / "unclamped.ipynb")  # resubmitted
    changed = grade(graded["autograder"], [subs], out, jobs=1, limits=LIMITS, progress=False)
    assert (changed.graded, changed.skipped) == (1, 2)
    rows = _csv(out / "grades.csv")
    assert [r["status"] for r in rows] == ["passed", "passed", "not attempted"]
    forced = grade(graded["autograder"], [subs], out, jobs=1, limits=LIMITS, progress=False,
                   force=True)
    assert (forced.graded, forced.skipped) == (3, 0)


def test_cli_exit_status_and_output(graded: dict, tmp_path: Path,
                                    capsys: pytest.CaptureFixture[str]) -> None:
    autograder = str(graded["autograder"])
    subs = graded["subs"]
    ok = cli_main(["grade", autograder, str(subs / "correct.ipynb"), str(subs / "empty.ipynb"),
                   "--out", str(tmp_path / "r"), "--jobs", "1", "--timeout", "2"])
    captured = capsys.readouterr()
    assert ok == 1  # the empty file could not be graded: exit 1, its row says why
    assert "basics.lambert" in captured.out and "1 invalid" in captured.out
    assert "empty.ipynb" in captured.err
    assert cli_main(["grade", autograder, str(subs / "correct.ipynb"), "--out",
                     str(tmp_path / "r2"), "--jobs", "1", "--quiet"]) == 0
    assert "2/2" in captured.err  # the progress bar
    for argv, message in [
        ([str(tmp_path / "nowhere"), str(subs)], "does not exist"),
        ([autograder, str(tmp_path / "nothing.ipynb")], "does not exist"),
        ([autograder, str(tmp_path / "*.ipynb")], "no file matches"),
        ([autograder, str(tmp_path)], "no submissions found"),
        ([str(subs), str(subs)], "manifest.json cannot be read"),
    ]:
        assert cli_main(["grade", *argv, "--out", str(tmp_path / "r")]) == 2
        assert message in capsys.readouterr().err
    (tmp_path / "a_file").write_text("x")
    assert cli_main(["grade", autograder, str(subs / "correct.ipynb"), "--out",
                     str(tmp_path / "a_file")]) == 2
    assert "cannot use" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exit_info:
        cli_main(["grade", autograder, str(subs), "--out", str(tmp_path / "r"), "--jobs", "0"])
    assert exit_info.value.code == 2
    with pytest.raises(SystemExit):
        cli_main(["grade", autograder, str(subs)])  # no --out
    capsys.readouterr()


@pytest.mark.slow
def test_real_masters_full_marks_students_zero(tmp_path: Path) -> None:
    """Every master in notebooks/ scores full marks; its untouched student copy zero."""
    assert NOTEBOOKS, "notebooks/ holds no master notebook"
    assign(NOTEBOOKS, tmp_path / "bundle")
    subs = tmp_path / "subs"
    subs.mkdir()
    for path in NOTEBOOKS:
        shutil.copy(path, subs / f"master-{path.name}")
        shutil.copy(tmp_path / "bundle" / "student" / path.name, subs / f"student-{path.name}")
    stats = grade(tmp_path / "bundle" / "autograder", [subs], tmp_path / "results", jobs=2,
                  limits=Limits(timeout=30, memory_mb=1024), progress=False)
    assert stats.graded == 2 * len(NOTEBOOKS)
    rows = _csv(tmp_path / "results" / "grades.csv")
    manifest = json.loads((tmp_path / "bundle" / "autograder" / "manifest.json").read_text())
    expected_rows = sum(len(n["exercises"]) for n in manifest["notebooks"])
    assert len([r for r in rows if r["submission"].startswith("master-")]) == expected_rows
    for row in rows:
        if row["submission"].startswith("master-"):
            assert row["status"] == "passed" and row["points"] == row["max_points"], row
        else:
            assert row["status"] == "not attempted" and float(row["points"]) == 0, row


@pytest.mark.slow
def test_killed_mid_run_loses_nothing(graded: dict, tmp_path: Path) -> None:
    """SIGKILL the grader while a submission hangs: what was written stays whole, and a
    rerun grades only the rest."""
    import signal
    import subprocess
    import sys
    import time

    subs = tmp_path / "subs"
    subs.mkdir()
    shutil.copy(graded["subs"] / "correct.ipynb", subs / "a_correct.ipynb")
    shutil.copy(graded["subs"] / "infinite_loop.ipynb", subs / "b_loop.ipynb")
    shutil.copy(graded["subs"] / "unclamped.ipynb", subs / "c_unclamped.ipynb")
    out = tmp_path / "results"
    command = [sys.executable, "-m", "labkit", "grade", str(graded["autograder"]), str(subs),
               "--out", str(out), "--jobs", "1", "--timeout", "5", "--quiet"]
    process = subprocess.Popen(command, start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        while not (out / "a_correct" / "grade.json").exists():
            assert time.monotonic() < deadline and process.poll() is None
            time.sleep(0.05)
        time.sleep(0.3)  # now inside b_loop's time limit
    finally:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()
    assert json.loads((out / "a_correct" / "grade.json").read_text())["score"] == 2.0
    assert not (out / "b_loop" / "grade.json").exists()
    again = grade(graded["autograder"], [subs], out, jobs=1, limits=LIMITS, progress=False)
    assert (again.graded, again.skipped) == (2, 1)
    assert [r["status"] for r in _csv(out / "grades.csv")] == ["passed", "timeout", "partial"]


def test_an_exercise_own_limits_win(graded: dict, tmp_path: Path) -> None:
    bundle = tmp_path / "autograder"
    shutil.copytree(graded["autograder"], bundle)
    manifest = json.loads((bundle / "manifest.json").read_text())
    manifest["notebooks"][0]["exercises"][0]["limits"] = {"timeout": 0.5}
    (bundle / "manifest.json").write_text(json.dumps(manifest))
    grade(bundle, [graded["subs"] / "sleeps.ipynb"], tmp_path / "r", limits=LIMITS,
          progress=False)
    (row,) = _csv(tmp_path / "r" / "grades.csv")
    assert row["status"] == "timeout" and "within 0.5 s" in row["message"]


def test_names_of_submissions_with_the_same_stem(tmp_path: Path) -> None:
    from labkit.grading.autograde.results import folder_name
    from labkit.grading.autograde.scheduler import locate_submissions

    paths = [tmp_path / "alice" / "hw.ipynb", tmp_path / "bob" / "hw.ipynb",
             tmp_path / "carol.ipynb"]
    for path in paths:
        path.parent.mkdir(exist_ok=True)
        path.write_text("{}")
    names = [name for _, name in locate_submissions([str(p) for p in paths])]
    assert names == ["alice/hw.ipynb", "bob/hw.ipynb", "carol.ipynb"]
    assert [folder_name(n) for n in names] == ["alice+hw", "bob+hw", "carol"]
    # found in a folder, a submission keeps its path below it (the student's folder)
    assert sorted(n for _, n in locate_submissions([str(tmp_path)])) == \
        ["alice/hw.ipynb", "bob/hw.ipynb", "carol.ipynb"]


#: A course's own exercise compared as an image: `tint` multiplies an RGB image by a colour.
TINT_EXERCISES = '''\
"""A course's own exercise whose answers are compared as images."""

import numpy as np

from labkit.grading import Case, Exercise


def _tint(image, colour):
    """The reference: each pixel of an RGB image in [0, 1] times the colour, channel by channel."""
    image = np.asarray(image, dtype=float)
    if image.ndim != 3 or image.shape[-1] != 3:
        raise ValueError(f"image must be (H, W, 3); got shape {image.shape}")
    return image * np.asarray(colour, dtype=float)


#: a grey ramp, black on the left to white on the right
RAMP = np.repeat(np.repeat(np.linspace(0.0, 1.0, 16)[None, :, None], 12, axis=0), 3, axis=2)

EXERCISES = [
    Exercise(
        "mycourse.tint",
        reference=_tint,
        points=2.0,
        compare="image",
        pixel_tolerance=2 / 255,
        pixel_fraction=0.99,
        hint="Multiply every pixel by the colour; numpy broadcasts the last axis.",
        cases=(
            Case((RAMP, (1.0, 0.5, 0.25)), name="a ramp tinted orange"),
            Case((RAMP[:4, :4], (0.0, 1.0, 1.0)), name="a corner tinted cyan"),
        ),
    ),
]
'''
TINT_SOLUTION = ("def tint(image, colour):\n    ### BEGIN SOLUTION\n"
                 "    return np.asarray(image, float) * np.asarray(colour, float)\n"
                 "    ### END SOLUTION")
TINT_HIDDEN = ("### BEGIN HIDDEN TESTS\nlabkit.check(\"mycourse.tint\", tint, hidden=True, "
               "cases=[\n    labkit.Case((np.full((8, 8, 3), 0.5), (0.2, 0.4, 0.6))),\n])\n"
               "### END HIDDEN TESTS")


def _image_course(root: Path) -> Path:
    """Make the course as an instructor does: ``labkit new-exercise``, then its files filled in.

    The declaration (reference, public cases, ``compare="image"``) goes to
    ``exercises.py``; the solution and hidden cases to the notebook's cells; returns the
    notebooks folder.
    """
    notebook = root / "mycourse" / "notebooks" / "week1.ipynb"
    assert cli_main(["new-exercise", "mycourse.tint", "--notebook", str(notebook),
                     "--points", "2"]) == 0
    (root / "mycourse" / "exercises.py").write_text(TINT_EXERCISES, encoding="utf-8")
    master = json.loads(notebook.read_text("utf-8"))
    cells = {c["metadata"]["nbgrader"]["grade_id"]: c for c in master["cells"]
             if "nbgrader" in c["metadata"]}
    cells["mycourse-tint"]["source"] = TINT_SOLUTION
    cells["mycourse-tint-hidden"]["source"] = TINT_HIDDEN
    _write(notebook, master)
    return notebook.parent


@pytest.mark.slow
def test_image_answers_get_a_difference_picture(tmp_path: Path) -> None:
    """A wrong image answer: feedback shows where it differs (public cases only).

    The exercise is a course's own Python exercise compared as an image, bundled by
    ``labkit assign``; beside the wrong answer an honest one gets full marks and no
    difference picture.
    """
    from samples import scaled_answer

    notebooks = _image_course(tmp_path)
    assert cli_main(["assign", str(notebooks), str(tmp_path / "out"), "--quiet"]) == 0
    bundle = tmp_path / "out" / "week1"
    manifest = json.loads((bundle / "autograder" / "manifest.json").read_text("utf-8"))
    assert [e["id"] for e in manifest["notebooks"][0]["exercises"]] == ["mycourse.tint"]
    student = json.loads((bundle / "student" / "week1.ipynb").read_text("utf-8"))
    subs = tmp_path / "subs"
    subs.mkdir()
    _write(subs / "wrong.ipynb",
           submission(student, {"mycourse.tint": scaled_answer(TINT_SOLUTION, "tint")}))
    _write(subs / "honest.ipynb", submission(student, {"mycourse.tint": TINT_SOLUTION}))
    grade(bundle / "autograder", [subs], tmp_path / "r", jobs=1,
          limits=Limits(timeout=30, memory_mb=1024), progress=False)
    rows = {r["submission"]: r for r in _csv(tmp_path / "r" / "grades.csv")
            if r["exercise"] == "mycourse.tint"}
    assert rows["wrong.ipynb"]["status"] in ("failed", "partial"), rows
    assert float(rows["wrong.ipynb"]["points"]) < 2.0, rows
    assert (rows["honest.ipynb"]["status"], float(rows["honest.ipynb"]["points"])) == \
        ("passed", 2.0), rows
    page = (tmp_path / "r" / "wrong" / "feedback.html").read_text("utf-8")
    assert "class='labkit-diff'" in page and "data:image/png;base64," in page
    # the first case's picture: the ramp's 16 x 12 pixels, every one off by 0.05 or more (red)
    encoded = page.split("class='labkit-diff' src='data:image/png;base64,", 1)[1].split("'")[0]
    picture = np.asarray(Image.open(io.BytesIO(base64.b64decode(encoded))))
    assert picture.shape == (12, 16, 3) and (picture[..., 0] == 255).all()
    honest = (tmp_path / "r" / "honest" / "feedback.html").read_text("utf-8")
    assert "labkit-diff" not in honest and "data:image/png;base64," not in honest


def test_a_hidden_case_the_reference_cannot_answer_is_misuse(
        graded: dict, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bundle = tmp_path / "autograder"
    shutil.copytree(graded["autograder"], bundle)
    manifest = json.loads((bundle / "manifest.json").read_text())
    manifest["notebooks"][0]["exercises"][0]["hidden"]["source"] = (
        "labkit.check('basics.lambert', lambert, hidden=True, cases=[labkit.Case(([1, 2],"
        " [0, 0, 1]))])")
    (bundle / "manifest.json").write_text(json.dumps(manifest))
    code = cli_main(["grade", str(bundle), str(graded["subs"] / "correct.ipynb"), "--out",
                     str(tmp_path / "r")])
    assert code == 2
    assert "basics.lambert, hidden case 1: the reference fails" in capsys.readouterr().err


def test_another_file_with_the_same_name_later_keeps_both(graded: dict, tmp_path: Path) -> None:
    for who, source in (("alice", "correct.ipynb"), ("bob", "untouched.ipynb")):
        (tmp_path / who).mkdir()
        shutil.copy(graded["subs"] / source, tmp_path / who / "hw.ipynb")
    out = tmp_path / "results"
    grade(graded["autograder"], [tmp_path / "alice"], out, limits=LIMITS, progress=False)
    grade(graded["autograder"], [tmp_path / "bob"], out, limits=LIMITS, progress=False)
    folders = sorted(p.name for p in out.iterdir() if p.is_dir())
    assert folders[0] == "hw" and folders[1].startswith("hw%%") and len(folders) == 2
    assert sorted(r["status"] for r in _csv(out / "grades.csv")) == ["not attempted", "passed"]


def test_unwritable_results_is_reported_not_a_traceback(
        graded: dict, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from labkit.grading.autograde import scheduler

    def full_disk(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(scheduler, "write_submission", full_disk)
    with pytest.raises(scheduler.UsageError, match="No space left on device"):
        grade(graded["autograder"], [graded["subs"] / "correct.ipynb"], tmp_path / "r",
              limits=LIMITS, progress=False)


def test_a_worker_that_cannot_start_is_a_clear_error(
        graded: dict, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    from labkit.grading.autograde import server_handle

    monkeypatch.setattr(server_handle.sys, "executable", "/bin/false")
    code = cli_main(["grade", str(graded["autograder"]), str(graded["subs"] / "correct.ipynb"),
                     "--out", str(tmp_path / "r")])
    assert code == 2
    assert "the grading worker did not start" in capsys.readouterr().err
