"""How fast ``labkit grade`` grades a class, against running each notebook in a kernel.

100 submissions of lecture 1 (``notebooks/01_environment_maps.ipynb``; lecture 0 until it
exists) are generated from its student copy, each exercise solved correctly, wrongly
(the right function with its answer scaled) or brokenly (raises, a syntax error, a
helper from another cell), with a fixed seed. ``labkit grade --jobs 2`` grades them all
(the command, start-up included, median of 3 runs with ``--force``). The baseline is
nbgrader's way: the submission with its hidden-tests cells put back, executed top to
bottom in a fresh Jupyter kernel with nbclient; a subset is timed and scaled to 100.
Targets: at least 10 submissions a second with two workers, the fork server under 60 MB
resident, whatever sandbox layers the machine allows (printed with the table). Each job
runs two fork servers when the bundle has a shader exercise, a Python one (numpy only:
it holds no labkit math) and a shader one (VTK and Mesa, no student Python); their
start-up times and the Python one's memory are rows of their own.

Run ``python benchmarks/bench_grading.py [--quick]`` (quick: 50 submissions, one run,
one baseline notebook). Two rows show what judging and scoring (labkit/grading/scoring.py,
the rule labkit.check shares) and comparing the answers as text
(labkit/grading/similarity.py) cost of the grader's time per submission.
"""

from __future__ import annotations

import json
import random
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
#: The grading tests' sample submissions and results (tests/grading/autograde/samples.py).
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "grading" / "autograde"))
from _common import Row, print_rows

__all__ = ["make_class", "rows"]

REPO = Path(__file__).resolve().parents[1]
SUBMISSIONS = 100
_PEAK = re.compile(r"fork server (\d+) MB resident, largest exercise process (\d+) MB")


def _lecture() -> Path:
    for name in ("01_environment_maps.ipynb", "00_getting_started.ipynb"):
        if (REPO / "notebooks" / name).exists():
            return REPO / "notebooks" / name
    raise FileNotFoundError("no lecture notebook to grade")


def _variants(master_source: str, function: str, kind: str) -> str:
    if kind == "correct":
        return master_source
    if kind == "wrong":
        from samples import scaled_answer

        return scaled_answer(master_source, function)
    return random.choice([
        f"def {function}(*args, **kwargs):\n    raise ValueError('not finished')\n",
        f"def {function}(*args, **kwargs)\n    return 0\n",
        f"def {function}(*args, **kwargs):\n    return helper_from_another_cell(*args)\n",
    ])


def make_class(folder: Path, count: int = SUBMISSIONS, *, seed: int = 2026) -> tuple[Path, Path]:
    """Assign the lecture and write `count` submissions; return (autograder, submissions)."""
    from samples import submission

    from labkit.grading.assign import assign
    from labkit.grading.notebook import cell_role, cell_source, grade_id, split_grade_id

    lecture = _lecture()
    assign(lecture, folder / "bundle")
    master = json.loads(lecture.read_text(encoding="utf-8"))
    student = json.loads((folder / "bundle" / "student" / lecture.name).read_text("utf-8"))
    manifest = json.loads((folder / "bundle" / "autograder" / "manifest.json").read_text())
    functions = {e["id"]: e["function"] for e in manifest["notebooks"][0]["exercises"]}
    solutions = {split_grade_id(grade_id(c))[0]: cell_source(c) for c in master["cells"]
                 if cell_role(c) == "solution"}
    random.seed(seed)
    subs = folder / "submissions"
    subs.mkdir()
    for number in range(count):
        sources = {}
        for exercise_id, function in functions.items():
            kind = random.choices(["correct", "wrong", "broken"], [0.6, 0.25, 0.15])[0]
            sources[exercise_id] = _variants(solutions[exercise_id], function, kind)
        notebook = submission(student, sources)
        (subs / f"student{number:03d}.ipynb").write_text(json.dumps(notebook, indent=1),
                                                        encoding="utf-8")
    return folder / "bundle" / "autograder", subs


def _with_hidden_tests(submission_path: Path, lecture: Path) -> dict:
    """The master with the submission's solution cells: the submission plus hidden tests,
    which is what nbgrader executes when it autogrades."""
    from labkit.grading.notebook import cell_role, cell_source, grade_id

    master = json.loads(lecture.read_text(encoding="utf-8"))
    handed_in = json.loads(submission_path.read_text(encoding="utf-8"))
    theirs = {grade_id(c): c["source"] for c in handed_in["cells"] if cell_role(c) == "solution"}
    for cell in master["cells"]:
        if cell_role(cell) == "solution" and grade_id(cell) in theirs:
            cell["source"] = theirs[grade_id(cell)]
        cell["source"] = cell_source(cell)
    return master


def _baseline_seconds(subs: Path, count: int) -> list[float]:
    import nbformat
    from nbclient import NotebookClient

    lecture = _lecture()
    times = []
    for path in sorted(subs.glob("*.ipynb"))[:count]:
        nb = nbformat.from_dict(_with_hidden_tests(path, lecture))
        start = time.perf_counter()
        NotebookClient(nb, timeout=600, kernel_name="python3", allow_errors=True,
                       resources={"metadata": {"path": str(REPO / "notebooks")}}).execute()
        times.append(time.perf_counter() - start)
    return times


