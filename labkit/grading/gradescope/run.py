"""``run_autograder``'s work: grade ``ROOT/submission/*.ipynb`` with ``labkit grade`` and
write ``ROOT/results/results.json`` in Gradescope's format.

``ROOT`` is ``/autograder`` on Gradescope (``AUTOGRADER_ROOT`` moves it); the bundle is
``ROOT/source/autograder``, where the zip unpacked, and ``ROOT/source/grading.json`` says
what an answer equal to labkit's reference gets (``labkit grade --copied``). Whatever
happens, a results.json is written: a submission with no notebook, or a grader that
could not run, scores 0 with the reason as its output.
"""

from __future__ import annotations

import json
import os
import shutil
import sys
import tempfile
from pathlib import Path
from typing import Any

__all__ = ["main", "run"]


def _write(results: Path, data: dict[str, Any]) -> None:
    results.mkdir(parents=True, exist_ok=True)
    text = json.dumps(data, indent=1, ensure_ascii=False)
    (results / "results.json").write_text(text + "\n", encoding="utf-8")


def _copied(root: Path) -> str:
    """``--copied`` as the zip's grading.json says (``"flag"`` when it says nothing)."""
    from labkit.grading.similarity import COPIED_POLICIES

    try:
        options = json.loads((root / "source" / "grading.json").read_text("utf-8"))
    except (OSError, ValueError):
        return "flag"
    copied = options.get("copied") if isinstance(options, dict) else None
    return copied if copied in COPIED_POLICIES else "flag"


def run(root: str | Path, *, timeout: float = 10.0, memory_mb: float = 512.0
        ) -> dict[str, Any]:
    """Grade the submission under `root`; write and return its results.json."""
    from labkit.grading.autograde import cli
    from labkit.grading.gradescope.report import merge_results

    root = Path(root)
    results = root / "results"
    notebooks = sorted(p for p in (root / "submission").rglob("*.ipynb")
                       if ".ipynb_checkpoints" not in p.parts)
    if not notebooks:
        data = merge_results([], output="No .ipynb file was submitted: upload your "
                             "notebook (File > Download in JupyterLab).")
        _write(results, data)
        return data
    scratch = Path(tempfile.mkdtemp(prefix="labkit-gradescope-"))
    try:
        argv = [str(root / "source" / "autograder"), *map(str, notebooks), "--out",
                str(scratch), "--jobs", "1", "--timeout", f"{timeout:g}", "--memory",
                f"{memory_mb:g}", "--copied", _copied(root), "--quiet",
                "--no-report"]  # one student: no class report
        status = cli.main(argv)  # labkit grade
        parts = [json.loads(p.read_text("utf-8")) for p in sorted(scratch.glob("*/results.json"))]
        output = "" if status == 0 and parts else (
            f"labkit grade could not grade this submission (exit status {status}); "
            "please tell your instructor.")
        data = merge_results(parts, output=output)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    _write(results, data)
    return data


def main(argv: list[str] | None = None) -> int:
    """``python -m labkit.grading.gradescope.run [ROOT]`` (default: /autograder)."""
    args = sys.argv[1:] if argv is None else argv
    data = run(args[0] if args else os.environ.get("AUTOGRADER_ROOT", "/autograder"))
    import labkit

    print(f"labkit ({Path(labkit.__file__).parent}): {data['score']:g} points; "
          f"{len(data['tests'])} test(s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
