"""``labkit assign ... --gradescope``: the zip Gradescope's autograder settings take.

Gradescope unpacks it into ``/autograder/source``, runs its ``setup.sh`` once to build
the image, and for each submission runs ``run_autograder`` with the student's files in
``/autograder/submission``. The zip holds at its root:

``setup.sh``
    installs Debian's OSMesa and Python, then runs ``setup_python.py``;
``setup_python.py``
    makes ``/autograder/venv`` and installs the labkit wheel below into it, its
    dependencies pinned by the lock;
``requirements.lock``
    the versions of labkit's dependencies in the environment that wrote the zip
    (:mod:`~labkit.grading.gradescope.lock`); ``run_autograder`` refuses to grade in an
    image whose rendering and grading packages differ from it;
``run_autograder``
    grades the submission with ``labkit grade`` (:mod:`labkit.grading.gradescope.run`);
``labkit-<version>-py3-none-any.whl``
    built from the labkit checkout that made the zip, so the grader is that code;
``autograder/manifest.json``
    the bundle ``labkit assign`` wrote, hidden tests included;
``grading.json``
    how ``labkit grade`` is run there: ``{"copied": "flag"}`` or ``"zero"`` (what an
    answer equal to labkit's reference gets; :mod:`labkit.grading.similarity`).
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

from labkit.grading.gradescope.lock import LOCK_NAME, lock_text

__all__ = ["build_wheel", "checkout_root", "write_autograder_zip"]

_FILES = Path(__file__).with_name("files")
_EXECUTABLE = ("setup.sh", "run_autograder")


def checkout_root() -> Path:
    """Return the labkit source checkout this labkit runs from.

    Raises
    ------
    FileNotFoundError
        When labkit was installed from a wheel: the zip must carry a wheel built from
        the source, so ``--gradescope`` needs a checkout (``pip install -e .``).
    """
    import labkit

    root = Path(labkit.__file__).resolve().parents[1]
    if not (root / "pyproject.toml").is_file():
        raise FileNotFoundError(f"--gradescope builds labkit's wheel from its source, but "
                                f"labkit runs from {root}, which has no pyproject.toml; run "
                                "it from a checkout (pip install -e .)")
    return root


def build_wheel(out: Path, checkout: Path | None = None) -> Path:
    """Build labkit's wheel from `checkout` into folder `out`; return its path."""
    checkout = checkout_root() if checkout is None else checkout
    with tempfile.TemporaryDirectory(prefix="labkit-wheel-") as build:
        done = subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps",
                               "--disable-pip-version-check", "--wheel-dir", build,
                               str(checkout)], capture_output=True, text=True)
        if done.returncode != 0:
            raise RuntimeError(f"building labkit's wheel from {checkout} failed:\n"
                               f"{done.stderr[-2000:]}")
        (wheel,) = Path(build).glob("labkit-*.whl")
        target = out / wheel.name
        target.write_bytes(wheel.read_bytes())
    return target


def _add(archive: zipfile.ZipFile, name: str, data: bytes) -> None:
    info = zipfile.ZipInfo(name, date_time=(2024, 1, 1, 0, 0, 0))
    mode = 0o755 if name in _EXECUTABLE else 0o644
    info.external_attr = (0o100000 | mode) << 16  # a regular file with these permissions
    info.compress_type = zipfile.ZIP_DEFLATED
    archive.writestr(info, data)


def write_autograder_zip(autograder: str | Path, out: str | Path, *,
                         wheel: str | Path | None = None, copied: str = "flag") -> Path:
    """Write ``out/autograder.zip`` for the bundle folder `autograder`.

    Parameters
    ----------
    autograder : path
        The ``OUT/autograder`` folder ``labkit assign`` wrote.
    out : path
        The folder to write ``autograder.zip`` into (created when missing).
    wheel : path, optional
        A labkit wheel to carry; default: one built now from the checkout.
    copied : {"flag", "zero"}, default: "flag"
        ``labkit grade --copied`` on Gradescope: flag an answer equal to labkit's
        reference, or score it 0.
    """
    from labkit.grading.similarity import COPIED_POLICIES

    if copied not in COPIED_POLICIES:
        raise ValueError(f"copied must be one of {COPIED_POLICIES}; got {copied!r}")
    autograder, out = Path(autograder), Path(out)
    out.mkdir(parents=True, exist_ok=True)
    target = out / "autograder.zip"
    with tempfile.TemporaryDirectory(prefix="labkit-gradescope-") as staging:
        wheel = Path(wheel) if wheel is not None else build_wheel(Path(staging))
        partial = out / ".autograder.zip.partial"
        with zipfile.ZipFile(partial, "w") as archive:
            for name in ("setup.sh", "setup_python.py", "run_autograder"):
                _add(archive, name, (_FILES / name).read_bytes())
            _add(archive, LOCK_NAME, lock_text().encode("utf-8"))
            _add(archive, wheel.name, wheel.read_bytes())
            _add(archive, "grading.json", json.dumps({"copied": copied}).encode())
            for path in sorted(autograder.rglob("*")):
                if path.is_file():
                    _add(archive, f"autograder/{path.relative_to(autograder).as_posix()}",
                         path.read_bytes())
        partial.replace(target)
    return target
