"""What the grader needs of the render layer for shader exercises, reached as exercise data."""

from __future__ import annotations

__all__ = ["prepare_rendering"]


def prepare_rendering() -> None:
    """Ready the fork server to render in its sandboxed children.

    Mesa is made single-threaded and one frame drawn before the fork; see
    :func:`labkit.render.student.prepare_rendering`.
    """
    from labkit.render.student import prepare_rendering as prepare

    prepare()
