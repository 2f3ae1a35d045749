"""The package versions a Gradescope zip was built with, and the check that an image has them.

``labkit assign --gradescope`` writes ``requirements.lock`` into the zip: every package
labkit needs to run (its dependencies, theirs, and so on, as this Python and platform
resolve their markers), each pinned to the version installed in the instructor's
environment, the one the course was tested with. ``setup.sh`` installs the wheel under
it as pip constraints, so the image Gradescope builds next term holds the same VTK and
numpy; ``run_autograder`` compares the image with it before grading and refuses when a
package that renders or grades differs, because a new VTK or numpy can change a frame or
a float and with it a student's points.

The lock is a pip constraints file (``name==version`` lines), so pip reads it as it is;
packages the grading Python needs beyond it (a backport on an older Python) are resolved
by pip freely, and are not checked.
"""

from __future__ import annotations

import re
import sys
from importlib import metadata
from pathlib import Path

__all__ = ["LOCK_NAME", "RENDERS_OR_GRADES", "lock_mismatches", "lock_text", "parse_lock"]

#: The lock's file name, at the zip's root beside ``setup.sh``.
LOCK_NAME = "requirements.lock"

#: The packages whose version can change a grade: they render the shader exercises'
#: frames, compute or compare the answers, or read the notebooks.
RENDERS_OR_GRADES = ("numpy", "vtk", "pyvista", "scikit-image", "scipy", "pillow",
                     "matplotlib", "nbformat", "pyseccomp")


def _normal(name: str) -> str:
    """Return a distribution name as pip compares them (PEP 503)."""
    return re.sub(r"[-_.]+", "-", name).lower()


def _closure(root: str) -> dict[str, str]:
    """``{name: version}`` of what `root` needs, recursively, as installed here."""
    from packaging.requirements import Requirement

    found: dict[str, str] = {}
    pending, seen = [root], {_normal(root)}
    while pending:
        name = pending.pop()
        try:
            dist = metadata.distribution(name)
        except metadata.PackageNotFoundError:
            raise RuntimeError(f"labkit needs {name!r}, which is not installed here; "
                               "install labkit's dependencies before writing the lock"
                               ) from None
        found[_normal(name)] = dist.version
        for text in dist.requires or ():
            requirement = Requirement(text)
            if requirement.marker is not None and not requirement.marker.evaluate(
                    {"extra": ""}):
                continue  # an extra's, or another Python's or platform's
            if _normal(requirement.name) not in seen:
                seen.add(_normal(requirement.name))
                pending.append(requirement.name)
    found.pop(_normal(root), None)  # the zip carries labkit itself, as a wheel
    return found


def lock_text() -> str:
    """Return the lock of this environment: labkit's dependencies, pinned as installed here."""
    pins = _closure("labkit")
    python = ".".join(map(str, sys.version_info[:2]))
    head = ["# The packages labkit's Gradescope grader was built with, written by",
            f"# labkit assign --gradescope on {sys.platform}. setup.sh installs them as pip",
            "# constraints; run_autograder refuses to grade when a package that renders or",
            "# grades differs.", f"# python: {python}"]
    return "\n".join([*head, *(f"{name}=={pins[name]}" for name in sorted(pins))]) + "\n"


def parse_lock(text: str) -> dict[str, str]:
    r"""``{name: version}`` from a lock's ``name==version`` lines.

    Examples
    --------
    >>> parse_lock("# a comment\nNumPy==2.1.0\nscikit_image==0.25.0\n")
    {'numpy': '2.1.0', 'scikit-image': '0.25.0'}
    """
    pins = {}
    for number, line in enumerate(text.splitlines(), start=1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        name, sep, version = line.partition("==")
        if not sep or not name.strip() or not version.strip():
            raise ValueError(f"{LOCK_NAME} line {number}: expected 'name==version', "
                             f"got {line!r}")
        pins[_normal(name.strip())] = version.strip()
    return pins


def lock_mismatches(lock: str | Path) -> list[str]:
    """List how this environment differs from the lock file `lock`; empty when it matches.

    Only the packages of :data:`RENDERS_OR_GRADES` the lock pins are compared.

    A missing or unreadable lock is a mismatch too: the grader cannot say what it is.
    """
    path = Path(lock)
    try:
        pins = parse_lock(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        return [f"the lock {path.name} cannot be read ({exc})"]
    problems = []
    for name in RENDERS_OR_GRADES:
        if name not in pins:
            continue
        try:
            installed = metadata.version(name)
        except metadata.PackageNotFoundError:
            problems.append(f"{name} {pins[name]} is locked but not installed")
            continue
        if installed != pins[name]:
            problems.append(f"{name} is {installed}, the lock says {pins[name]}")
    return problems
