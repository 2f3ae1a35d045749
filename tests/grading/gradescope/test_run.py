"""What run_autograder grades, and the lock it grades under (no grading run here).

The notebooks to grade are picked from a Gradescope submission folder: one per notebook
of the bundle, regular files only, never read past the size cap. Every run leaves a
results.json, a failure scoring 0 with its reason. The lock pins labkit's dependencies
as installed, and a grader whose rendering or grading packages differ refuses.
"""

from __future__ import annotations

import json
import os
import signal
from collections.abc import Iterator
from importlib import metadata
from pathlib import Path

import pytest

from labkit.grading.gradescope import run as gradescope_run
from labkit.grading.gradescope.lock import (
    LOCK_NAME,
    lock_text,
)
from labkit.grading.gradescope.run import select_notebooks

ONE = [{"name": "01_environment_maps", "exercises": []}]


def _notebook(function: str = "reflect") -> bytes:
    cell = {"cell_type": "code", "source": f"def {function}(x):\n    return x\n",
            "metadata": {}, "outputs": [], "execution_count": None}
    return json.dumps({"nbformat": 4, "nbformat_minor": 5, "metadata": {},
                       "cells": [cell]}).encode()


@pytest.fixture
def alarm() -> Iterator[None]:
    """Fail, rather than hang, when something blocks on a device or a pipe."""
    def stop(*_: object) -> None:
        raise TimeoutError("select_notebooks blocked")

    previous = signal.signal(signal.SIGALRM, stop)
    signal.alarm(20)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, previous)


def _select(submission: Path, tmp_path: Path, notebooks=ONE, **kwargs
            ) -> tuple[list[Path], list[str]]:
    scratch = tmp_path / "scratch"
    scratch.mkdir(exist_ok=True)
    return select_notebooks(submission, notebooks, scratch, **kwargs)


def test_the_same_notebook_three_times_is_graded_once(tmp_path: Path) -> None:
    sub = tmp_path / "submission"
    (sub / "old").mkdir(parents=True)
    for name in ("01_environment_maps (1).ipynb", "old/01_environment_maps.ipynb",
                 "01_environment_maps.ipynb"):
        (sub / name).write_bytes(_notebook())
    copies, notes = _select(sub, tmp_path)
    assert [c.name for c in copies] == ["01_environment_maps.ipynb"]
    assert len(notes) == 2 and all("another copy of 01_environment_maps.ipynb" in n
                                   and "01_environment_maps.ipynb was graded" in n
                                   for n in notes), notes
    assert {n.split(" was not graded")[0] for n in notes} == {
        "01_environment_maps (1).ipynb", "old/01_environment_maps.ipynb"}


def test_a_renamed_notebook_is_matched_by_what_it_holds(tmp_path: Path) -> None:
    def entry(name: str, function: str) -> dict:
        return {"name": name, "locked_cells": [], "exercises": [
            {"id": f"{name}.{function}", "function": function, "solution_cell": function}]}

    two = [entry("a", "alpha"), entry("b", "beta")]
    sub = tmp_path / "submission"
    sub.mkdir()
    (sub / "homework.ipynb").write_bytes(_notebook("beta"))
    (sub / "a.ipynb").write_bytes(_notebook("alpha"))
    (sub / "b.ipynb").write_bytes(_notebook("beta"))
    copies, notes = _select(sub, tmp_path, notebooks=two)
    assert sorted(c.name for c in copies) == ["a.ipynb", "b.ipynb"]
    assert copies[[c.name for c in copies].index("b.ipynb")].read_bytes() == _notebook("beta")
    assert notes == ["homework.ipynb was not graded: it is another copy of b.ipynb, and "
                     "b.ipynb was graded"]


