"""ipywidgets apps: the live render view of each lecture's scenes, and pictures side by
side (:func:`show`, :func:`difference`) that read without a kernel."""

from __future__ import annotations

from labkit.widgets.live import LiveView
from labkit.widgets.show import Picture, difference, show

__all__ = ["LiveView", "Picture", "difference", "show"]
