"""labkit.blending.compositing: every blend factor and equation, over, a canvas on its page."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from labkit import blending
from labkit.blending import FACTORS, blend

SRC = np.array([0.8, 0.4, 0.2, 0.6])


DST = np.array([0.1, 0.5, 0.9, 0.3])


CONST = np.array([0.25, 0.5, 0.75, 0.4])


# The factor each name must give for SRC, DST, CONST (GL spec table 4.2), by hand.
EXPECTED_FACTOR = {
    "ZERO": [0, 0, 0, 0],
    "ONE": [1, 1, 1, 1],
    "SRC_COLOR": SRC,
    "ONE_MINUS_SRC_COLOR": 1 - SRC,
    "DST_COLOR": DST,
    "ONE_MINUS_DST_COLOR": 1 - DST,
    "SRC_ALPHA": [0.6] * 4,
    "ONE_MINUS_SRC_ALPHA": [0.4] * 4,
    "DST_ALPHA": [0.3] * 4,
    "ONE_MINUS_DST_ALPHA": [0.7] * 4,
    "CONSTANT_COLOR": CONST,
    "ONE_MINUS_CONSTANT_COLOR": 1 - CONST,
    "CONSTANT_ALPHA": [0.4] * 4,
    "ONE_MINUS_CONSTANT_ALPHA": [0.6] * 4,
    "SRC_ALPHA_SATURATE": [0.6, 0.6, 0.6, 1.0],   # min(0.6, 1 − 0.3) = 0.6
}


def test_every_factor_is_tested() -> None:
    assert set(EXPECTED_FACTOR) == set(FACTORS)


@pytest.mark.parametrize("name", FACTORS)
def test_source_factor(name: str) -> None:
    got = blend(SRC, DST, name, "ZERO", constant=CONST)
    np.testing.assert_allclose(got, np.clip(np.asarray(EXPECTED_FACTOR[name]) * SRC, 0, 1))


@pytest.mark.parametrize("name", FACTORS)
def test_destination_factor(name: str) -> None:
    got = blend(SRC, DST, "ZERO", name, constant=CONST)
    np.testing.assert_allclose(got, np.clip(np.asarray(EXPECTED_FACTOR[name]) * DST, 0, 1))


def test_saturate_uses_one_minus_destination_alpha_when_smaller() -> None:
    got = blend([1, 1, 1, 0.9], [0, 0, 0, 0.8], "SRC_ALPHA_SATURATE", "ZERO")
    np.testing.assert_allclose(got, [0.2, 0.2, 0.2, 0.9])


@pytest.mark.parametrize(("equation", "expected"), [
    ("ADD", 0.6 * SRC + 0.4 * DST),
    ("SUBTRACT", np.clip(0.6 * SRC - 0.4 * DST, 0, 1)),
    ("REVERSE_SUBTRACT", np.clip(0.4 * DST - 0.6 * SRC, 0, 1)),
    ("MIN", np.minimum(SRC, DST)),
    ("MAX", np.maximum(SRC, DST)),
])
def test_equations(equation: str, expected: np.ndarray) -> None:
    got = blend(SRC, DST, "SRC_ALPHA", "ONE_MINUS_SRC_ALPHA", equation=equation)
    np.testing.assert_allclose(got, expected)


def test_separate_alpha_factors_and_equation() -> None:
    got = blend(SRC, DST, "SRC_ALPHA", "ONE_MINUS_SRC_ALPHA", sfactor_alpha="ONE",
                dfactor_alpha="ONE_MINUS_SRC_ALPHA", equation_alpha="MAX")
    np.testing.assert_allclose(got[:3], 0.6 * SRC[:3] + 0.4 * DST[:3])
    assert got[3] == pytest.approx(0.6)


def test_lecture_over_example_and_clamping() -> None:
    np.testing.assert_allclose(blend([1, 0, 0, 0.5], [0.5, 0.5, 0.5, 1]), [0.75, 0.25, 0.25, 0.75])
    np.testing.assert_allclose(blend([0.9, 0.9, 0.9, 1], [0.9, 0.1, 0.9, 1], "ONE", "ONE"),
                               [1, 1, 1, 1])


def test_broadcasting_shapes() -> None:
    image = np.random.default_rng(1).random((5, 7, 4))
    assert blend(image, [0, 0, 0, 1]).shape == (5, 7, 4)
    assert blend([1, 0, 0, 0.5], image).shape == (5, 7, 4)


@pytest.mark.parametrize("bad", ["SRC_ALPA", "src_alpha", "GL_ONE", ""])
def test_unknown_factor_lists_valid_ones(bad: str) -> None:
    with pytest.raises(ValueError,
                       match=r"sfactor must be one of 'ZERO', 'ONE'.*'SRC_ALPHA_SATURATE'"):
        blend(SRC, DST, bad, "ONE")
    with pytest.raises(ValueError, match="dfactor_alpha must be one of"):
        blend(SRC, DST, "ONE", "ONE", dfactor_alpha=bad)


def test_unknown_equation() -> None:
    with pytest.raises(ValueError, match="equation must be one of 'ADD'"):
        blend(SRC, DST, equation="MULTIPLY")


@pytest.mark.parametrize(("src", "message"), [
    ([1.2, 0, 0, 1], r"src must lie in \[0, 1\].*1.2"),
    ([-0.1, 0, 0, 1], r"src must lie in \[0, 1\]"),
    ([1, 0, 0], r"src must be RGBA colours of shape \(\.\.\., 4\); got shape \(3,\)"),
    (np.zeros((2, 3)), r"shape \(2, 3\)"),
    (0.5, r"got shape \(\)"),
    ([np.nan, 0, 0, 1], "finite"),
])
def test_bad_colours(src: object, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        blend(src, DST)


def test_bad_destination_is_named() -> None:
    with pytest.raises(ValueError, match="dst must lie"):
        blend(SRC, [2, 0, 0, 1])


def test_premultiply_round_trip() -> None:
    rng = np.random.default_rng(2)
    c = rng.random((50, 4)) * 0.98 + 0.01
    np.testing.assert_allclose(blending.unpremultiply(blending.premultiply(c)), c)
    np.testing.assert_array_equal(blending.unpremultiply([0.0, 0, 0, 0]), [0, 0, 0, 0])


def test_over_straight_equals_premultiplied_route() -> None:
    rng = np.random.default_rng(3)
    s, d = rng.random((20, 4)), rng.random((20, 4))
    straight = blending.over(s, d)
    pre = blending.over(blending.premultiply(s), blending.premultiply(d), premultiplied=True)
    np.testing.assert_allclose(blending.premultiply(straight), pre, atol=1e-12)
    # Over an opaque destination it is the slide's formula and the blendFunc result.
    d[:, 3] = 1
    np.testing.assert_allclose(blending.over(s, d)[:, :3],
                               s[:, 3:] * s[:, :3] + (1 - s[:, 3:]) * d[:, :3])
    np.testing.assert_allclose(blending.over(s, d)[:, :3], blend(s, d)[:, :3])


def test_over_premultiplied_is_blend_one_one_minus_src_alpha() -> None:
    rng = np.random.default_rng(4)
    s = blending.premultiply(rng.random((30, 4)))
    d = blending.premultiply(rng.random((30, 4)))
    np.testing.assert_allclose(blending.over_premultiplied(s, d),
                               blend(s, d, "ONE", "ONE_MINUS_SRC_ALPHA"))


def test_canvas_on_page() -> None:
    canvas = blend([1, 0, 0, 0.5], [0.5, 0.5, 0.5, 1])
    np.testing.assert_allclose(blending.canvas_on_page(canvas), [1.0, 0.5, 0.5])
    np.testing.assert_allclose(blending.canvas_on_page(canvas, premultiplied=False),
                               0.75 * canvas[:3] + 0.25)
    np.testing.assert_allclose(blending.canvas_on_page([0.2, 0.3, 0.4, 1.0], (0, 0, 0)),
                               [0.2, 0.3, 0.4])
    with pytest.raises(ValueError, match="page must be RGB"):
        blending.canvas_on_page(canvas, (1, 1))


def test_math_module_imports_only_numpy() -> None:
    code = ("import sys, labkit.blending; bad = [m for m in ('vtk', 'vtkmodules', 'pyvista', "
            "'ipywidgets', 'matplotlib') if m in sys.modules]; print(bad); assert not bad")
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)


def test_cubet_canvas_on_a_white_page() -> None:
    from labkit.blending import blend, canvas_on_page

    canvas = blend([1, 0, 0, 0.5], [0.5, 0.5, 0.5, 1.0])
    np.testing.assert_allclose(canvas, [0.75, 0.25, 0.25, 0.75])
    np.testing.assert_allclose(canvas_on_page(canvas), [1.0, 0.5, 0.5])
