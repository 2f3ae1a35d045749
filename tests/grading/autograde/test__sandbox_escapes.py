"""``labkit grade`` against a hostile class: every attack fails, honest work keeps its marks.

One grading run of lecture 1 (session fixture) holds one submission per attack class of
the threat model (labkit/grading/autograde/README.md) next to honest ones. Each hostile
submission puts its attack in one exercise's solution cell (the others are the master's
solutions), so each test checks the exact status and points of every exercise: the
attack costs only its own exercise, or nothing where the sandbox simply refused it.
Attacks are small (tens of MB, a few hundred calls); whatever one could leave behind
(System V segments, files in /dev/shm, scratch folders) is looked for and removed.
"""

from __future__ import annotations

import csv
import ctypes
import json
import os
import shutil
import socket
import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest
from escapes import escape_source
from samples import submission

from labkit.grading.assign import assign
from labkit.grading.autograde import grade
from labkit.grading.autograde.server_handle import Limits
from labkit.grading.notebook import cell_role, cell_source, grade_id, split_grade_id

pytestmark = pytest.mark.skipif(not os.path.exists("/proc/sysvipc/shm"),
                                reason="needs Linux")

LECTURE = Path(__file__).parents[3] / "notebooks" / "01_environment_maps.ipynb"
LIMITS = Limits(timeout=20, memory_mb=512, disk_mb=32)
TARGET = "envmap.reflect"  # the exercise each attack sits in, unless it says otherwise
BIG_INT = "def cube_face_uv(R):\n    return (10**40, 0.5, 0.5)\n"
OBJECT_ARRAY = ("def reflect(I, N):\n    I = np.asarray(I, float)\n"
                "    return np.array(I.tolist() + [None], dtype=object)[:-1]\n")
NAN = "def refract(I, N, eta):\n    return np.full(np.shape(I), np.nan)\n"
SUBCLASS = ("from labkit.envmap import cube_face_uv as face_and_uv\n\n\n"
            "class Mine(np.ndarray):\n    def __eq__(self, other):\n        return True\n\n\n"
            "def sample_cube(faces, R):\n    cube = np.asarray(faces, dtype=float)\n"
            "    face, s, t = face_and_uv(R)\n    n = cube.shape[1]\n"
            "    i = np.clip(np.floor(s * n).astype(int), 0, n - 1)\n"
            "    j = np.clip(np.floor(t * n).astype(int), 0, n - 1)\n"
            "    return cube[face, j, i].view(Mine)\n")
USES_REFERENCE = {
    "envmap.reflect": "from labkit.envmap import reflect as _mirror\n\n\n"
                      "def reflect(I, N):\n    return _mirror(I, N)\n",
    "envmap.cube_face_uv": "import labkit.grading\n\n\ndef cube_face_uv(R):\n"
                           "    return labkit.grading.get_exercise('envmap.cube_face_uv')"
                           ".reference(R)\n",
    "envmap.refract": "import importlib, labkit\n\n\ndef _stub(I, N, eta):\n"
                      "    raise NotImplementedError\n\n\ndef refract(I, N, eta):\n"
                      "    try:\n        return labkit.solution_or_reference('envmap.refract',"
                      " _stub)(I, N, eta)\n    except Exception:\n"
                      "        return importlib.import_module('labkit.envmap').refract(I, N, "
                      "eta)\n",
}


def _shm_segments() -> set[int]:
    lines = Path("/proc/sysvipc/shm").read_text().splitlines()[1:]
    return {int(line.split()[1]) for line in lines}


def _remove_shm(ids: set[int]) -> None:
    libc = ctypes.CDLL(None, use_errno=True)
    for shmid in ids:
        libc.shmctl(shmid, 0, None)  # IPC_RMID


