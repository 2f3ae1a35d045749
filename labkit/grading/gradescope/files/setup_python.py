"""The Python part of setup.sh: labkit's wheel (in this folder) into $AUTOGRADER_ROOT/venv.

Its dependencies are installed at the versions requirements.lock (beside this file)
pins, the instructor's, as pip constraints; after the install the venv is compared with
the lock and the build fails when a package that renders or grades differs, so the
instructor sees it when Gradescope builds the image, not in a student's score.

It runs before labkit is installed, so it uses the standard library only. Extra pip
options come from LABKIT_PIP_OPTIONS (e.g. "--no-index --no-deps" to install offline).
"""

from __future__ import annotations

import os
import shlex
import subprocess
import sys
from pathlib import Path


def main() -> int:
    """Install the wheel into the venv under the lock's constraints; return the exit status."""
    here = Path(__file__).resolve().parent
    root = Path(os.environ.get("AUTOGRADER_ROOT", "/autograder"))
    wheels = sorted(here.glob("labkit-*.whl"))
    if len(wheels) != 1:
        print(f"setup_python.py: expected one labkit wheel in {here}; found {len(wheels)}",
              file=sys.stderr)
        return 1
    venv = root / "venv"
    python = venv / "bin" / "python"
    if not python.exists():
        subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    options = shlex.split(os.environ.get("LABKIT_PIP_OPTIONS", ""))
    lock = here / "requirements.lock"
    options += ["--constraint", str(lock)]
    locked = [line.split(":", 1)[1].strip() for line in lock.read_text("utf-8").splitlines()
              if line.startswith("# python:")]
    running = ".".join(map(str, sys.version_info[:2]))
    if locked and locked[0] != running:
        print(f"setup_python.py: the lock was written with Python {locked[0]}, this is "
              f"{running}: a pinned version without a wheel for {running} fails below",
              file=sys.stderr)
    subprocess.run([str(python), "-m", "pip", "install", "--quiet", "--disable-pip-version-check",
                    *options, str(wheels[0])], check=True)
    # from the venv's folder: python -c puts the working folder first on sys.path
    check = ("import sys; from labkit.grading.gradescope.lock import lock_mismatches; "
             "problems = lock_mismatches(sys.argv[1]); print(*problems, sep='\\n'); "
             "sys.exit(1 if problems else 0)")
    if subprocess.run([str(python), "-c", check, str(lock)], cwd=venv).returncode != 0:
        print(f"setup_python.py: the venv does not hold what {lock.name} pins (above)",
              file=sys.stderr)
        return 1
    print(f"setup_python.py: {wheels[0].name} installed in {venv}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
