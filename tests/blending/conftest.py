"""The two overlapping quads the ground-truth and OIT tests draw, in either order."""

from __future__ import annotations

from collections.abc import Callable

import pytest


@pytest.fixture
def two_quads() -> Callable[[bool], tuple[list, list]]:
    """``two_quads(blue_first)``: a red quad behind a blue one (NDC, smaller z nearer),
    drawn red first or blue first, and their RGBA colours."""
    def make(blue_first: bool) -> tuple[list, list]:
        red = [[-0.6, -0.6, 0.2], [0.3, -0.6, 0.2], [0.3, 0.3, 0.2], [-0.6, 0.3, 0.2]]
        blue = [[-0.3, -0.3, -0.2], [0.6, -0.3, -0.2], [0.6, 0.6, -0.2], [-0.3, 0.6, -0.2]]
        polys, colors = [red, blue], [[1, 0, 0, 0.5], [0, 0, 1, 0.5]]
        return (polys[::-1], colors[::-1]) if blue_first else (polys, colors)

    return make
