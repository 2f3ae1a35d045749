"""Reading a file a student handed in: a regular file only, and never past a size cap.

A submission folder is the student's: an entry named like a notebook may be a link (to
``/dev/zero``, to another student's file), a device or a pipe. :func:`read_regular`
opens without following a link and without blocking, checks the kind and size of what
it opened, and reads at most ``cap + 1`` bytes, so no entry can hang the grader or make
it read without end. Each route words the refusal for its own readers.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

__all__ = ["Refused", "read_regular"]


class Refused(Exception):
    """Say why a file was not read.

    `reason` is one of ``"missing"``, ``"link"``, ``"unreadable"`` (`detail` says why),
    ``"not regular"``, ``"too large"`` (its `size`) or ``"grew"`` (it passed the cap
    while it was read).
    """

    def __init__(self, reason: str, detail: str = "", size: int = 0) -> None:
        super().__init__(reason, detail)
        self.reason, self.detail, self.size = reason, detail, size


def read_regular(path: str | Path, cap: int) -> bytes:
    """Read the regular file `path`, `cap` bytes at most.

    Raises
    ------
    Refused
        For anything else: a missing entry, a link, a device or pipe, a file over `cap`.

    Examples
    --------
    >>> read_regular("/dev/null", 10)
    Traceback (most recent call last):
    ...
    labkit.grading._files.Refused: ('not regular', '')
    """
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK)
    except FileNotFoundError as exc:
        raise Refused("missing", exc.strerror or str(exc)) from None
    except OSError as exc:
        raise Refused("link" if os.path.islink(path) else "unreadable",
                      exc.strerror or str(exc)) from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise Refused("not regular")
        if info.st_size > cap:
            raise Refused("too large", size=info.st_size)
        chunks, left = [], cap + 1
        while left > 0 and (chunk := os.read(fd, min(left, 1 << 20))):
            chunks.append(chunk)
            left -= len(chunk)
    finally:
        os.close(fd)
    data = b"".join(chunks)
    if len(data) > cap:
        raise Refused("grew")
    return data
