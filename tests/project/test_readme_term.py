"""The README's "The term, step by step" runs as written, command by command.

The roster is the README's own CSV block; the submissions are made from the student copy
the README's ``labkit assign`` wrote: alice solves lab 1, bob hands in the stub a day
after the deadline (his two-day extension covers it), erin hands in half on time and,
regraded, all of it half a day late (10 %).
"""

from __future__ import annotations

import csv
import json
import os
import re
import shlex
import subprocess
import sys
from datetime import datetime, timezone
from pathlib import Path

import pytest
from samples import submission

from labkit.grading.notebook import cell_role, cell_source, grade_id, split_grade_id

ROOT = Path(__file__).resolve().parents[2]
LAB = "01_environment_maps"


def _section() -> tuple[str, list[str]]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    start = text.index("### The term, step by step")
    section = text[start:text.index("\n#", start + 10)]
    roster = re.search(r"```csv\n(.*?)```", section, re.DOTALL).group(1)
    script = re.search(r"```bash\n(.*?)```", section, re.DOTALL).group(1)
    commands = [line for line in script.splitlines() if line.strip()
                and not line.lstrip().startswith("#")]
    return roster, commands


def _submit(folder: Path, who: str, notebook: dict, when: str) -> None:
    path = folder / who / f"{LAB}.ipynb"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(notebook), encoding="utf-8")
    stamp = datetime.fromisoformat(when).replace(tzinfo=timezone.utc).timestamp()
    os.utime(path, (stamp, stamp))


def _csv(path: Path) -> list[list[str]]:
    with open(path, newline="", encoding="utf-8-sig") as f:
        return list(csv.reader(f))


@pytest.mark.slow
def test_the_readmes_term_runs_command_by_command(tmp_path: Path) -> None:
    roster, commands = _section()
    assert [shlex.split(c)[:2] for c in commands] == [
        ["labkit", "assign"], ["labkit", "grade"], ["labkit", "grade"],
        ["labkit", "gradebook"], ["labkit", "gradebook"], ["labkit", "feedback"]]
    (tmp_path / "roster.csv").write_text(roster, encoding="utf-8")
    (tmp_path / "notebooks").symlink_to(ROOT / "notebooks")
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}"
           f"{os.environ.get('PATH', '')}"}
    master = json.loads((ROOT / "notebooks" / f"{LAB}.ipynb").read_text("utf-8"))
    solutions = {split_grade_id(grade_id(c))[0]: cell_source(c) for c in master["cells"]
                 if cell_role(c) == "solution"}
    half = dict(list(solutions.items())[: len(solutions) // 2])
    subs = tmp_path / "submissions" / LAB
    for number, command in enumerate(commands):
        if number == 1:  # collected after the handout
            student = json.loads((tmp_path / "dist" / LAB / "student" / f"{LAB}.ipynb"
                                  ).read_text("utf-8"))
            _submit(subs, "alice", submission(student, solutions), "2025-03-07T12:00:00")
            _submit(subs, "bob", student, "2025-03-08T12:00:00")
            _submit(subs, "erin", submission(student, half), "2025-03-07T12:00:00")
        if number == 2:  # erin's new upload, half a day late
            _submit(subs, "erin", submission(student, solutions), "2025-03-08T11:00:00")
        done = subprocess.run(["bash", "-c", command], cwd=tmp_path, env=env,
                              capture_output=True, text=True, timeout=600)
        assert done.returncode == 0, (command, done.stdout[-3000:], done.stderr[-3000:])
    assert not list((tmp_path / "dist").glob("student")) and (
        tmp_path / "dist" / LAB / "autograder" / "manifest.json").is_file()
    results = tmp_path / "results" / LAB
    assert sorted(p.parent.name for p in results.glob("*/grade.json")) == ["alice", "bob",
                                                                            "erin"]
    canvas = _csv(tmp_path / "gradebook-canvas.csv")
    assert canvas[1][5] == "13"  # Points Possible
    points = {row[2]: row[5] for row in canvas[2:]}
    assert points == {"alice": "13", "bob": "0", "erin": "11.7"}
    moodle = _csv(tmp_path / "gradebook-moodle.csv")
    assert [row[2] for row in moodle[1:]] == ["alice", "bob", "erin"]
    feedback = tmp_path / "feedback" / LAB
    assert sorted(p.name for p in feedback.glob("*.html")) == ["alice.html", "bob.html",
                                                               "erin.html"]
    assert "penalty" in (feedback / "erin.html").read_text("utf-8")
