"""docs/instructors.md: every command it shows runs, in its order, on a course of its own.

The guide's ``console`` blocks are its commands (lines starting with ``$ ``) and its
``python`` blocks whose first line is ``# <path>`` are files of the course; both are taken
in the order they appear and run in one shell, in a fresh folder, with this labkit's
commands first on the PATH. What they make is then checked: the points of each route.
"""

from __future__ import annotations

import csv
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

GUIDE = Path(__file__).resolve().parents[2] / "docs" / "instructors.md"
_BLOCK = re.compile(r"^```(?P<kind>\w+)\n(?P<body>.*?)^```$", re.M | re.S)

pytestmark = [pytest.mark.slow, pytest.mark.notebook, pytest.mark.render]


def _steps() -> list[tuple[str, str]]:
    """("run", command) and ("file", path + text) in the guide's order."""
    steps = []
    for block in _BLOCK.finditer(GUIDE.read_text(encoding="utf-8")):
        body = block["body"]
        if block["kind"] == "console":
            steps += [("run", line[2:]) for line in body.splitlines() if line.startswith("$ ")]
        elif block["kind"] == "python" and re.match(r"# [\w./-]+\.py\n", body):
            steps.append(("file", body))
    return steps


def test_the_guide_has_commands_for_every_route() -> None:
    commands = [text for kind, text in _steps() if kind == "run"]
    for route in ("labkit new-exercise", "labkit assign", "nbconvert --to notebook --execute",
                  "labkit grade dist", "--gradescope", "labkit grade --nbgrader"):
        assert any(route in c for c in commands), route
    assert "tests/docs/test_instructors.py" in GUIDE.read_text(encoding="utf-8")


def test_every_command_of_the_guide_runs(tmp_path: Path) -> None:
    import nbgrader  # noqa: F401  (the dev extra has it: its absence fails, not skips)
    script = ["set -euo pipefail"]
    for kind, text in _steps():
        if kind == "run":
            script.append(f"echo '+ {text}' >&2")
            script.append(text)
        else:
            path, _, rest = text.partition("\n")
            target = tmp_path / path[2:]
            script.append(f"mkdir -p {target.parent} && cat > {target} <<'LABKIT_EOF'\n"
                          f"{rest}LABKIT_EOF")
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}"
                                 f"{os.environ.get('PATH', '')}"}
    env.pop("LABKIT_COURSE", None)
    done = subprocess.run(["bash", "-c", "\n".join(script)], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=1200)
    assert done.returncode == 0, (done.stdout[-3000:], done.stderr[-5000:])
    manifest = json.loads((tmp_path / "dist" / "week1" / "autograder" / "manifest.json")
                          .read_text(encoding="utf-8"))
    points = {e["id"]: e["points"] for e in manifest["notebooks"][0]["exercises"]}
    assert points == {"mycourse.clamp": 2.0, "mycourse.tint_glsl": 1.0}
    assert (tmp_path / "dist" / "week1" / "gradescope" / "autograder.zip").is_file()
    with open(tmp_path / "results" / "grades.csv", newline="", encoding="utf-8") as f:
        rows = {r["exercise"]: r for r in csv.DictReader(f)}
    assert {k: (r["status"], float(r["max_points"])) for k, r in rows.items()} == {
        "mycourse.clamp": ("not attempted", 2.0), "mycourse.tint_glsl": ("not attempted", 1.0)}
    checked = json.loads((tmp_path / "checked" / "week1.ipynb").read_text(encoding="utf-8"))
    shader_hidden = next(c for c in checked["cells"] if c["metadata"].get("nbgrader", {})
                         .get("grade_id") == "mycourse-tint_glsl-hidden")
    assert "".join(shader_hidden["outputs"][0]["data"]["text/plain"]) == "1.0"
    assert (tmp_path / "nbcourse" / "gradebook.db").is_file()
