"""The grader's scratch folder, and the ones a killed grader left behind.

Each run makes ``labkit-grade-*`` in the temporary folder, holds an exclusive lock on
its ``.lock`` file while it runs, and removes it at the end. A run that was killed
(SIGKILL, a power cut) cannot remove its own; the next run removes every such folder
whose lock nobody holds. (What an exercise wrote lives in a tmpfs that vanished with its
fork server; what is left is empty folders.)
"""

from __future__ import annotations

import fcntl
import os
import shutil
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

__all__ = ["PREFIX", "remove_stale", "scratch_folder"]

PREFIX = "labkit-grade-"
_LOCK = ".lock"
_UNLOCKED_GRACE = 600.0  # s: a folder without a lock file yet may be one being made


def remove_stale(parent: str | Path | None = None) -> list[Path]:
    """Remove the scratch folders of graders that are gone; return them."""
    parent = Path(parent or tempfile.gettempdir())
    removed = []
    for folder in parent.glob(PREFIX + "*"):
        if not folder.is_dir() or folder.is_symlink():
            continue
        try:
            handle = os.open(folder / _LOCK, os.O_RDONLY | os.O_NOFOLLOW)
        except FileNotFoundError:
            try:
                stale = time.time() - folder.stat().st_mtime > _UNLOCKED_GRACE
            except OSError:
                continue
            if stale:
                shutil.rmtree(folder, ignore_errors=True)
                removed.append(folder)
            continue
        except OSError:
            continue
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            continue  # a running grader's
        else:
            shutil.rmtree(folder, ignore_errors=True)
            removed.append(folder)
        finally:
            os.close(handle)
    return removed


@contextmanager
def scratch_folder() -> Iterator[Path]:
    """Make a fresh scratch folder, locked while in use and removed afterwards.

    The stale ones of earlier runs are removed first.
    """
    remove_stale()
    folder = Path(tempfile.mkdtemp(prefix=PREFIX))
    handle = os.open(folder / _LOCK, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o600)
    fcntl.flock(handle, fcntl.LOCK_EX)
    os.chmod(folder, 0o711)  # sandboxed children, under their own uid, pass through
    try:
        yield folder
    finally:
        shutil.rmtree(folder, ignore_errors=True)
        os.close(handle)
