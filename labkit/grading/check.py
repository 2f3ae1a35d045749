"""``labkit.check``: run an exercise's cases on a student's function, in the notebook."""

from __future__ import annotations

import contextlib
import signal
import sys
import threading
import time
import warnings
from collections.abc import Callable, Iterable, Iterator
from typing import Any, cast

from labkit.grading._guard import guarded
from labkit.grading._reach import uses_beyond_blocks, watch
from labkit.grading._render_helper import RenderTimeout, shared_renderer
from labkit.grading.exercise import Case, Exercise
from labkit.grading.feedback import Feedback
from labkit.grading.judge import Outcome, call_case, expected_answer
from labkit.grading.registry import get_exercise
from labkit.grading.scoring import (
    DEFAULT_TIMEOUT,
    Score,
    case_outcome,
    error_text,
    hidden_case,
    run_failed,
    score,
    settle,
)
from labkit.grading.shader_exercise import student_function

#: What the feedback says when the function called labkit's own answer to the exercise.
USES_REFERENCE = ("uses labkit's reference: your function called labkit's own "
                  "{id}, which answers nothing while {id} is checked or graded (0 points)")

#: What the feedback says when the solution reaches labkit beyond its building blocks.
BEYOND_BLOCKS = ("uses {name}, which is not among {id}'s building blocks ({blocks}): when "
                 "graded, labkit gives a solution nothing else of itself, so this scores 0")

__all__ = ["check", "shader_scene", "solution_or_reference"]


class _OutOfTime(BaseException):
    """Raised into the student's function when the exercise's time is up."""


@contextlib.contextmanager
def _deadline(seconds: float) -> Iterator[None]:
    """Interrupt the calls after `seconds`.

    It uses SIGALRM, so only where that works: the main thread of a Unix process, as in
    a Jupyter kernel; elsewhere the block runs unbounded.
    """
    usable = hasattr(signal, "setitimer") and threading.current_thread() is \
        threading.main_thread()
    if not usable:
        yield
        return

    def _alarm(signum: int, frame: Any) -> None:
        raise _OutOfTime

    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def _run(exercise: Exercise, func: Callable[..., Any], cases: tuple[Case, ...],
         max_points: float, timeout: float, quiet: bool,
         stub_frame: Callable[[Case], Any] | None = None) -> Feedback:
    """Call `func` on each case and score the answers as ``labkit grade`` does."""
    feedback = Feedback(exercise.id, max_points=max_points)
    filename = None if exercise.glsl is not None else getattr(
        getattr(func, "__code__", None), "co_filename", None)
    expected = [expected_answer(exercise, case) for case in cases]
    started = time.monotonic()
    verdict: Score | None = None
    uses_reference = ""
    # labkit's own copies of a reference (the tests') are not a student's solution
    watched = exercise.glsl is None and not getattr(func, "_labkit_reference_copy", False)
    beyond = uses_beyond_blocks(func, exercise.blocks) if watched else []
    watching: contextlib.AbstractContextManager[list[str]] = (
        watch(exercise.blocks, call_case) if watched else contextlib.nullcontext([]))
    # nbgrader gives a grade cell 0 points for any output on stderr (numpy's warnings
    # too), which labkit grade never sees: a grade cell keeps the student's stderr apart.
    quieted: contextlib.AbstractContextManager[Any] = (
        contextlib.redirect_stderr(sys.stdout) if quiet else contextlib.nullcontext())
    try:
        with quieted, warnings.catch_warnings(), _deadline(timeout), watching as met:
            if quiet:
                warnings.simplefilter("ignore")
            for index, case in enumerate(cases):
                with guarded(exercise.id) as refused:  # labkit's own answer is not one
                    try:
                        kind, value = "ok", call_case(func, case)
                    except Exception as exc:  # the student's bug is what we report
                        kind, value = "error", error_text(exc, filename)
                beyond += [name for name in met if name not in beyond]
                if refused:
                    uses_reference = USES_REFERENCE.format(id=exercise.id)
                    feedback.outcomes.append(Outcome(case, index, "failed", uses_reference,
                                                   expected=expected[index]))
                    continue
                feedback.outcomes.append(case_outcome(
                    exercise, case, index, kind, value, expected[index],
                    stub_frame=stub_frame(case) if stub_frame is not None and index == 0
                    else None))
                if feedback.outcomes[0].status == "not attempted":
                    break
                if time.monotonic() - started > timeout:
                    raise _OutOfTime
    except (_OutOfTime, RenderTimeout):
        verdict = run_failed("timeout", exercise.function, f"did not finish within "
                             f"{timeout:g} s (an infinite loop?)")
    except MemoryError:
        verdict = run_failed("memory", exercise.function, "ran out of memory")
    if verdict is None and uses_reference:
        verdict = Score("failed", 0.0, uses_reference)
    if beyond and (verdict is None or verdict.points > 0):
        verdict = Score("failed", 0.0, BEYOND_BLOCKS.format(
            name=beyond[0], id=exercise.id, blocks=", ".join(exercise.blocks) or "none"))
    if verdict is None:
        feedback.outcomes = settle(feedback.outcomes)
        verdict = score(cases, feedback.outcomes, max_points)
    elif not uses_reference:
        feedback.outcomes.clear()
    feedback.status, feedback.points, feedback.message = verdict.status, verdict.points, \
        verdict.message
    return feedback


