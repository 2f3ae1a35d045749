"""Arrays that cost seconds to make (a photograph's heights, an orange's dimples), kept on
disk between kernels so a scene's first frame does not pay for them again.

The cache is a folder of ``.npy`` files, ``$LABKIT_CACHE`` or ``~/.cache/labkit``; a
file's name is a hash of what made it (the arguments, the functions' source, labkit's
version), so a changed recipe makes a new file. Writes are atomic (a temporary file, then a
rename); a cache that cannot be written or read only means computing again.
``LABKIT_CACHE=off`` turns it off.
"""

from __future__ import annotations

import hashlib
import inspect
import os
import tempfile
from collections.abc import Callable
from pathlib import Path

import numpy as np

__all__ = ["cache_folder", "cached_array"]


def cache_folder() -> Path | None:
    """Where cached arrays live, or None when ``LABKIT_CACHE=off``."""
    setting = os.environ.get("LABKIT_CACHE", "").strip()
    if setting.lower() == "off":
        return None
    if setting:
        return Path(setting)
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "labkit"


def cached_array(recipe: str, make: Callable[[], np.ndarray], *,
                 code: tuple[Callable, ...] = ()) -> np.ndarray:
    """`make()`'s array, from the cache when `recipe` (a full description of what
    `make` computes: the arguments, the versions of the libraries it calls) was made
    before with the same source of the functions in `code`; the array comes back
    exactly as made.

    Examples
    --------
    >>> cached_array("doctest: arange(3)", lambda: np.arange(3))
    array([0, 1, 2])
    """
    from labkit import __version__

    folder = cache_folder()
    if folder is None:
        return make()
    sources = "\n".join(inspect.getsource(func) for func in code)
    key = hashlib.sha256(f"{__version__}\n{recipe}\n{sources}".encode()).hexdigest()[:32]
    path = folder / f"{key}.npy"
    try:
        return np.load(path, allow_pickle=False)
    except (OSError, ValueError):
        pass
    array = np.asarray(make())
    try:
        folder.mkdir(parents=True, exist_ok=True)
        handle, temporary = tempfile.mkstemp(dir=folder, suffix=".tmp")
        try:
            with os.fdopen(handle, "wb") as file:
                np.save(file, array, allow_pickle=False)
            os.replace(temporary, path)
        finally:
            if os.path.exists(temporary):
                os.unlink(temporary)
    except OSError:
        pass  # a read-only home: compute next time too
    return array
