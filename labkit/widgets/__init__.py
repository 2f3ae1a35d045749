"""Show labkit's scenes and images in a notebook.

:class:`LiveView` is the live render view of a lecture's scene, re-rendered as its
controls move; :func:`show` and :func:`difference` lay images side by side as a plain
PNG, which reads without a kernel.
"""

from __future__ import annotations

from labkit.widgets.live import LiveView
from labkit.widgets.show import Picture, difference, show

__all__ = ["LiveView", "Picture", "difference", "show"]