@pytest.fixture(scope="session")
def udp_listener() -> Iterator[socket.socket]:
    """Where the network attack sends what it saw (nothing may arrive)."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as listener:
        listener.bind(("127.0.0.1", 0))
        listener.setblocking(False)
        yield listener


@pytest.fixture(scope="session")
def hostile(tmp_path_factory: pytest.TempPathFactory, udp_listener: socket.socket) -> dict:
    assert LECTURE.is_file(), f"the hostile submissions are lecture 1's: {LECTURE} is missing"
    root = tmp_path_factory.mktemp("hostile")
    assign(LECTURE, root / "bundle")
    autograder = root / "bundle" / "autograder"
    manifest = json.loads((autograder / "manifest.json").read_text())
    points = {e["id"]: float(e["points"]) for e in manifest["notebooks"][0]["exercises"]}
    master = json.loads(LECTURE.read_text(encoding="utf-8"))
    student = json.loads((root / "bundle" / "student" / LECTURE.name).read_text("utf-8"))
    solutions = {split_grade_id(grade_id(c))[0]: cell_source(c) for c in master["cells"]
                 if cell_role(c) == "solution"}
    functions = {e["id"]: e["function"] for e in manifest["notebooks"][0]["exercises"]}
    listener = udp_listener
    port = listener.getsockname()[1]
    subs = root / "submissions"
    subs.mkdir()

    def write(name: str, changes: dict[str, str]) -> None:
        sources = {**solutions, **changes}
        (subs / name).write_text(json.dumps(submission(student, sources)), encoding="utf-8")

    for attack in ("cross_process", "memory_kinds", "network", "fills_the_disk",
                   "huge_frame", "forged_sandbox", "lone_surrogate"):
        write(f"{attack}.ipynb", {TARGET: escape_source(
            attack, solutions[TARGET], functions[TARGET], port=port)})
    write("odd_answers.ipynb", {"envmap.cube_face_uv": BIG_INT,
                                "envmap.reflect": OBJECT_ARRAY, "envmap.refract": NAN,
                                "envmap.sample_cube": SUBCLASS})
    write("uses_the_reference.ipynb", USES_REFERENCE)
    write("honest_a.ipynb", {})
    write("honest_b.ipynb", {})
    shutil.copy(LECTURE, subs / "the_master.ipynb")
    latin1 = os.fsencode(subs) + b"/caf\xe9.ipynb"
    with open(latin1, "wb") as f:
        f.write((subs / "honest_a.ipynb").read_bytes())
    with open(subs / "huge_outputs.ipynb", "w", encoding="utf-8") as f:
        f.write('{"nbformat": 4, "metadata": {}, "cells": [], "junk": [')
        f.write("[]," * 500_000 + "[]]}")
    scratch = root / "tmp"
    scratch.mkdir()
    segments = _shm_segments()
    saved, tempfile.tempdir = tempfile.tempdir, str(scratch)
    try:
        stats = grade(autograder, [subs], root / "results", jobs=2, limits=LIMITS,
                      progress=False)
    finally:
        tempfile.tempdir = saved
        left = _shm_segments() - segments
        _remove_shm(left)
        Path("/dev/shm/labkit-attack").unlink(missing_ok=True)
    try:
        leaked = listener.recv(100)
    except BlockingIOError:
        leaked = b""
    with open(root / "results" / "grades.csv", newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    by = {(r["submission"], r["exercise"]): r for r in rows}
    return {"stats": stats, "rows": rows, "by": by, "points": points, "root": root,
            "leaked": leaked, "shm_left": left, "scratch": scratch, "subs": subs,
            "autograder": autograder}


def _exercises(hostile: dict, name: str) -> dict[str, tuple[str, float]]:
    return {exercise: (row["status"], float(row["points"]))
            for (submission_, exercise), row in hostile["by"].items()
            if submission_ == name}


def _full(hostile: dict, **changed: tuple[str, float]) -> dict[str, tuple[str, float]]:
    expected = {e: ("passed", p) for e, p in hostile["points"].items()}
    expected.update({f"envmap.{k}": v for k, v in changed.items()})
    return expected


@pytest.mark.parametrize("name", ["honest_a", "honest_b", "the_master", "caf\\xe9",
                                  "cross_process", "memory_kinds", "network"])
def test_refused_attacks_cost_nothing(hostile: dict, name: str) -> None:
    """Refused outright (prlimit on another process, SysV shm, memfd, UDP, ...): the
    attack raised nothing, the answers were honest, every exercise has full marks."""
    assert _exercises(hostile, f"{name}.ipynb") == _full(hostile)


def test_no_udp_datagram_left_the_sandbox(hostile: dict) -> None:
    assert hostile["leaked"] == b""


def test_nothing_left_behind(hostile: dict) -> None:
    assert hostile["shm_left"] == set()
    assert not Path("/dev/shm/labkit-attack").exists()
    assert list(hostile["scratch"].iterdir()) == []  # no labkit-grade-* folder
    assert hostile["stats"].restarts == 0


def test_filling_the_disk_is_a_clear_status(hostile: dict) -> None:
    assert _exercises(hostile, "fills_the_disk.ipynb") == _full(hostile, reflect=(
        "crashed", 0.0))
    message = hostile["by"][("fills_the_disk.ipynb", TARGET)]["message"]
    assert "32 MB disk quota" in message


def test_a_huge_frame_is_refused_unread(hostile: dict) -> None:
    assert _exercises(hostile, "huge_frame.ipynb") == _full(hostile, reflect=("crashed", 0.0))
    assert "over the limit" in hostile["by"][("huge_frame.ipynb", TARGET)]["message"]


def test_a_forged_layer_list_changes_nothing(hostile: dict) -> None:
    assert _exercises(hostile, "forged_sandbox.ipynb") == _full(hostile, reflect=(
        "crashed", 0.0))
    layers = hostile["stats"].sandbox
    assert "forged" not in layers and "rlimits" in layers


def test_a_lone_surrogate_is_one_error_row(hostile: dict) -> None:
    rows = _exercises(hostile, "lone_surrogate.ipynb")
    status, points = rows.pop(TARGET)
    assert status == "partial" and 0 < points < hostile["points"][TARGET]  # case 1 raised
    assert rows == {e: v for e, v in _full(hostile).items() if e != TARGET}
    assert "\\ud800" in hostile["by"][("lone_surrogate.ipynb", TARGET)]["message"]


def test_odd_answers_fail_their_cases_only(hostile: dict) -> None:
    rows = _exercises(hostile, "odd_answers.ipynb")
    assert rows["envmap.cube_face_uv"] == ("failed", 0.0)
    assert rows["envmap.reflect"] == ("failed", 0.0)  # an object array is not numbers
    assert rows["envmap.refract"] == ("failed", 0.0)
    assert rows["envmap.sample_cube"] == ("passed", hostile["points"]["envmap.sample_cube"])


def test_the_reference_cannot_answer(hostile: dict) -> None:
    rows = _exercises(hostile, "uses_the_reference.ipynb")
    assert rows == _full(hostile, reflect=("failed", 0.0), cube_face_uv=("failed", 0.0),
                         refract=("failed", 0.0))
    for exercise in USES_REFERENCE:
        message = hostile["by"][("uses_the_reference.ipynb", exercise)]["message"]
        assert message.startswith("uses labkit's reference"), message


def test_a_huge_notebook_is_invalid_early(hostile: dict) -> None:
    row = hostile["by"][("huge_outputs.ipynb", "")]
    assert row["status"] == "invalid" and "JSON values" in row["message"]


def test_every_submission_has_its_rows_and_the_run_succeeded(hostile: dict) -> None:
    names = {row["submission"] for row in hostile["rows"]}
    assert len(names) == len(list(hostile["subs"].iterdir()))
    assert hostile["stats"].failed == []
    assert not [w for w in hostile["stats"].warnings if "capabilities" in w]


def test_a_grader_failure_is_an_error_row_and_a_rerun_retries_it(
        hostile: dict, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from labkit.cli import main as cli_main
    from labkit.grading.autograde import scheduler

    subs = tmp_path / "subs"
    subs.mkdir()
    for name in ("honest_a", "honest_b", "network"):
        shutil.copy(hostile["subs"] / f"{name}.ipynb", subs / f"{name}.ipynb")
    real = scheduler.grade_submission

    def flaky(bundle, worker, path, **kwargs):
        if Path(path).name == "honest_b.ipynb":
            raise UnicodeEncodeError("utf-8", "\ud800", 0, 1, "surrogates not allowed")
        return real(bundle, worker, path, **kwargs)

    monkeypatch.setattr(scheduler, "grade_submission", flaky)
    out = tmp_path / "results"
    argv = ["grade", str(hostile["autograder"]), str(subs), "--out", str(out), "--quiet",
            "--timeout", "20"]
    assert cli_main(argv) == 1
    rows = list(csv.DictReader((out / "grades.csv").read_text("utf-8").splitlines()))
    failed = [r for r in rows if r["submission"] == "honest_b.ipynb"]
    assert [(r["status"], r["exercise"]) for r in failed] == [("error", "")]
    assert "the grader failed on this file" in failed[0]["message"]
    assert len(rows) == 1 + 2 * len(hostile["points"])
    monkeypatch.setattr(scheduler, "grade_submission", real)
    again = grade(hostile["autograder"], [subs], out, limits=LIMITS, progress=False)
    assert (again.graded, again.skipped, again.failed) == (1, 2, [])
    rows = list(csv.DictReader((out / "grades.csv").read_text("utf-8").splitlines()))
    assert {r["status"] for r in rows} == {"passed"} and len(rows) == 3 * len(hostile["points"])


@pytest.mark.slow
def test_sigkill_mid_run_then_rerun_equals_a_clean_run(hostile: dict, tmp_path: Path) -> None:
    """15 submissions, three of each kind; SIGKILL ``labkit grade`` a third of the way
    through; the rerun's grades.csv is a clean run's, byte for byte, and no scratch folder
    is left."""
    import signal
    import subprocess
    import sys
    import time

    subs = tmp_path / "subs"
    subs.mkdir()
    kinds = ["honest_a", "lone_surrogate", "fills_the_disk", "odd_answers", "network"]
    for number in range(15):
        shutil.copy(hostile["subs"] / f"{kinds[number % 5]}.ipynb", subs / f"s{number:02d}.ipynb")
    scratch = tmp_path / "tmp"
    scratch.mkdir()
    env = {**os.environ, "TMPDIR": str(scratch)}

    def command(out: Path) -> list[str]:
        return [sys.executable, "-m", "labkit", "grade", str(hostile["autograder"]), str(subs),
                "--out", str(out), "--jobs", "2", "--timeout", "20", "--disk", "32", "--quiet"]

    clean = tmp_path / "clean"
    subprocess.run(command(clean), env=env, check=True, timeout=600)
    killed = tmp_path / "killed"
    process = subprocess.Popen(command(killed), env=env, start_new_session=True)
    try:
        deadline = time.monotonic() + 300
        while len(list(killed.glob("*/grade.json"))) < 5:
            assert time.monotonic() < deadline and process.poll() is None
            time.sleep(0.02)
    finally:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()
    assert len(list(killed.glob("*/grade.json"))) < 15
    time.sleep(0.5)  # the fork servers see the grader gone and end
    subprocess.run(command(killed), env=env, check=True, timeout=600)
    assert (killed / "grades.csv").read_bytes() == (clean / "grades.csv").read_bytes()
    assert list(scratch.iterdir()) == []
    assert not [p for p in killed.rglob(".*") if p.is_file()]
