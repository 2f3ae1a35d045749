"""The grader's handle on a fork server: restarts, a missing layer, building blocks."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from labkit.grading.autograde.server_handle import Limits, ServerHandle

LIMITS = Limits(timeout=3.0, memory_mb=128)  # a memory bomb takes ~2 s on a loaded 2-core box
#: The limits of the building-block run (as the no-answer suite's).
BLOCK_LIMITS = Limits(timeout=20, memory_mb=512, disk_mb=32)


def test_worker_restarts_when_the_fork_server_dies() -> None:
    from labkit.grading.autograde.server_handle import ServerHandle

    with ServerHandle() as worker:
        first = worker.run("def f(x):\n    return 2 * x\n", "f", [((1.5,), {})], LIMITS)
        assert (first.status, first.answers) == ("ok", [("ok", 3.0)])
        worker._process.kill()  # e.g. the system's OOM killer
        worker._process.wait()
        again = worker.run("def f(x):\n    return 2 * x\n", "f", [((2.0,), {})], LIMITS)
        assert (again.status, again.answers) == ("ok", [("ok", 4.0)])
        assert worker.restarts == 1


def test_grading_goes_on_without_landlock() -> None:
    """On a kernel without Landlock the layer is reported missing and grading still works."""
    from labkit.grading.autograde.server_handle import ServerHandle

    with ServerHandle(landlock=False) as worker:
        run = worker.run("import os\ndef f(x):\n    open('mine.txt', 'w').write('x')\n"
                         "    return len(os.listdir('.')) + x\n", "f", [((1,), {})], LIMITS)
    assert run.status == "ok" and run.answers == [("ok", 3)]  # mine.txt and output.txt
    assert any(layer.startswith("no-landlock") for layer in run.sandbox)
    assert "seccomp-allowlist" in run.sandbox


@pytest.mark.skipif(not os.path.exists("/proc/self/ns/pid"), reason="needs Linux")
def test_a_building_block_is_computed_by_the_grader(tmp_path: Path) -> None:
    cell = ("from labkit.envmap import cube_face_uv\n\n\ndef f(R):\n"
            "    face, s, t = cube_face_uv(R)\n    try:\n        cube_face_uv([0, 0, 0])\n"
            "    except ValueError as exc:\n        return int(face), float(s), 'ValueError'\n")
    with ServerHandle(tmp_path) as worker:
        result = worker.run(cell, "f", [(([0.2, 0.5, 1.0],), {})], BLOCK_LIMITS,
                            exercise="envmap.sample_cube",
                            blocks=("labkit.envmap.cube_face_uv",))
    assert result.answers == [("ok", (4, 0.6, "ValueError"))], result
