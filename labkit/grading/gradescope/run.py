"""``run_autograder``'s work: grade a Gradescope submission with ``labkit grade``.

It grades ``ROOT/submission`` and writes ``ROOT/results/results.json`` in Gradescope's
format.

``ROOT`` is ``/autograder`` on Gradescope (``AUTOGRADER_ROOT`` moves it); the bundle is
``ROOT/source/autograder``, where the zip unpacked, and ``ROOT/source/grading.json`` says
what an answer equal to labkit's reference gets (``labkit grade --copied``). What is
graded is what the assignment asked for: one notebook per notebook of the bundle, found
by its name (or, when the student renamed it, by what it holds), read from regular files
only and never past :data:`~labkit.grading.notebook.MAX_NOTEBOOK_BYTES`; another copy of
the same notebook, a link, a device or a pipe is left alone and named in results.json's
output.

A results.json is always written: one saying the grading did not finish is in place
before anything runs, so a grader stopped by Gradescope's time limit still leaves a
score of 0 with the reason, and every failure (no notebook, an image whose packages
differ from the zip's lock, a grader that could not run) scores 0 with its reason.
"""

from __future__ import annotations

import json
import os
import shutil
import stat
import sys
import tempfile
from pathlib import Path
from typing import Any

from labkit.grading._files import Refused, read_regular
from labkit.grading.notebook import MAX_NOTEBOOK_BYTES

__all__ = ["close_labkit_to_children", "main", "run", "select_notebooks"]

_UNFINISHED = ("The grader did not finish (it was stopped before it wrote the results); "
               "please tell your instructor.")
_ASK = "please tell your instructor."


def _write(results: Path, data: dict[str, Any]) -> None:
    results.mkdir(parents=True, exist_ok=True)
    text = json.dumps(data, indent=1, ensure_ascii=False)
    partial = results / ".results.json.partial"
    partial.write_text(text + "\n", encoding="utf-8")
    partial.replace(results / "results.json")


def _copied(root: Path) -> str:
    """Return ``--copied`` as the zip's grading.json says (``"flag"`` when it says nothing)."""
    from labkit.grading.similarity import COPIED_POLICIES

    try:
        options = json.loads((root / "source" / "grading.json").read_text("utf-8"))
    except (OSError, ValueError):
        return "flag"
    copied = options.get("copied") if isinstance(options, dict) else None
    return copied if copied in COPIED_POLICIES else "flag"


def _failed(output: str) -> dict[str, Any]:
    from labkit.grading.gradescope.results_json import merge_results

    return merge_results([], output=output)


def _size(count: int) -> str:
    """Return a byte count for people (decimal units).

    >>> _size(5_180), _size(104_857_600)
    ('5.2 kB', '105 MB')
    """
    return f"{count / 1e6:.0f} MB" if count >= 1e6 else f"{count / 1e3:.1f} kB"


def _read_capped(path: Path, cap: int) -> bytes | str:
    """Read the regular file `path`, or say why it is not read.

    By :func:`labkit.grading._files.read_regular`: no link followed, no device or pipe
    opened, never more than `cap` + 1 bytes read.
    """
    try:
        return read_regular(path, cap)
    except Refused as refused:
        if refused.reason == "not regular":
            return "it is not a regular file"
        if refused.reason == "too large":
            return f"it is {_size(refused.size)}; notebooks over {_size(cap)} are not graded"
        if refused.reason == "grew":
            return f"it grew past {_size(cap)} while it was read"
        return f"it cannot be opened ({refused.detail})"


def _candidates(folder: Path) -> tuple[list[Path], list[str]]:
    """List the ``.ipynb`` regular files under `folder`, shallowest first.

    Links are never followed; each ``.ipynb`` entry that is not a regular file gets a note.
    """
    found, notes = [], []
    for top, dirs, files in os.walk(folder):  # does not descend into linked folders
        here = Path(top)
        dirs[:] = sorted(d for d in dirs if d not in (".ipynb_checkpoints", "__MACOSX"))
        for name in sorted(files + [d for d in dirs if (here / d).is_symlink()]):
            if not name.endswith(".ipynb"):
                continue
            path = here / name
            relative = path.relative_to(folder).as_posix()
            mode = os.lstat(path).st_mode
            if stat.S_ISLNK(mode):
                notes.append(f"{relative} was not graded: it is a symbolic link, not a file")
            elif not stat.S_ISREG(mode):
                notes.append(f"{relative} was not graded: it is not a regular file")
            else:
                found.append(path)
    found.sort(key=lambda p: (len(p.relative_to(folder).parts), p.as_posix()))
    return found, notes


def _which(name: str, data: bytes, notebooks: list[dict[str, Any]], scratch: Path
           ) -> str | None:
    """Return the bundle notebook a submitted file is: by its name, else by what it holds."""
    stem = name[:-len(".ipynb")]
    names = [entry["name"] for entry in notebooks]
    if stem in names:
        return stem
    inside = sorted((n for n in names if n in stem), key=len, reverse=True)
    if inside:
        return inside[0]
    if len(names) == 1:
        return names[0]
    from labkit.grading.autograde.submission import load_submission

    probe = scratch / "probe.ipynb"
    probe.write_bytes(data)
    try:
        matched = load_submission(probe, notebooks).notebook
    except Exception:  # unreadable: labkit grade will say why if nothing else matches
        matched = None
    finally:
        probe.unlink()
    return matched["name"] if matched else None


