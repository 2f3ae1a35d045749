"""The Gradescope part of .ci/clean-machine: submissions to grade, and the scores they must get.

``write STUDENT OUT``
    From the student copy STUDENT: ``OUT/plain/{full,stub,partial}.ipynb`` for
    ``labkit grade`` here, and ``OUT/submissions/<case>/``, one folder per Gradescope
    submission as ``/autograder/submission`` holds it: the three as uploaded (the stub
    renamed, as students do), the full one uploaded three times, and one whose notebook
    sits beside a link to /dev/zero, a link to a folder and a pipe, all named ``.ipynb``.
``compare LABKIT_RESULTS GOT``
    Each ``GOT/<case>.json`` (what run_autograder wrote in the clean root) against
    ``labkit grade``'s ``LABKIT_RESULTS/<name>/grade.json``; ``GOT/lock-differs.json``
    must be a refusal scoring 0. Exit status 1 on any difference.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

#: The grading tests' sample submissions (tests/grading/autograde/samples.py).
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "grading" / "autograde"))
from samples import SCORING_TABLE, submission

#: Gradescope submission -> (the labkit grade result its score must equal, words its
#: output must hold)
CASES = {
    "full": ("full", []),
    "stub": ("stub", []),
    "partial": ("partial", []),
    "three_copies": ("full", ["another copy of fixture.ipynb"]),
    "beside_links": ("partial", ["it is a symbolic link", "it is not a regular file"]),
}


def write(student: Path, out: Path) -> None:
    nb = json.loads(student.read_text("utf-8"))
    texts = {}
    for name in ("full", "stub", "partial"):
        cell = SCORING_TABLE[name][0]
        texts[name] = json.dumps(nb if cell is None else
                                 submission(nb, {"basics.lambert": cell}))
        (out / "plain").mkdir(parents=True, exist_ok=True)
        (out / "plain" / f"{name}.ipynb").write_text(texts[name], encoding="utf-8")
    subs = out / "submissions"
    for name, file in (("full", "fixture.ipynb"), ("stub", "homework.ipynb"),
                       ("partial", "fixture.ipynb")):
        (subs / name).mkdir(parents=True)
        (subs / name / file).write_text(texts[name], encoding="utf-8")
    copies = subs / "three_copies"
    (copies / "old").mkdir(parents=True)
    for file in ("fixture.ipynb", "fixture (1).ipynb", "old/fixture.ipynb"):
        (copies / file).write_text(texts["full"], encoding="utf-8")
    links = subs / "beside_links"
    links.mkdir()
    (links / "mine.ipynb").write_text(texts["partial"], encoding="utf-8")
    os.symlink("/dev/zero", links / "fixture.ipynb")
    os.symlink("/", links / "folder.ipynb")
    os.mkfifo(links / "pipe.ipynb")


def compare(labkit_results: Path, got: Path) -> int:
    failures = []
    for case, (name, words) in CASES.items():
        expected = json.loads((labkit_results / name / "grade.json").read_text("utf-8"))
        data = json.loads((got / f"{case}.json").read_text("utf-8"))
        same = abs(data["score"] - expected["score"]) < 1e-6
        missing = [w for w in words if w not in data["output"]]
        print(f"  {case:14} run_autograder {data['score']:g}, labkit grade "
              f"{expected['score']:g} {'ok' if same and not missing else 'DIFFERENT'}")
        if not same or missing:
            failures.append(f"{case}: score {data['score']} (labkit grade: "
                            f"{expected['score']}), output lacks {missing}: {data['output']!r}")
    refused = json.loads((got / "lock-differs.json").read_text("utf-8"))
    ok = (refused["score"] == 0 and refused["tests"] == []
          and "numpy is" in refused["output"] and "the lock says 1.0.0" in refused["output"])
    print(f"  lock-differs   run_autograder {refused['score']:g} "
          f"{'refused' if ok else 'NOT REFUSED'}: {refused['output'][:100]}")
    if not ok:
        failures.append(f"a numpy other than the lock's was not refused: {refused}")
    print(*failures, sep="\n", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    command, first, second = sys.argv[1:4]
    if command == "write":
        write(Path(first), Path(second))
    else:
        sys.exit(compare(Path(first), Path(second)))
