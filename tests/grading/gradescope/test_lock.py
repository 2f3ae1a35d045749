"""The lock a Gradescope autograder grades under: what it pins, and a grader unlike it."""

from __future__ import annotations

from importlib import metadata
from pathlib import Path

import pytest

from labkit.grading.gradescope.lock import (
    LOCK_NAME,
    RENDERS_OR_GRADES,
    lock_mismatches,
    lock_text,
    parse_lock,
)


def test_the_lock_pins_what_is_installed() -> None:
    pins = parse_lock(lock_text())
    assert "labkit" not in pins
    for name in ("numpy", "vtk", "pyvista", "nbformat"):
        assert pins[name] == metadata.version(name), name
    assert set(RENDERS_OR_GRADES) <= set(pins)


def test_a_grader_unlike_the_lock_refuses(tmp_path: Path) -> None:
    lock = tmp_path / LOCK_NAME
    lock.write_text(lock_text())
    assert lock_mismatches(lock) == []
    text = lock_text().replace(f"numpy=={metadata.version('numpy')}", "numpy==1.0.0")
    lock.write_text(text + "pyseccomp==0.0.1\nsomething-else==9\n")
    problems = lock_mismatches(lock)
    assert problems == [f"numpy is {metadata.version('numpy')}, the lock says 1.0.0",
                        f"pyseccomp is {metadata.version('pyseccomp')}, the lock says 0.0.1"]
    lock.unlink()
    assert "cannot be read" in lock_mismatches(lock)[0]
    lock.write_text("numpy>=2\n")
    assert "expected 'name==version'" in lock_mismatches(lock)[0]


def test_a_dependency_missing_here_is_named(monkeypatch: pytest.MonkeyPatch) -> None:
    from labkit.grading.gradescope import lock

    real = metadata.distribution

    def distribution(name: str):  # as if pyvista had been uninstalled
        if lock._normal(name) == "pyvista":
            raise metadata.PackageNotFoundError(name)
        return real(name)

    monkeypatch.setattr(lock.metadata, "distribution", distribution)
    with pytest.raises(RuntimeError, match="labkit needs 'pyvista', which is not installed"):
        lock_text()
