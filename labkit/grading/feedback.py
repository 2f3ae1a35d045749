"""The feedback a student sees after ``labkit.check``: rich HTML in Jupyter, text elsewhere."""

from __future__ import annotations

import base64
import html
import io
from dataclasses import dataclass, field
from typing import TypeGuard

import numpy as np

from labkit.grading.judge import Outcome

__all__ = ["Feedback"]

_ICONS = {"passed": "✔", "failed": "✘", "error": "⚠", "not attempted": "…"}
_COLOURS = {"passed": "#1b7f3b", "failed": "#b3261e", "error": "#b3261e",
            "not attempted": "#6b6b6b"}


def _tidy(value: object) -> object:
    """Turn numpy scalars into plain numbers, so inputs read ``0.707``, not ``np.float64``."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (list, tuple)):
        return type(value)(_tidy(v) for v in value)
    return value


def _is_frame(value: object) -> TypeGuard[np.ndarray]:
    """Tell a rendered frame ((H, W, 3) uint8), shown as a picture, not as numbers."""
    return isinstance(value, np.ndarray) and value.dtype == np.uint8 and value.ndim == 3 \
        and value.shape[-1] in (3, 4)


def _short(value: object, limit: int = 300) -> str:
    value = _tidy(value)
    if _is_frame(value):
        return f"a {value.shape[1]}×{value.shape[0]} frame (see the pictures)"
    if isinstance(value, np.ndarray):
        with np.printoptions(precision=4, suppress=True, threshold=24, edgeitems=3):
            text = repr(value) if value.size <= 24 else (
                f"array of shape {value.shape}, dtype {value.dtype}:\n{value!r}")
    else:
        text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _png_data_uri(image: np.ndarray) -> str:
    from PIL import Image

    buffer = io.BytesIO()
    Image.fromarray(image).save(buffer, format="PNG")
    return "data:image/png;base64," + base64.b64encode(buffer.getvalue()).decode("ascii")


def _side_by_side(outcome: Outcome) -> str:
    """Your frame, the reference and the difference, side by side, each captioned."""
    panels = [("your frame", "labkit-frame", outcome.got),
              ("reference", "labkit-frame", outcome.expected)]
    if outcome.diff_image is not None:
        panels.append(("difference (red: beyond tolerance)", "labkit-diff", outcome.diff_image))
    width = min(320, max(192, outcome.got.shape[1]))
    cells = "".join(
        f"<figure style='display:inline-block;margin:0 8px 0 0'>"
        f"<img class='{kind}' src='{_png_data_uri(np.ascontiguousarray(image))}' "
        f"style='image-rendering:pixelated;width:{width}px'>"
        f"<figcaption style='text-align:center'>{html.escape(caption)}</figcaption></figure>"
        for caption, kind, image in panels)
    return f"<div class='labkit-frames'>{cells}</div>"


@dataclass
class Feedback:
    """What ``check`` found: one :class:`Outcome` per case run, and the exercise's score.

    The score (status, points, message) is :func:`labkit.grading.scoring.score`'s.

    Feedback on hidden tests (``grade_cell=True``) is what an nbgrader grade cell shows:
    its plain-text form is its points, which nbgrader reads as partial credit, and its
    HTML form the feedback.
    """

    exercise_id: str
    outcomes: list[Outcome] = field(default_factory=list)
    points: float = 0.0
    max_points: float = 0.0
    note: str = ""
    status: str = "not attempted"
    message: str = ""
    grade_cell: bool = False

    @property
    def passed(self) -> bool:
        """Whether every case passed."""
        return self.status == "passed"

    def _inputs(self, outcome: Outcome) -> str:
        case = outcome.case
        parts = [_short(a, 120) for a in case.args]
        parts += [f"{k}={_short(v, 120)}" for k, v in case.kwargs.items()]
        return ", ".join(parts)

    def summary(self) -> str:
        """Say the exercise, status, points and message in one line."""
        text = (f"{self.exercise_id}: {self.status} — {self.points:.3g}/{self.max_points:g} "
                "points")
        return f"{text}; {self.message}" if self.message else text

    def __str__(self) -> str:
        """Show the summary and each case, with input, expected, got and hint if failed."""
        lines = [self.summary()]
        if self.note:
            lines.append(self.note)
        for outcome in self.outcomes:
            label = outcome.case.label(outcome.index)
            lines.append(f"  {_ICONS[outcome.status]} {label}: {outcome.status}"
                         + (f" — {outcome.message}" if outcome.message else ""))
            if outcome.status in ("failed", "error") and not outcome.case.hidden:
                lines.append(f"      input:    {self._inputs(outcome)}")
                if outcome.expected is not None:
                    lines.append(f"      expected: {_short(outcome.expected)}")
                if outcome.got is not None:
                    lines.append(f"      got:      {_short(outcome.got)}")
                if outcome.case.hint:
                    lines.append(f"      hint:     {outcome.case.hint}")
        return "\n".join(lines)

    def __repr__(self) -> str:
        """Show the points alone in a grade cell (nbgrader's partial credit), else text."""
        return repr(float(self.points)) if self.grade_cell else str(self)

    def _repr_html_(self) -> str:
        status = self.status
        colour = _COLOURS.get(status, "#b3261e")
        rows = []
        for outcome in self.outcomes:
            label = html.escape(outcome.case.label(outcome.index))
            detail = html.escape(outcome.message)
            extra = ""
            if outcome.status in ("failed", "error") and not outcome.case.hidden:
                inputs = html.escape(self._inputs(outcome))
                extra += f"<div><b>input</b> <code>{inputs}</code></div>"
                frames = _is_frame(outcome.expected) and _is_frame(outcome.got)
                if outcome.expected is not None and not frames:
                    extra += (f"<div><b>expected</b> <pre>{html.escape(_short(outcome.expected))}"
                              "</pre></div>")
                if outcome.got is not None and not frames:
                    extra += (f"<div><b>got</b> <pre>{html.escape(_short(outcome.got))}</pre>"
                              "</div>")
                if outcome.case.hint:
                    extra += f"<div><b>hint</b> {html.escape(outcome.case.hint)}</div>"
                if frames:
                    extra += _side_by_side(outcome)
                elif outcome.diff_image is not None:
                    # small answers are blown up (pixelated) to at least 256 px wide
                    width = min(512, max(256, outcome.diff_image.shape[1]))
                    extra += ("<div><b>difference</b> (red: beyond tolerance)<br>"
                              f"<img class='labkit-diff' src='{_png_data_uri(outcome.diff_image)}'"
                              f" style='image-rendering:pixelated;width:{width}px'></div>")
            rows.append(
                f"<li class='labkit-case {outcome.status.replace(' ', '-')}' "
                f"style='color:{_COLOURS[outcome.status]}'>{_ICONS[outcome.status]} "
                f"<b>{label}</b>: {html.escape(outcome.status)}"
                f"{' — ' + detail if detail else ''}"
                f"<div style='color:#222;margin-left:1.5em'>{extra}</div></li>")
        note = f"<p>{html.escape(self.note)}</p>" if self.note else ""
        return (f"<div class='labkit-feedback {status.replace(' ', '-')}' "
                f"style='border-left:4px solid {colour};padding:4px 10px'>"
                f"<b style='color:{colour}'>{html.escape(self.summary())}</b>{note}"
                f"<ul style='list-style:none;padding-left:0.5em'>{''.join(rows)}</ul></div>")
