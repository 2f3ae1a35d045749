"""labkit gallery, labkit doctor and the command line."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from labkit.cli import main
from labkit.render import gallery
from labkit.render.basics import LitScene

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


def test_gallery_writes_non_blank_pngs(tmp_path: Path) -> None:
    from PIL import Image

    assert main(["gallery", str(tmp_path), "--only", "00"]) == 0
    image = np.asarray(Image.open(tmp_path / "getting_started_scene.png"))
    assert image.shape == (512, 512, 3) and image.std() > 10


def test_every_figure_is_registered_once_and_named_by_lecture() -> None:
    found = gallery.figures()
    assert "getting_started_scene.png" in found
    for name, fig in found.items():
        assert name.endswith(".png") and fig.lecture.isdigit() and len(fig.lecture) == 2


def test_blank_figures_are_an_error() -> None:
    with pytest.raises(ValueError, match="is blank"):
        gallery._check_image("white.png", np.full((8, 8, 3), 255, np.uint8))
    with pytest.raises(ValueError, match=r"must be an \(H, W, 3\|4\) uint8 array"):
        gallery._check_image("float.png", np.zeros((8, 8, 3)))


def test_unknown_only_lists_figures(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match=r"getting_started_scene\.png"):
        gallery.render_gallery(tmp_path, only=["nope.png"], log=None)


def test_getting_started_scene_matches_its_reference(image_regression) -> None:
    with LitScene() as scene:
        image = scene.render()
    image_regression("getting_started_scene", image)
    # probes: the background is white, the sphere's lit side is blue
    assert tuple(image[5, 5]) == (255, 255, 255)
    assert image[:, 256:].reshape(-1, 3)[:, 2].max() > 200


def test_cli_help_and_misuse(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--help"]) == 0
    assert "doctor" in capsys.readouterr().out
    with pytest.raises(SystemExit) as info:
        main(["fly"])
    assert info.value.code == 2
