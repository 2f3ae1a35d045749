"""Controls as data: what a scene can be steered by, without importing ipywidgets.

:class:`labkit.widgets.LiveView` turns these into widgets; tests and benchmarks read
their ranges and drive scenes directly.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

__all__ = ["TOGGLE", "Button", "Control", "Dropdown", "Play", "Slider", "Toggle"]

#: A Button whose ``value`` is TOGGLE flips its boolean parameter instead of setting it.
TOGGLE = object()


@dataclass(frozen=True)
class Slider:
    """A number in ``[min, max]``; an int slider when min, max, step and value are ints."""

    name: str
    min: float
    max: float
    value: float
    step: float | None = None
    description: str = ""
    log: bool = False  # a logarithmic slider (for sizes that span decades)

    @property
    def is_int(self) -> bool:
        """Whether every number of the slider is an int, so its widget is an IntSlider."""
        values = (self.min, self.max, self.value, self.step if self.step is not None else 1)
        return all(isinstance(v, int) and not isinstance(v, bool) for v in values)


@dataclass(frozen=True)
class Toggle:
    """A boolean parameter shown as a check box."""

    name: str
    value: bool
    description: str = ""


@dataclass(frozen=True)
class Dropdown:
    """One of `options` (a sequence of values, or of ``(label, value)`` pairs)."""

    name: str
    options: tuple[Any, ...]
    value: Any
    description: str = ""


@dataclass(frozen=True)
class Button:
    """A push button for parameter `name`.

    `value` is what a press sets; TOGGLE flips a boolean; a function maps the current
    value to the new one (``Button("θ +5°", "theta", lambda v: v + 5)`` nudges a slider,
    which moves with it).
    """

    description: str
    name: str
    value: Any = TOGGLE

    def pressed(self, current: Any) -> Any:
        """Return the parameter's value after a press, given its `current` value.

        Examples
        --------
        >>> Button("Toggle", "on").pressed(False)
        True
        >>> Button("+5", "theta", lambda v: v + 5).pressed(30)
        35
        >>> Button("Rotate X", "axis", "x").pressed("z")
        'x'
        """
        if self.value is TOGGLE:
            return not current
        if callable(self.value):
            return self.value(current)
        return self.value


@dataclass(frozen=True)
class Play:
    """A play control: an integer frame counter that advances every `interval_ms`."""

    name: str = "frame"
    min: int = 0
    max: int = 10_000
    value: int = 0
    interval_ms: int = 50
    description: str = "play"


Control = Slider | Toggle | Dropdown | Button | Play
