"""The Python part of setup.sh: labkit's wheel (in this folder) into $AUTOGRADER_ROOT/venv.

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
    subprocess.run([str(python), "-m", "pip", "install", "--quiet", "--disable-pip-version-check",
                    *options, str(wheels[0])], check=True)
    # from the venv's folder: python -c puts the working folder first on sys.path
    subprocess.run([str(python), "-c", "import labkit.grading.gradescope.run"], check=True,
                   cwd=venv)
    print(f"setup_python.py: {wheels[0].name} installed in {venv}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
