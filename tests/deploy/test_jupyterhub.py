"""deploy/jupyterhub: the start hook that hands each student the course, and the files that
build and configure the image (the image itself is built and checked by .ci/clean-machine)."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

DEPLOY = Path(__file__).resolve().parents[2] / "deploy" / "jupyterhub"


def _hook(course: Path, home: Path) -> subprocess.CompletedProcess:
    env = {"PATH": os.environ["PATH"], "HOME": str(home), "LABKIT_COURSE": str(course)}
    return subprocess.run(["bash", str(DEPLOY / "labkit-course")], env=env,
                          capture_output=True, text=True, timeout=60, check=True)


def test_the_course_arrives_once_and_the_work_stays(tmp_path: Path) -> None:
    if os.getuid() == 0 and os.environ.get("NB_USER"):
        pytest.skip("the hook acts as NB_USER when root has one")
    course, home = tmp_path / "course", tmp_path / "home"
    course.mkdir()
    home.mkdir()
    (course / "00_getting_started.ipynb").write_text("fresh 00")
    (course / "01_environment_maps.ipynb").write_text("fresh 01")
    assert "2 notebook(s) added" in _hook(course, home).stdout
    mine = home / "labkit" / "00_getting_started.ipynb"
    assert mine.read_text() == "fresh 00"
    mine.write_text("the student's work")
    (home / "labkit" / "01_environment_maps.ipynb").unlink()
    os.symlink("/nonexistent", home / "labkit" / "01_environment_maps.ipynb")  # theirs too
    (course / "02_bump_maps.ipynb").write_text("fresh 02")  # a lecture added later
    assert "1 notebook(s) added" in _hook(course, home).stdout
    assert mine.read_text() == "the student's work"
    assert (home / "labkit" / "01_environment_maps.ipynb").is_symlink()
    assert (home / "labkit" / "02_bump_maps.ipynb").read_text() == "fresh 02"


def test_the_image_runs_one_install_script() -> None:
    containerfile = (DEPLOY / "Containerfile").read_text()
    assert "FROM ${BASE}" in containerfile and "quay.io/jupyter/" in containerfile
    assert "deploy/jupyterhub/install.sh" in containerfile
    install = (DEPLOY / "install.sh").read_text()
    assert "before-notebook.d/labkit-course" in install
    assert 'cp "$scratch"/*/student/*.ipynb' in install and 'rm -rf "$scratch"' in install
    clean = (DEPLOY.parents[1] / ".ci" / "clean-machine").read_text()
    assert "deploy/jupyterhub/install.sh" in clean and "check-image.sh" in clean


def test_the_hub_config_sets_limits_per_student() -> None:
    yaml = pytest.importorskip("yaml")
    config = yaml.safe_load((DEPLOY / "config.yaml").read_text())
    single = config["singleuser"]
    assert single["memory"]["guarantee"] == "1G" and single["memory"]["limit"] == "2G"
    assert 0 < single["cpu"]["guarantee"] <= single["cpu"]["limit"]
    assert single["defaultUrl"] == "/lab/tree/labkit"
