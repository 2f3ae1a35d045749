"""The scratch folders: a killed grader's are removed, a running grader's kept."""

from __future__ import annotations

import os


def test_stale_scratch_folders_are_removed_live_ones_kept(tmp_path) -> None:
    import fcntl

    from labkit.grading.autograde.scratch import PREFIX, remove_stale

    stale, live = tmp_path / f"{PREFIX}stale", tmp_path / f"{PREFIX}live"
    for folder in (stale, live):
        folder.mkdir()
        (folder / ".lock").touch()
        (folder / "worker-x").mkdir()
    handle = os.open(live / ".lock", os.O_RDWR)
    fcntl.flock(handle, fcntl.LOCK_EX)
    try:
        assert remove_stale(tmp_path) == [stale]
    finally:
        os.close(handle)
    assert live.exists() and not stale.exists()
