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
import tempfile
from pathlib import Path

__all__ = ["hide_folder", "mount_folder", "open_to_children", "private_mounts", "release_folder"]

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


_MS_RDONLY, _MS_BIND = 0x1, 0x1000


def hide_folder(path: str) -> str | None:
    """Lay an empty read-only tmpfs over `path` (in this mount namespace); None, or why not.

    The server has imported what it needs from there already.
    """
    if _libc.mount(b"labkit-hidden", os.fsencode(path), b"tmpfs",
                   _MS_RDONLY | _MS_NOSUID | _MS_NODEV, b"size=4k,nr_inodes=2,mode=0555") != 0:
        return os.strerror(ctypes.get_errno())
    return None


def _searchable(path: str) -> bool:
    return bool(os.stat(path).st_mode & 0o001)


def open_to_children(paths: list[str]) -> None:
    """Make `paths` reachable by any user, in this mount namespace only.

    A Python installed under ``/root`` (pyenv's default) cannot be read by a child with a
    user id of its own, since ``/root`` lets no other user through. For each folder on
    the way that is closed to others, this lays a tmpfs open to all over it and binds
    back into it, at the same paths, what lies below it on the way to `paths`; nothing
    else of that folder is seen. The machine's own view is unchanged.
    """
    closed: dict[str, list[str]] = {}
    for path in paths:
        parents = [str(p) for p in reversed(Path(path).parents)][1:]  # not "/"
        for folder in parents:
            try:
                if not _searchable(folder):
                    closed.setdefault(folder, []).append(path)
                    break
            except OSError:
                break
    for folder, inside in closed.items():
        keep = tempfile.mkdtemp(prefix=".labkit-keep-")  # where the folder waits meanwhile
        if _libc.mount(os.fsencode(folder), os.fsencode(keep), None, _MS_BIND | _MS_REC,
                       None) != 0:
            os.rmdir(keep)
            continue
        if _libc.mount(b"labkit-open", os.fsencode(folder), b"tmpfs", _MS_NOSUID | _MS_NODEV,
                       b"size=64k,mode=0755") == 0:
            for path in inside:
                relative = os.path.relpath(path, folder)
                source, target = os.path.join(keep, relative), os.path.join(folder, relative)
                if os.path.isdir(source):
                    os.makedirs(target, exist_ok=True)
                else:
                    os.makedirs(os.path.dirname(target), exist_ok=True)
                    open(target, "a").close()
                _libc.mount(os.fsencode(source), os.fsencode(target), None,
                            _MS_BIND | _MS_REC, None)
        _libc.umount2(os.fsencode(keep), _MNT_DETACH)
        os.rmdir(keep)