def select_notebooks(submission: Path, notebooks: list[dict[str, Any]], scratch: Path, *,
                     cap: int = MAX_NOTEBOOK_BYTES) -> tuple[list[Path], list[str]]:
    """Copy the notebooks to grade from `submission` into `scratch`.

    Returns the copies (``scratch/<bundle notebook>.ipynb``, one per notebook of the bundle
    at most) and the notes on what was left out and why.

    A file named as the bundle's notebook wins; then the shallowest, then the first by
    path. Nothing is read from a link, a device or a pipe, nor past `cap` bytes.
    """
    candidates, notes = _candidates(submission)
    chosen: dict[str, tuple[Path, bool]] = {}
    copies: list[Path] = []
    for path in sorted(candidates, key=lambda p: p.stem not in
                       {entry["name"] for entry in notebooks}):  # stable: keeps depth order
        relative = path.relative_to(submission).as_posix()
        data = _read_capped(path, cap)
        if isinstance(data, str):
            notes.append(f"{relative} was not graded: {data}")
            continue
        target = _which(path.name, data, notebooks, scratch)
        if target is None:
            notes.append(f"{relative} was not graded: it is none of this assignment's "
                         f"notebooks ({', '.join(e['name'] + '.ipynb' for e in notebooks)})")
            continue
        if target in chosen:
            notes.append(f"{relative} was not graded: it is another copy of {target}.ipynb, "
                         f"and {chosen[target][0].relative_to(submission).as_posix()} "
                         "was graded")
            continue
        chosen[target] = (path, True)
        copy = scratch / f"{target}.ipynb"
        copy.write_bytes(data)
        copies.append(copy)
    return copies, notes


def _grade(root: Path, scratch: Path, *, timeout: float, memory_mb: float) -> dict[str, Any]:
    from labkit.grading.autograde import cli
    from labkit.grading.gradescope.lock import LOCK_NAME, lock_mismatches
    from labkit.grading.gradescope.results_json import merge_results

    problems = lock_mismatches(root / "source" / LOCK_NAME)
    if problems:
        return _failed("This autograder's image does not hold the packages the assignment "
                       "was built with, so it did not grade (its scores could differ from "
                       "the course's): " + "; ".join(problems) + ". Rebuild the autograder "
                       "from the same zip, or rebuild the zip; " + _ASK)
    bundle = root / "source" / "autograder"
    manifest = json.loads((bundle / "manifest.json").read_text("utf-8"))
    chosen = scratch / "submission"
    chosen.mkdir()
    notebooks, notes = select_notebooks(root / "submission", manifest["notebooks"], chosen)
    if not notebooks:
        return _failed("\n".join(["No notebook of this assignment was submitted: upload "
                                  "your .ipynb file (File > Download in JupyterLab).",
                                  *notes]))
    graded = scratch / "graded"
    argv = [str(bundle), *map(str, notebooks), "--out", str(graded), "--jobs", "1",
            "--timeout", f"{timeout:g}", "--memory", f"{memory_mb:g}", "--copied",
            _copied(root), "--quiet", "--no-report"]  # one student: no class report
    status = cli.main(argv)  # labkit grade
    parts = [json.loads(p.read_text("utf-8")) for p in sorted(graded.glob("*/results.json"))]
    if status != 0 or len(parts) != len(notebooks):
        notes.insert(0, f"labkit grade could not grade this submission (exit status "
                        f"{status}); {_ASK}")
    return merge_results(parts, output="\n".join(notes))


def close_labkit_to_children() -> bool:
    """Make labkit's installed package readable by root alone, in Gradescope's container.

    The container runs as root and is thrown away after one submission; a sandboxed child,
    which runs under a user id of its own, then cannot read labkit's references even where
    the container allows neither Landlock nor a mount namespace. True when done.
    """
    import labkit

    if os.geteuid() != 0:
        return False
    folder = Path(labkit.__file__).resolve().parent
    try:
        os.chmod(folder, 0o700)
    except OSError:
        return False
    return True


def run(root: str | Path, *, timeout: float = 10.0, memory_mb: float = 512.0
        ) -> dict[str, Any]:
    """Grade the submission under `root`; write and return its results.json."""
    root = Path(root)
    results = root / "results"
    _write(results, _failed(_UNFINISHED))
    scratch = Path(tempfile.mkdtemp(prefix="labkit-gradescope-"))
    try:
        data = _grade(root, scratch, timeout=timeout, memory_mb=memory_mb)
    except (Exception, SystemExit) as exc:
        data = _failed(f"The grader failed ({type(exc).__name__}: {exc}); {_ASK}")
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    _write(results, data)
    return data


def main(argv: list[str] | None = None) -> int:
    """``python -m labkit.grading.gradescope.run [ROOT]`` (default: /autograder)."""
    args = sys.argv[1:] if argv is None else argv
    root = args[0] if args else os.environ.get("AUTOGRADER_ROOT", "/autograder")
    if Path(root).resolve() == Path("/autograder"):  # Gradescope's own container
        close_labkit_to_children()
    data = run(root)
    import labkit

    print(f"labkit ({Path(labkit.__file__).parent}): {data['score']:g} points; "
          f"{len(data['tests'])} test(s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
