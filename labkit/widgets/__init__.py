"""ipywidgets apps: the live render view of each lecture's scenes."""

from __future__ import annotations

from labkit.widgets.live import LiveView

__all__ = ["LiveView"]