def test_links_devices_and_pipes_are_never_read(tmp_path: Path, alarm: None) -> None:
    sub = tmp_path / "submission"
    sub.mkdir()
    os.symlink("/dev/zero", sub / "01_environment_maps.ipynb")
    os.symlink("/", sub / "everything.ipynb")
    os.symlink("/", sub / "root")  # a linked folder: not walked into
    os.mkfifo(sub / "pipe.ipynb")
    (sub / "mine.ipynb").write_bytes(_notebook())
    copies, notes = _select(sub, tmp_path)
    assert [c.read_bytes() for c in copies] == [_notebook()]
    text = "\n".join(notes)
    assert "01_environment_maps.ipynb was not graded: it is a symbolic link" in text
    assert "everything.ipynb was not graded: it is a symbolic link" in text
    assert "pipe.ipynb was not graded: it is not a regular file" in text
    assert len(notes) == 3, notes  # nothing from inside the linked folder


def test_only_a_link_to_dev_zero_scores_zero_with_the_reason(tmp_path: Path, alarm: None
                                                             ) -> None:
    root = _root(tmp_path)
    os.symlink("/dev/zero", root / "submission" / "01_environment_maps.ipynb")
    data = gradescope_run.run(root)
    saved = json.loads((root / "results" / "results.json").read_text("utf-8"))
    assert saved == data and data["score"] == 0 and data["tests"] == []
    assert "No notebook of this assignment was submitted" in data["output"]
    assert "it is a symbolic link" in data["output"]


def test_nothing_is_read_past_the_size_cap(tmp_path: Path) -> None:
    sub = tmp_path / "submission"
    sub.mkdir()
    (sub / "01_environment_maps.ipynb").write_bytes(_notebook() + b" " * 5000)
    (sub / "small.ipynb").write_bytes(_notebook())
    copies, notes = _select(sub, tmp_path, cap=4096)
    assert [c.read_bytes() for c in copies] == [_notebook()]
    assert notes == ["01_environment_maps.ipynb was not graded: it is 5.2 kB; notebooks "
                     "over 4.1 kB are not graded"]


def _root(tmp_path: Path) -> Path:
    """An /autograder laid out as Gradescope does, with a bundle of one notebook and a
    lock of this environment."""
    root = tmp_path / "autograder"
    (root / "source" / "autograder").mkdir(parents=True)
    (root / "submission").mkdir()
    manifest = {"format": 1, "notebooks": ONE}
    (root / "source" / "autograder" / "manifest.json").write_text(json.dumps(manifest))
    (root / "source" / LOCK_NAME).write_text(lock_text())
    return root


def test_results_json_is_there_before_grading_starts(tmp_path: Path,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    root = _root(tmp_path)
    seen = {}

    def grade(root: Path, scratch: Path, **_: object) -> dict:
        seen.update(json.loads((root / "results" / "results.json").read_text("utf-8")))
        raise RuntimeError("the worker could not start")

    monkeypatch.setattr(gradescope_run, "_grade", grade)
    data = gradescope_run.run(root)
    assert seen["score"] == 0 and "did not finish" in seen["output"]
    assert data["score"] == 0 and data["tests"] == []
    assert "RuntimeError: the worker could not start" in data["output"]
    assert json.loads((root / "results" / "results.json").read_text("utf-8")) == data


def test_run_refuses_under_another_lock_scoring_zero(tmp_path: Path) -> None:
    root = _root(tmp_path)
    (root / "submission" / "01_environment_maps.ipynb").write_bytes(_notebook())
    lock = root / "source" / LOCK_NAME
    lock.write_text(lock.read_text().replace(f"vtk=={metadata.version('vtk')}", "vtk==8.0"))
    data = gradescope_run.run(root)
    assert data["score"] == 0 and data["tests"] == []
    assert f"vtk is {metadata.version('vtk')}, the lock says 8.0" in data["output"]
    assert "did not grade" in data["output"]


def test_a_broken_image_still_leaves_a_results_json(tmp_path: Path) -> None:
    import subprocess

    script = Path(gradescope_run.__file__).with_name("files") / "run_autograder"
    root = tmp_path / "autograder"
    (root / "venv" / "bin").mkdir(parents=True)  # no Python in it
    done = subprocess.run(["bash", str(script)], env={**os.environ, "AUTOGRADER_ROOT": str(root)},
                          capture_output=True, text=True, timeout=60)
    assert done.returncode != 0
    data = json.loads((root / "results" / "results.json").read_text("utf-8"))
    assert data["score"] == 0 and data["tests"] == []
    assert "could not start labkit" in data["output"]
