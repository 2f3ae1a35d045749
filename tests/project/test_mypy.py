"""The type checker CI runs over labkit/ (``[tool.mypy]`` in pyproject.toml) can fail."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
FIXTURE = Path(__file__).with_name("data") / "mypy_wrong_call.py"


@pytest.mark.slow
def test_mypy_reports_the_wrong_call_and_only_it() -> None:
    # --follow-imports=silent: labkit is read for its types, its own findings are the
    # job of the run over labkit/ in .ci/test (whose cache this run reuses).
    run = subprocess.run([sys.executable, "-m", "mypy", "--config-file", "pyproject.toml",
                          "--follow-imports=silent", str(FIXTURE.relative_to(REPO))],
                         cwd=REPO, capture_output=True, text=True, timeout=300)
    wrong = next(number for number, line in enumerate(FIXTURE.read_text().splitlines(), 1)
                 if '"sunset"' in line)
    findings = [line for line in run.stdout.splitlines() if ": error:" in line]
    assert run.returncode == 1, run.stdout + run.stderr
    assert len(findings) == 1, run.stdout
    assert findings[0].startswith(f"tests/project/data/mypy_wrong_call.py:{wrong}:"), findings
    assert "[arg-type]" in findings[0] and '"lighting"' in findings[0], findings
