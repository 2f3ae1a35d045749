"""Exercises and their test cases as data.

An :class:`Exercise` names a function the student writes (id ``<module>.<function>``),
its points, the public :class:`Case` s a student sees, and the reference implementation
that computes every expected answer. Hidden cases live in the master notebooks between
``### BEGIN HIDDEN TESTS`` and ``### END HIDDEN TESTS`` and never reach a student copy.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

__all__ = ["COMPARISONS", "Case", "Exercise"]

#: How an answer is compared with the reference's: numbers within a tolerance, exactly
#: equal values, or images (uint8 or float in [0, 1]) compared pixel by pixel.
COMPARISONS = ("allclose", "exact", "image")


@dataclass(frozen=True)
class Case:
    """One call of the student's function: ``func(*args, **kwargs)``.

    Parameters
    ----------
    args, kwargs : tuple, mapping
        The inputs, plain numbers, lists, tuples or numpy arrays.
    name : str
        Shown in feedback, e.g. ``"head-on mirror"``.
    hint : str
        Shown when this case fails (never for hidden cases).
    raises : str, optional
        The name of the exception the call must raise (``"ValueError"``), for cases
        about bad input; the reference is then not called.
    hidden : bool
        Hidden cases are graded but their inputs are never shown.

    Examples
    --------
    >>> Case(([0, 0, -1], [0, 0, 1]), name="head-on").name
    'head-on'
    """

    args: tuple = ()
    kwargs: Mapping[str, Any] = field(default_factory=dict)
    name: str = ""
    hint: str = ""
    raises: str | None = None
    hidden: bool = False

    def label(self, index: int) -> str:
        return self.name or f"case {index + 1}"


@dataclass(frozen=True)
class Exercise:
    """A graded exercise.

    Parameters
    ----------
    id : str
        ``<module>.<function>``, e.g. ``"envmap.reflect"``.
    reference : callable
        The correct implementation; it computes the expected answer of every case.
    cases : tuple of Case
        The public cases.
    points : float, default: 1.0
        Full marks, split evenly over the cases that are graded.
    compare : {"allclose", "exact", "image"}, default: "allclose"
    atol, rtol : float
        Tolerances for "allclose".
    pixel_tolerance : float, default: 8/255
        For "image": how far a pixel may be from the reference (in [0, 1] units).
    pixel_fraction : float, default: 0.99
        For "image": the fraction of pixels that must be within `pixel_tolerance`.
    hint : str
        A general hint shown with any failure.
    glsl : labkit.grading.glsl.GLSL, optional
        For a shader exercise: the answer is GLSL source (a string named `function`),
        rendered at each case's parameters; see :func:`labkit.grading.glsl.glsl_exercise`.
    blocks : tuple of str, default: ()
        The building blocks: labkit functions the solution may use, by the import path a
        student writes (``"labkit.envmap.cube_face_uv"``). Where student code is graded,
        these are the only names of labkit it can import; everything else of labkit,
        the exercise's own reference first, is out of its reach.

    Examples
    --------
    >>> ex = Exercise("basics.double", reference=lambda x: 2 * x, cases=(Case((1,)),))
    >>> ex.module, ex.function
    ('basics', 'double')
    """

    id: str
    reference: Callable[..., Any]
    cases: tuple[Case, ...]
    points: float = 1.0
    compare: str = "allclose"
    atol: float = 1e-6
    rtol: float = 1e-6
    pixel_tolerance: float = 8 / 255
    pixel_fraction: float = 0.99
    hint: str = ""
    glsl: Any = None
    blocks: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        module, dot, function = self.id.partition(".")
        if not dot or not module.isidentifier() or not function.isidentifier():
            raise ValueError(f"Exercise id must look like '<module>.<function>'; got {self.id!r}")
        if self.compare not in COMPARISONS:
            raise ValueError(f"compare must be one of {COMPARISONS}; got {self.compare!r}")
        if not self.cases:
            raise ValueError(f"Exercise {self.id!r} must have at least one public case")
        object.__setattr__(self, "cases", tuple(self.cases))
        object.__setattr__(self, "blocks", tuple(self.blocks))
        for block in self.blocks:
            parts = block.split(".") if isinstance(block, str) else []
            if len(parts) < 2 or parts[0] != "labkit" or not all(p.isidentifier()
                                                                 for p in parts):
                raise ValueError(f"Exercise {self.id!r}: each of blocks must be an import "
                                 f"path like 'labkit.envmap.cube_face_uv'; got {block!r}")
        if self.glsl is not None and self.compare != "image":
            raise ValueError(f"a shader exercise compares images; {self.id!r} has "
                             f"compare={self.compare!r}")

    @property
    def module(self) -> str:
        return self.id.partition(".")[0]

    @property
    def function(self) -> str:
        return self.id.partition(".")[2]
