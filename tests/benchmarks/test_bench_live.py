"""benchmarks/bench_live.py measures every live view the notebooks open, as they open it."""

from __future__ import annotations

import re
import sys
from pathlib import Path

BENCHMARKS = Path(__file__).resolve().parents[2] / "benchmarks"
sys.path.insert(0, str(BENCHMARKS))

import bench_live  # noqa: E402


def test_every_live_view_of_the_notebooks_is_measured() -> None:
    text = "".join(path.read_text(encoding="utf-8")
                   for path in sorted(bench_live.NOTEBOOKS.glob("*.ipynb")))
    opened = len(re.findall(r"LiveView\(", text))
    labels = [label for label, _ in bench_live.scenes()]
    assert len(labels) == opened >= 30
    assert labels[0] == "basics.LitScene"
    assert "envmap.ReflectionMap2" in labels and "fractals.mandelbrot_glsl (live)" in labels


def test_the_notebooks_arguments_are_kept() -> None:
    made = dict(bench_live.scenes())
    assert made["imaging.AccumulationScene"].keywords == {"samples": 4}
    assert made["fractals.GasketScene"].keywords == {"mode": "both"}


def test_every_kind_of_control_gets_its_values() -> None:
    from labkit.render.controls import Dropdown, Play, Slider, Toggle

    assert bench_live._values(Slider("s", 0, 10, 5, step=1), 3) == [0, 5, 10]
    assert bench_live._values(Slider("s", 1e-3, 1e-1, 1e-2, log=True), 3) == \
        [0.001, 0.01, 0.1]
    assert bench_live._values(Play(value=3), 2) == [4, 5]
    assert bench_live._values(Dropdown("d", ("a", "b", "c"), "a"), 4) == ["a", "b", "c", "a"]
    assert bench_live._values(Toggle("t", False), 4) == [True, False, True, False]