def _in_helper(exercise: Exercise, source: Any, timeout: float) -> Callable[..., Any]:
    """Bind the student's GLSL `source` to a function that renders in the helper process.

    All its renders together must end within `timeout` seconds of the first.
    """
    renderer = shared_renderer()
    renderer.start()
    started: list[float] = []

    def draw(text: str, *args: Any, **params: Any) -> Any:
        if not started:
            started.append(time.monotonic())
        return renderer.render(exercise.glsl, text, args, params,
                               deadline=started[0] + timeout)

    return student_function(exercise, source, render=draw)


def _stub_frame_in_helper(exercise: Exercise, timeout: float) -> Callable[[Case], Any]:
    """Make the function that renders the stub's frame at a case in the helper process.

    A first answer equal to that frame is the untouched stub.
    """
    def frame(case: Case) -> Any:
        return shared_renderer().render(exercise.glsl, exercise.glsl.stub_source,
                                        tuple(case.args), dict(case.kwargs),
                                        deadline=time.monotonic() + timeout)

    return frame


def check(exercise_id: str, func: Callable[..., Any] | str, *, cases: Iterable[Case] | None = None,
          hidden: bool = False, timeout: float = DEFAULT_TIMEOUT) -> Feedback:
    """Run the exercise's public cases (or `cases`) on `func`: the feedback.

    It shows each case passed or failed, the failing input, expected vs got and
    a hint; in Jupyter it renders as HTML. Status and points follow the one rule of
    :mod:`labkit.grading.scoring`, as ``labkit grade`` scores: a stub that still raises
    ``NotImplementedError`` is "not attempted" (0 points).

    ``hidden=True`` is the master notebook's hidden-tests cell: `cases` are the hidden
    cases, graded together with the public ones exactly as ``labkit grade`` grades them,
    their inputs never shown; its plain-text form is then its points, which is
    how an nbgrader grade cell reports partial credit.

    Parameters
    ----------
    exercise_id : str
        ``"<module>.<function>"``, e.g. ``"envmap.reflect"``.
    func : callable, or str
        The student's function; for a shader exercise, their GLSL source (rendered in a
        helper process, so that a shader that never ends is stopped by `timeout`).
    cases : iterable of Case, optional
        Instead of the public cases; with ``hidden=True``, the hidden cases.
    hidden : bool, default: False
    timeout : float, default: 10
        Seconds all the calls may take together ("timeout", 0 points, beyond).

    Examples
    --------
    >>> def lambert(N, L):
    ...     raise NotImplementedError
    >>> check("basics.lambert", lambert).status
    'not attempted'
    """
    exercise = get_exercise(exercise_id)
    if exercise.glsl is not None:
        func = _in_helper(exercise, func, float(timeout))
    elif not callable(func):
        raise TypeError(f"func must be your function (e.g. {exercise.function}); got "
                        f"{func!r}")
    if isinstance(timeout, bool) or not isinstance(timeout, (int, float)) or not timeout > 0:
        raise ValueError(f"timeout must be a positive number of seconds; got {timeout!r}")
    if hidden:
        chosen = exercise.cases + tuple(hidden_case(c, i + 1)
                                        for i, c in enumerate(cases or ()))
    else:
        chosen = tuple(exercise.cases if cases is None else cases)
    stub_frame = (_stub_frame_in_helper(exercise, float(timeout))
                  if exercise.glsl is not None else None)
    feedback = _run(exercise, func, chosen, float(exercise.points), float(timeout), hidden,
                  stub_frame)
    feedback.grade_cell = hidden
    return feedback


def solution_or_reference(exercise_id: str, func: Callable[..., Any]) -> Callable[..., Any]:
    """Return the student's `func` once written, else the reference (and say so).

    Demo cells call this so a student copy runs top to bottom before any exercise is
    solved.

    Examples
    --------
    >>> def lambert(N, L):
    ...     raise NotImplementedError
    >>> f = solution_or_reference("basics.lambert", lambert)
    labkit: basics.lambert is not written yet, so this cell uses labkit's reference.
    >>> float(f([0, 0, 1], [0, 0, 1]))
    1.0
    """
    exercise = get_exercise(exercise_id)
    # Exercise.__post_init__ sets every exercise's reference (a shader's from its GLSL)
    reference = cast(Callable[..., Any], exercise.reference)
    case = exercise.cases[0]
    try:
        call_case(func, case)
    except NotImplementedError:
        print(f"labkit: {exercise_id} is not written yet, so this cell uses labkit's reference.")
        return reference
    except Exception as exc:
        print(f"labkit: your {exercise.function} raised {type(exc).__name__}: {exc}; this cell "
              "uses labkit's reference until it works.")
        return reference
    return func


def shader_scene(exercise_id: str, source: str) -> Any:
    """Return the lecture's live scene, running the student's shader once it passes.

    The public cases are checked first (in the helper process, with the time limit): a
    shader that passes drives the scene, so the sliders run the student's own code; an
    untouched stub draws its "not yet" stripes; a shader that does not pass yet is
    replaced by labkit's reference, and the cell says so.
    """
    exercise = get_exercise(exercise_id)
    if exercise.glsl is None:
        raise ValueError(f"exercise_id must name a shader exercise; {exercise_id!r} is a "
                         "Python one")
    feedback = check(exercise_id, source)
    if feedback.passed or feedback.status == "not attempted":
        if feedback.passed:
            print(f"labkit: {exercise_id} passes, so this view runs your shader.")
        else:
            print(f"labkit: {exercise_id} is not written yet: this view draws 'not yet'.")
        return exercise.glsl.scene(source)
    print(f"labkit: {exercise_id} does not pass yet ({feedback.status}), so this view runs "
          "labkit's reference shader until it does.")
    return exercise.glsl.scene(exercise.glsl.solution)