def _grade_seconds(autograder: Path, subs: Path, out: Path, jobs: int) -> tuple[float, str]:
    command = [sys.executable, "-m", "labkit", "grade", str(autograder), str(subs), "--out",
               str(out), "--jobs", str(jobs), "--force"]
    start = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True, timeout=900, check=True)
    return time.perf_counter() - start, done.stdout


def _scoring_seconds(autograder: Path) -> float:
    """Seconds the grader's own process spends judging and scoring one submission of the
    lecture (every exercise right, public and hidden cases): the one scoring rule that
    labkit.check shares, on top of what the sandbox costs."""
    from _common import median_time

    from labkit.grading.autograde.grader import Bundle
    from labkit.grading.scoring import case_outcome, score

    graded = list(Bundle(autograder).exercises.values())

    def judge_all() -> None:
        for exercise in graded:
            outcomes = [case_outcome(exercise.exercise, case, index, "ok", answer, answer)
                        for index, (case, answer) in enumerate(zip(exercise.cases,
                                                                   exercise.expected,
                                                                   strict=True))]
            score(exercise.cases, outcomes, exercise.exercise.points)

    return median_time(judge_all, repeat=21, warmup=2)


def _similarity_seconds(autograder: Path) -> float:
    """Seconds the grader's own process spends reducing one submission's answers (the
    lecture's own solutions) to their canonical form and comparing them with labkit's
    references (labkit/grading/similarity.py; the references' forms are computed once)."""
    from _common import median_time

    from labkit.grading.autograde.grader import Bundle
    from labkit.grading.notebook import cell_role, cell_source, grade_id, split_grade_id
    from labkit.grading.similarity import answer_of

    graded = Bundle(autograder).exercises
    master = json.loads(_lecture().read_text(encoding="utf-8"))
    cells = [(graded[exercise_id].exercise, source) for exercise_id, source in (
        (split_grade_id(grade_id(c))[0], cell_source(c)) for c in master["cells"]
        if cell_role(c) == "solution") if exercise_id in graded]

    def compare_all() -> None:
        for exercise, source in cells:
            answer_of(exercise, source)

    return median_time(compare_all, repeat=21, warmup=2)


def _server_startup() -> list[tuple[str, float, float]]:
    """(kind, seconds to start, resident MB when ready) of each kind of fork server: the
    Python one (numpy, no labkit math) and the shader one (VTK and Mesa readied)."""
    from labkit.grading.autograde.server_handle import ServerHandle

    found = []
    for kind, shaders in (("Python", False), ("shader", True)):
        with tempfile.TemporaryDirectory(prefix="bench-server-") as scratch:
            worker = ServerHandle(scratch, shaders=shaders)
            start = time.perf_counter()
            worker.start()
            found.append((kind, time.perf_counter() - start,
                          worker.info.get("rss_kb", 0) / 1024))
            worker.close()
    return found


def rows(quick: bool = False) -> list[Row]:
    count = 50 if quick else SUBMISSIONS  # with fewer, start-up would dominate the rate
    baseline_count = 1 if quick else 3
    with tempfile.TemporaryDirectory(prefix="bench-grading-") as tmp:
        autograder, subs = make_class(Path(tmp), count)
        runs = [_grade_seconds(autograder, subs, Path(tmp) / "results", 2)
                for _ in range(1 if quick else 3)]
        ours = statistics.median(r[0] for r in runs)
        report = runs[-1][1]
        per_notebook = statistics.median(_baseline_seconds(subs, baseline_count))
        scoring = _scoring_seconds(autograder)
        similarity = _similarity_seconds(autograder)
    baseline = per_notebook * count
    sandbox = re.search(r"^sandbox: (.*)$", report, flags=re.MULTILINE)
    print(f"sandbox: {sandbox.group(1) if sandbox else '(not reported)'}")
    peak = _PEAK.search(report)
    server_mb, child_mb = (float(peak.group(1)), float(peak.group(2))) if peak else (0.0, 0.0)
    name = _lecture().stem[:2]
    started = _server_startup()
    servers = [Row(f"grading: {kind} fork server start-up", seconds)
               for kind, seconds, _ in started] + \
              [Row(f"grading: {kind} fork server resident when ready", rss, unit=" MB")
               for kind, _, rss in started]
    return [
        *servers,
        Row(f"grading: {count} lecture-{name} submissions, labkit grade -j2", ours,
            target=baseline / 20, baseline=baseline,
            baseline_name=f"nbclient ({baseline_count} timed, scaled)"),
        Row("grading: submissions per second (2 workers)", count / ours, unit="/s",
            target=10.0, at_most=False),
        Row("grading: speed-up over a kernel per notebook", baseline / ours, unit="×",
            target=20.0, at_most=False),
        Row("grading: judge + score one submission (grader process)", scoring,
            target=0.05 * ours / count, baseline=ours / count,
            baseline_name="labkit grade, per submission"),
        Row("grading: compare one submission's answers with the references", similarity,
            target=0.05 * ours / count, baseline=ours / count,
            baseline_name="labkit grade, per submission"),
        Row("grading: nbclient, one notebook in a fresh kernel", per_notebook),
        Row("grading: peak memory, fork server (resident)", server_mb, unit=" MB", target=60.0),
        Row("grading: peak memory, largest exercise process", child_mb, unit=" MB"),
    ]


if __name__ == "__main__":
    print_rows(rows("--quick" in sys.argv), title="labkit grade")
