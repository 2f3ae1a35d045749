"""A size-limited working folder per exercise: a tmpfs the fork server mounts for it.

The fork server first moves into a mount namespace of its own (:func:`private_mounts`),
so its mounts are invisible to the machine and vanish with it, even when the grader is
killed. For each exercise it mounts a fresh tmpfs of ``--disk`` MB (and a bounded number
of files) as the child's working folder (:func:`mount_folder`); after the child ends it
reads how full it got and unmounts it (:func:`release_folder`). What student code
writes there is memory, but never more than the quota, and it is gone with the
exercise. Needs root; elsewhere the folder is an ordinary one, bounded per file only.
"""

from __future__ import annotations

import ctypes
import os
import shutil

__all__ = ["mount_folder", "private_mounts", "release_folder"]

_CLONE_NEWNS = 0x00020000
_MS_NOSUID, _MS_NODEV, _MS_REC, _MS_PRIVATE = 0x2, 0x4, 0x4000, 0x40000
_MNT_DETACH = 2
_FILES = 20_000  # most files (inodes) an exercise may create
_libc = ctypes.CDLL(None, use_errno=True)


def private_mounts() -> str | None:
    """Enter a mount namespace whose mounts propagate nowhere; None, or why not."""
    if os.geteuid() != 0:
        return "the grader does not run as root"
    if _libc.unshare(_CLONE_NEWNS) != 0:
        return os.strerror(ctypes.get_errno())
    if _libc.mount(b"none", b"/", None, _MS_REC | _MS_PRIVATE, None) != 0:
        return os.strerror(ctypes.get_errno())
    return None


def mount_folder(path: str, megabytes: float, uid: int | None) -> None:
    """Mount a tmpfs of `megabytes` on the (empty) folder `path`, owned by `uid`."""
    owner = f",uid={uid},gid={uid}" if uid is not None else ""
    options = f"size={max(int(megabytes * 1024), 64)}k,nr_inodes={_FILES},mode=0700{owner}"
    if _libc.mount(b"labkit-task", os.fsencode(path), b"tmpfs", _MS_NOSUID | _MS_NODEV,
                   options.encode()) != 0:
        error = ctypes.get_errno()
        raise OSError(error, f"cannot mount the working folder: {os.strerror(error)}")


def release_folder(path: str, mounted: bool) -> bool:
    """Unmount (if `mounted`) and remove the folder; True when it had filled up."""
    full = False
    if mounted:
        try:
            usage = os.statvfs(path)
            full = usage.f_bavail * usage.f_frsize < 64 * 1024 or usage.f_favail < 2
        except OSError:
            pass
        _libc.umount2(os.fsencode(path), _MNT_DETACH)
    shutil.rmtree(path, ignore_errors=True)
    return full
