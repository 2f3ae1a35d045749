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
        """Name the case in feedback: its `name`, or ``case N`` for case `index`."""
        return self.name or f"case {index + 1}"


@dataclass(frozen=True)
class Exercise:
    """A graded exercise.

    Parameters
    ----------
    id : str
        ``<module>.<function>``, e.g. ``"envmap.reflect"``.
    reference : callable
        The correct implementation; it computes the expected answer of every case. A
        shader exercise leaves it out: its reference is `glsl`'s reference shader.
    cases : tuple of Case
        The public cases (a shader exercise's: the views it is checked at, as keyword
        parameters of its scene).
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
    glsl : labkit.grading.shader_exercise.GLSL, optional
        For a shader exercise, its declaration: the answer is GLSL source (a string
        named `function`), rendered at each case's parameters and compared as images.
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
    reference: Callable[..., Any] | None = None
    cases: tuple[Case, ...] = ()
    points: float = 1.0
    compare: str = "allclose"
    atol: float = 1e-6
    rtol: float = 1e-6
    pixel_tolerance: float = 8 / 255
    pixel_fraction: float = 0.99
    hint: str = ""
    glsl: Any = None
    blocks: tuple[str, ...] = ()

    def changed(self, *, extra_cases: tuple[Case, ...] = (), **fields: Any) -> Exercise:
        """Return a copy with `fields` changed and `extra_cases` added to its cases.

        This is how a course changes a shipped exercise.

        Examples
        --------
        >>> ex = Exercise("basics.double", reference=lambda x: 2 * x, cases=(Case((1,)),))
        >>> bigger = ex.changed(points=3.0, extra_cases=(Case((2,), name="two"),))
        >>> bigger.points, len(bigger.cases)
        (3.0, 2)
        """
        import dataclasses

        known = {f.name for f in dataclasses.fields(self)}
        unknown = sorted(set(fields) - known)
        if unknown:
            raise TypeError(f"{self.id}: changed() takes the fields {sorted(known)} and "
                            f"extra_cases; got {', '.join(unknown)}")
        cases = tuple(fields.pop("cases", self.cases)) + tuple(extra_cases)
        if "glsl" in fields and "reference" not in fields:
            fields["reference"] = None  # the new declaration's reference shader
        return dataclasses.replace(self, cases=cases, **fields)

    def __post_init__(self) -> None:
        """Check the declaration, naming the field and what it got; bind a shader's reference."""
        module, dot, function = self.id.partition(".")
        if not dot or not module.isidentifier() or not function.isidentifier():
            raise ValueError(f"Exercise id must look like '<module>.<function>'; got {self.id!r}")
        if self.compare not in COMPARISONS:
            raise ValueError(f"compare must be one of {COMPARISONS}; got {self.compare!r}")
        if not self.cases:
            raise ValueError(f"Exercise {self.id!r} must have at least one public case")
        if not all(isinstance(case, Case) for case in self.cases):
            raise ValueError(f"Exercise {self.id!r}: cases must be labkit.grading.Case "
                             f"records; got {[type(c).__name__ for c in self.cases]}")
        if self.glsl is not None:
            from labkit.grading.shader_exercise import reference_of

            if not (hasattr(self.glsl, "scene_type") and hasattr(self.glsl, "signature")):
                raise ValueError(f"Exercise {self.id!r}: glsl must be a "
                                 f"labkit.grading.shader_exercise.GLSL; got {self.glsl!r}")
            if self.compare == "allclose":  # the default: a shader's answer is a frame
                object.__setattr__(self, "compare", "image")
            if self.reference is None:
                object.__setattr__(self, "reference", reference_of(self.glsl))
        if not callable(self.reference):
            raise ValueError(f"Exercise {self.id!r}: reference must be the function that "
                             f"answers every case; got {self.reference!r}")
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
        """The lecture module the exercise belongs to (``envmap`` of ``envmap.reflect``)."""
        return self.id.partition(".")[0]

    @property
    def function(self) -> str:
        """The function the student writes (``reflect`` of ``envmap.reflect``)."""
        return self.id.partition(".")[2]
