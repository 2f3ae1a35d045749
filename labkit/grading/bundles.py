"""``labkit assign SOURCE... OUT``: one bundle per assignment, kept out of git.

Each master notebook is one assignment (a lab), graded on its own: ``labkit assign
notebooks/ dist/`` writes, per master ``<name>.ipynb``,

* ``dist/<name>/student/<name>.ipynb`` — the copy to hand out;
* ``dist/<name>/autograder/manifest.json`` — the bundle ``labkit grade`` reads, hidden
  tests included (keep it private);
* with ``--gradescope``, ``dist/<name>/gradescope/autograder.zip`` — Gradescope's
  autograder for that assignment alone, so a wrong lab uploaded there is not graded as
  another one.

So a class report shows only that assignment's exercises. Before writing, the output
folder is checked against git (:func:`check_ignored`): a bundle inside a work tree that
does not ignore it would reach the repository with its hidden tests at the next
``git add -A``, so ``labkit assign`` refuses and says what to add to ``.gitignore``.
"""

from __future__ import annotations

import shutil
import subprocess
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from labkit._errors import AssignError

__all__ = ["assign_each", "check_ignored"]


def _git(folder: Path, *args: str) -> subprocess.CompletedProcess[str] | None:
    git = shutil.which("git")
    if git is None:
        return None
    try:
        return subprocess.run([git, "-C", str(folder), *args], capture_output=True, text=True,
                              timeout=30)
    except (OSError, subprocess.SubprocessError):
        return None


def check_ignored(target: str | Path) -> None:
    """Refuse a `target` (a folder to hold hidden tests) that git would commit.

    Raises
    ------
    AssignError
        When `target` lies inside a git work tree whose ignore rules do not cover it;
        the message names the work tree and the line to add to its ``.gitignore``.
    """
    target = Path(target).absolute()
    existing = target
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if not existing.is_dir():
        existing = existing.parent
    top = _git(existing, "rev-parse", "--show-toplevel")
    if top is None or top.returncode != 0 or not top.stdout.strip():
        return  # not in a work tree (or no git): nothing would commit it
    root = Path(top.stdout.strip())
    try:
        relative = target.resolve().relative_to(root.resolve())
    except ValueError:
        return
    probe = relative / "manifest.json"
    ignored = _git(root, "check-ignore", "-q", "--no-index", probe.as_posix())
    if ignored is not None and ignored.returncode == 0:
        return
    first = relative.parts[0] if relative.parts else relative.as_posix()
    raise AssignError(f"{target} lies in the git work tree {root}, which does not ignore it: "
                      "'git add -A' would commit the hidden tests. Add the line "
                      f"'/{first}/' to {root / '.gitignore'}, or write the bundle outside "
                      "the work tree")


def assign_each(masters: Sequence[Path], out: str | Path, *,
                assign: Callable[..., dict[str, Any]], warn: Any = None,
                gradescope: bool = False, copied: str = "flag") -> list[dict[str, Any]]:
    """Write one bundle per master notebook of `masters` into `out`.

    Each is made with `assign` (:func:`labkit.grading.assign.assign`, which calls this:
    passed in, so neither module imports the other); the module's docstring says what a
    bundle holds.

    Every master is checked (`assign` into a scratch folder), and every bundle's folder
    checked against git, before the first is written. Returns per assignment
    ``{"name", "student", "autograder", "gradescope", "manifest"}``.

    Raises
    ------
    FileNotFoundError, AssignError
        A source that is no master or folder; a malformed master; an output folder git
        would commit.
    """
    run = assign
    if not masters:
        raise FileNotFoundError("found no master notebook (*.ipynb) in the SOURCE folders given")
    out = Path(out)
    for master in masters:
        check_ignored(out / master.stem / "autograder")
    with_tree = [(master, out / master.stem) for master in masters]
    import tempfile

    with tempfile.TemporaryDirectory(prefix="labkit-assign-check-") as scratch:
        for master, _ in with_tree:  # every master checked before anything is written
            run([master], Path(scratch) / master.stem, warn=lambda _message: None)
    done = []
    wheel = None
    with tempfile.TemporaryDirectory(prefix="labkit-assign-wheel-") as build:
        for master, folder in with_tree:
            manifest = run([master], folder, warn=warn)
            archive = None
            if gradescope:
                from labkit.grading.gradescope.package import build_wheel, write_autograder_zip

                if wheel is None:
                    wheel = build_wheel(Path(build))
                archive = write_autograder_zip(folder / "autograder", folder / "gradescope",
                                               wheel=wheel, copied=copied)
            done.append({"name": master.stem, "student": folder / "student",
                         "autograder": folder / "autograder", "gradescope": archive,
                         "manifest": manifest})
    return done
