"""The class report's pictures: PNG histograms, inlined as ``data:`` URIs.

matplotlib is imported on the first picture, never at import time: the grader's fork
server imports this package on its way to its own module and must not carry it. Figures are
drawn on matplotlib's Agg canvas directly (no pyplot, so no global state and no GUI
backend is chosen), one small figure and its axes reused for every picture.
"""

from __future__ import annotations

import base64
import io
import itertools
from collections.abc import Sequence
from typing import Any

__all__ = ["Histograms"]

_RED, _AMBER, _GREEN = "#c0392b", "#d9a21b", "#2e8b57"


class Histograms:
    """Draws the points histograms of one report (one reused figure).

    Examples
    --------
    >>> uri = Histograms().points([(0.0, 3), (1.0, 5), (2.0, 12)], 2.0)
    >>> uri.startswith("data:image/png;base64,")
    True
    """

    def __init__(self, size: tuple[float, float] = (3.6, 2.0), dpi: int = 90) -> None:
        self._size, self._dpi = size, dpi
        self._figure: Any = None
        self._bars: Any = None

    def _axes(self) -> tuple[Any, Any]:
        """Return the one axes and its bars (made once: making axes costs more than drawing)."""
        if self._figure is None:
            from matplotlib.backends.backend_agg import FigureCanvasAgg
            from matplotlib.collections import PolyCollection
            from matplotlib.figure import Figure

            # fixed margins: a layout engine would draw every figure twice
            self._figure = Figure(figsize=self._size, dpi=self._dpi)
            self._figure.subplots_adjust(left=0.14, right=0.97, bottom=0.22, top=0.95)
            FigureCanvasAgg(self._figure)
            axes = self._figure.add_subplot()
            axes.set_xlabel("points", fontsize=8)
            axes.set_ylabel("submissions", fontsize=8)
            # one collection of rectangles: a patch per bar costs ten times as much
            self._bars = axes.add_collection(PolyCollection([], linewidths=0))
        return self._figure.axes[0], self._bars

    def points(self, counts: Sequence[tuple[float, int]], max_points: float, *,
               step: float | None = None) -> str:
        """Draw a bar per points value reached, coloured from red (0) to green (full marks).

        Parameters
        ----------
        counts : sequence of (float, int)
            Each points value and how many submissions got it.
        max_points : float
            Full marks (the x axis runs from 0 to it).
        step : float, optional
            The spacing of the possible values (full marks / number of cases); sets
            the bars' width.
        """
        axes, bars = self._axes()
        values = [v for v, _ in counts]
        top = max([max_points, *values, 1e-9])
        if step is None or step <= 0:
            gaps = [b - a for a, b in itertools.pairwise(values) if b > a]
            step = min([*gaps, top / 10])
        half = 0.4 * step
        bars.set_verts([[(v - half, 0), (v - half, c), (v + half, c), (v + half, 0)]
                        for v, c in counts])
        bars.set_facecolor([_GREEN if v >= max_points - 1e-9 else _RED if v <= 1e-9
                            else _AMBER for v in values])
        highest = max([c for _, c in counts] or [1])
        axes.set_xlim(-0.6 * step, top + 0.6 * step)
        axes.set_ylim(0, highest * 1.08)
        # three ticks set by hand: matplotlib's tick search costs more than the drawing
        xticks = [0.0, top / 2, top]
        axes.set_xticks(xticks, [f"{t:.3g}" for t in xticks], fontsize=8)
        axes.set_yticks([0, highest], ["0", str(highest)], fontsize=8)
        return self._png()

    def _png(self) -> str:
        buffer = io.BytesIO()
        self._figure.savefig(buffer, format="png")
        return "data:image/png;base64," + base64.b64encode(buffer.getvalue()).decode("ascii")
