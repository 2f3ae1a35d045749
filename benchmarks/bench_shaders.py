"""How fast ``labkit grade`` grades shader exercises, in the sandboxed exercise process.

For each shader exercise, a master made of its lecture's setup cell and the exercise's
cells (solution, check, hidden tests) is assigned, and 20 submissions are written from
the student copy: correct, wrong (a typical slip) or untouched stubs, with a fixed seed.
``labkit grade --jobs 2`` grades them (the command, fork servers readying VTK and Mesa
included); the figure is its time per submission, target at most 3 s. The baseline is
``labkit.check`` of the correct shader in this process, the notebook's own check (its
helper process started beforehand).

Run ``python benchmarks/bench_shaders.py [--quick]`` (quick: one exercise only).
"""

from __future__ import annotations

import json
import random
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from _common import Row, print_rows

__all__ = ["rows"]

REPO = Path(__file__).resolve().parents[1]
SUBMISSIONS = 20


def _master(exercise_id: str, folder: Path) -> Path:
    """The exercise's cells of its lecture's master (and the setup cell), as a notebook."""
    module, _, function = exercise_id.partition(".")
    grade_id = f"{module}-{function}"
    for path in sorted((REPO / "notebooks").glob("0*.ipynb")):
        nb = json.loads(path.read_text("utf-8"))
        ids = [c.get("metadata", {}).get("nbgrader", {}).get("grade_id", "") for c in nb["cells"]]
        if grade_id in ids:
            keep = [c for c, i in zip(nb["cells"], ids, strict=True)
                    if i.endswith("-setup") or i.startswith(grade_id)]
            nb["cells"] = keep
            out = folder / path.name
            out.write_text(json.dumps(nb), "utf-8")
            return out
    raise LookupError(f"no master notebook has the cells of {exercise_id}")


def _class(exercise_id: str, folder: Path) -> tuple[Path, Path]:
    from labkit.grading.assign import assign
    from labkit.grading.registry import get_exercise

    exercise = get_exercise(exercise_id)
    master = _master(exercise_id, folder)
    assign(master, folder / "bundle")
    student = json.loads((folder / "bundle" / "student" / master.name).read_text("utf-8"))
    grade_id = exercise_id.replace(".", "-")
    solution = f'{exercise.function} = """\n{exercise.glsl.solution}"""\n'
    wrong = solution.replace("+", "-", 1)
    rng = random.Random(2026)
    subs = folder / "subs"
    subs.mkdir()
    for n in range(SUBMISSIONS):
        kind = rng.choice(("correct", "correct", "wrong", "stub"))
        nb = json.loads(json.dumps(student))
        for cell in nb["cells"]:
            if cell.get("metadata", {}).get("nbgrader", {}).get("grade_id") == grade_id \
                    and kind != "stub":
                cell["source"] = solution if kind == "correct" else wrong
        (subs / f"s{n:02d}.ipynb").write_text(json.dumps(nb), "utf-8")
    return folder / "bundle" / "autograder", subs


def _grade_seconds(autograder: Path, subs: Path, out: Path) -> float:
    command = [sys.executable, "-m", "labkit", "grade", str(autograder), str(subs), "--out",
               str(out), "--jobs", "2", "--force"]
    start = time.perf_counter()
    subprocess.run(command, capture_output=True, text=True, timeout=600, check=True)
    return time.perf_counter() - start


def _check_seconds(exercise_id: str) -> float:
    import labkit
    from labkit.grading._render_helper import shared_renderer
    from labkit.grading.registry import get_exercise

    solution = get_exercise(exercise_id).glsl.solution
    shared_renderer().start()
    labkit.check(exercise_id, solution)  # the helper's first frames
    times = []
    for n in range(3):
        source = solution + f"\n// submission {n}\n"  # a new source compiles anew
        start = time.perf_counter()
        labkit.check(exercise_id, source)
        times.append(time.perf_counter() - start)
    shared_renderer().close()
    return statistics.median(times)


def rows(quick: bool = False) -> list[Row]:
    from labkit.grading.registry import all_exercises

    shaders = sorted(i for i, e in all_exercises().items() if e.glsl is not None)
    found = []
    for exercise_id in shaders[:1] if quick else shaders:
        with tempfile.TemporaryDirectory(prefix="bench-shaders-") as tmp:
            autograder, subs = _class(exercise_id, Path(tmp))
            seconds = _grade_seconds(autograder, subs, Path(tmp) / "results") / SUBMISSIONS
        found.append(Row(f"shaders: {exercise_id}, grade s/submission (20, -j2)", seconds,
                         target=3.0, baseline=_check_seconds(exercise_id),
                         baseline_name="labkit.check"))
    return found


if __name__ == "__main__":
    print_rows(rows("--quick" in sys.argv), title="labkit grade: shader exercises")
