"""Reading a submission: a huge notebook is refused early, in bounded memory."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

pytestmark = pytest.mark.skipif(not os.path.exists("/proc/sysvipc/shm"),
                                reason="needs Linux")


def test_a_huge_notebook_costs_bounded_memory(tmp_path: Path) -> None:
    import tracemalloc

    from labkit.grading.autograde.submission import load_submission

    path = tmp_path / "huge.ipynb"
    with open(path, "w") as f:
        f.write('{"nbformat": 4, "metadata": {}, "cells": [], "junk": [')
        f.write("[]," * 5_000_000 + "[]]}")  # 15 MB: 5 M lists, 400 MB once parsed
    tracemalloc.start()
    try:
        loaded = load_submission(path, [])
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert loaded.invalid and "JSON values" in loaded.invalid
    assert peak < 8 * 2**20
