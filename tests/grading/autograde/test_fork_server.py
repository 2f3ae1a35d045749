"""The fork server: what it preloads, what a cell may import, how it names missing layers."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

import labkit
from labkit.grading.autograde.server_handle import Limits, ServerHandle
from labkit.lectures import TOPICS

LIMITS = Limits(timeout=20, memory_mb=512, disk_mb=32)
CORE = Path(labkit.envmap.core.__file__)


def test_a_cell_imports_what_the_server_did_not_preload() -> None:
    """The sandbox leaves the Python installation readable (the own-uid layer is skipped
    where it lies under a folder other users cannot enter, such as /root)."""
    from labkit.grading.autograde.server_handle import Limits, ServerHandle

    source = "def f(x):\n    import csv, textwrap, encodings.idna\n    return x\n"
    with ServerHandle() as worker:
        run = worker.run(source, "f", [((7,), {})], Limits(timeout=30))
    assert (run.status, run.answers) == ("ok", [("ok", 7)]), run


def test_a_machine_without_isolation_is_named_layer_by_layer() -> None:
    from labkit.grading.autograde.fork_server import _isolation

    assert _isolation(6, 1_500_000_001, b"bpf", None, None, False) == {
        "files": None, "metadata": None, "labkit": None}
    found = _isolation(0, None, "libseccomp is not available", "not root", "not root", False)
    assert "Landlock" in found["files"] and "root" in found["files"]
    assert "pyseccomp" in found["metadata"] and "chmod" in found["metadata"]
    assert "labkit's own files" in found["labkit"]
    # a shader server runs no student Python: labkit's files are not its concern
    assert _isolation(0, None, b"bpf", None, "not root", True)["labkit"] is None


@pytest.mark.skipif(not os.path.exists("/proc/self/ns/pid"), reason="needs Linux")
def test_the_python_server_holds_no_labkit_math(tmp_path: Path) -> None:
    cell = (f"def f(x):\n    found = []\n    try:\n        open({str(CORE)!r}).read()\n"
            "        found.append('read')\n    except OSError:\n        pass\n"
            "    import gc\n"
            "    found += sorted({getattr(o, '__module__', '') for o in gc.get_objects()\n"
            "                     if callable(o) and str(getattr(o, '__module__', ''))\n"
            "                     .startswith(('labkit.envmap', 'labkit.bumpmap', "
            "'labkit.grading.exercises'))})\n"
            "    try:\n        import labkit.envmap\n        found.append('imported')\n"
            "    except ImportError as exc:\n        found.append(str(exc)[:60])\n"
            "    return found\n")
    with ServerHandle(tmp_path) as worker:
        loaded = worker.info["labkit_modules"]
        assert not [m for m in loaded if m.split(".")[1:2] and m.split(".")[1] in (
            *TOPICS, "render")]
        assert not [m for m in loaded if m.startswith("labkit.grading.exercises")]
        assert worker.info["isolation"] == {"files": None, "metadata": None, "labkit": None}
        result = worker.run(cell, "f", [((1,), {})], LIMITS, exercise="basics.double")
    assert result.status == "ok", result
    (kind, found), = result.answers
    assert kind == "ok" and found == ["labkit.envmap is not available while basics.double"
                                      " is graded"[:60]], found
