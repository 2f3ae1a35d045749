"""environment.yml (conda, not installable here) must name what pyproject.toml names."""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
# conda-forge's names where they differ from PyPI's
CONDA_NAME = {"vtk": "vtk-base", "matplotlib": "matplotlib-base"}


def _pyproject() -> dict:
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover - Python 3.10
        tomllib = pytest.importorskip("tomli")
    return tomllib.loads((ROOT / "pyproject.toml").read_text())


def _split(requirement: str) -> tuple[str, str]:
    match = re.fullmatch(r"\s*([A-Za-z0-9_.\-]+)\s*(.*?)\s*", requirement)
    assert match, requirement
    return match[1].lower(), match[2].replace(" ", "")


def _conda_specs() -> dict[str, str]:
    specs = {}
    text = (ROOT / "environment.yml").read_text()
    for line in text.partition("dependencies:")[2].splitlines():
        # conda packages (two spaces in), and pip-only ones under "- pip:" (six)
        match = re.fullmatch(r"(?:\s{2}|\s{6})- ([A-Za-z0-9_.][A-Za-z0-9_.\-]*)"
                             r"(?:\s+(\S+))?(?:\s+(\S+))?\s*", line)
        if match:
            specs[match[1].lower()] = match[2] or ""
    return specs


def _pip_requirements() -> list[str]:
    project = _pyproject()["project"]
    return [*project["dependencies"], *project["optional-dependencies"]["dev"]]


@pytest.mark.parametrize("requirement", _pip_requirements())
def test_conda_environment_names_each_requirement_with_its_bound(requirement: str) -> None:
    name, bound = _split(requirement)
    specs = _conda_specs()
    conda = CONDA_NAME.get(name, name)
    assert conda in specs, f"environment.yml lacks {conda} (pyproject.toml: {requirement})"
    assert specs[conda] == bound, (f"{conda}: environment.yml says {specs[conda]!r}, "
                                   f"pyproject.toml says {bound!r}")


def test_conda_environment_has_nothing_pyproject_lacks() -> None:
    known = {CONDA_NAME.get(_split(r)[0], _split(r)[0]) for r in _pip_requirements()}
    extra = set(_conda_specs()) - known - {"python", "pip"}
    assert not extra, f"environment.yml names packages pyproject.toml does not: {extra}"


def test_conda_vtk_is_the_osmesa_build() -> None:
    text = (ROOT / "environment.yml").read_text()
    assert re.search(r"- vtk-base \S+ \*osmesa\*", text)


def test_python_bounds_agree() -> None:
    assert _pyproject()["project"]["requires-python"] == _conda_specs()["python"]


def test_top_level_is_the_course_layout() -> None:
    import subprocess

    tracked = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True,
                             check=True).stdout.split()
    top = {path.split("/")[0] for path in tracked}
    assert top == {".ci", ".dockerignore", ".gitignore", "CONTRIBUTING.md", "README.md",
                   "benchmarks", "data",
                   "deploy", "docs", "environment.yml", "labkit", "notebooks",
                   "pyproject.toml", "tests"}
