"""labkit doctor: it reports the renderer and renders, or fails with the fix."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.render


def _labkit(*args: str, **env: str) -> subprocess.CompletedProcess[str]:
    full_env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "LABKIT_GL")}
    full_env.update(env)
    return subprocess.run([sys.executable, "-m", "labkit", *args], capture_output=True,
                          text=True, env=full_env, timeout=300)


def test_doctor_reports_osmesa_and_renders(tmp_path: Path) -> None:
    done = _labkit("doctor", "--image", str(tmp_path / "probe.png"))
    assert done.returncode == 0, done.stdout + done.stderr
    assert "window class       vtkOSOpenGLRenderWindow" in done.stdout
    assert "osmesa             found" in done.stdout
    assert "GL renderer" in done.stdout and "rendering works" in done.stdout
    assert (tmp_path / "probe.png").stat().st_size > 0


def test_doctor_fails_with_the_fix_when_nothing_can_render() -> None:
    done = _labkit("doctor", LABKIT_GL="x")
    assert done.returncode == 1
    assert "Cannot render" in done.stdout and "LABKIT_GL=osmesa" in done.stdout
    assert "Traceback" not in done.stdout + done.stderr
