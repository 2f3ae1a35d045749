"""Shader exercises (labkit/grading/shader_exercise.py): checked by rendering, mistakes
caught, graded in the sandbox.

Every render here is small (the exercises' own check frames, 128×128 to 192×192) and
every run bounded by a time limit; the helper process and the fork servers are closed at
the end of the module.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator

import numpy as np
import pytest

import labkit
from labkit.grading._render_helper import shared_renderer
from labkit.grading.autograde.server_handle import Limits, ServerHandle
from labkit.grading.notebook import stub_solution
from labkit.grading.registry import all_exercises, get_exercise
from labkit.grading.shader_exercise import is_stub
from labkit.lectures import LECTURES

pytestmark = pytest.mark.render

SHADERS = sorted(i for i, e in all_exercises().items() if e.glsl is not None)
#: The time limit of the checks below, which test outcomes, not speed: on a loaded
#: machine the fog exercise's reference can take longer than a student's 10 s default.
TIMEOUT = 60


def _swap(text: str, a: str, b: str) -> str:
    return text.replace(a, "\0").replace(b, a).replace("\0", b)


def _replace(old: str, new: str) -> Callable[[str], str]:
    def change(source: str) -> str:
        assert old in source, f"the catalogue's mistake no longer applies: {old!r}"
        return source.replace(old, new)
    return change


#: Typical mistakes: (exercise, what the student got wrong, how, the case that says so).
# llvmpipe stops a fragment's loops after 65535 iterations, so an endless loop with a
# cheap body ends by itself within seconds; this one's body costs 200 sines, which makes
# it minutes of work (the result is used, so the compiler cannot drop the loop).
HANG = """\
vec4 mandelbrot(vec2 fragCoord)
{
  #define A1 x = sin(x * 1.0001 + 0.1);
  #define A10 A1 A1 A1 A1 A1 A1 A1 A1 A1 A1
  #define A100 A10 A10 A10 A10 A10 A10 A10 A10 A10 A10
  float x = fract(fragCoord.x * 0.01);
  float n = 0.0;
  while (x > -2.0)
  {
    A100 A100
    n += 1.0;
  }
  return vec4(vec3(n + x), 1.0);
}
"""


MISTAKES = [
    ("envmap.mirror_glsl", "the incident vector's sign (eye − P)",
     _replace("vec3 I = P - eye;", "vec3 I = eye - P;"), "seen head-on"),
    ("envmap.mirror_glsl", "R looked up in eye space",
     _replace("texture(actortexture, R)", "texture(actortexture, envViewRotation * R)"),
     "from the side and above"),
    ("bumpmap.bump_glsl", "the light vector not normalised",
     _replace("vec3 L = normalize(vec3(dot(frameT, toLight), dot(frameB, toLight), "
              "dot(frameN, toLight)));", "vec3 L = vec3(dot(frameT, toLight), "
              "dot(frameB, toLight), dot(frameN, toLight));"), "light in front"),
    ("bumpmap.bump_glsl", "s and t swapped",
     _replace("texture(normalMap, st)", "texture(normalMap, st.ts)"), "light to the right"),
    ("bumpmap.bump_glsl", "the light left in model space, not tangent space",
     _replace("vec3(dot(frameT, toLight), dot(frameB, toLight), dot(frameN, toLight))",
              "toLight"), "light in front"),
    ("bumpmap.bump_glsl", "the normal map not decoded (2c − 1)",
     _replace(".rgb * 2.0 - 1.0", ".rgb"), "light in front"),
    ("fractals.mandelbrot_glsl", "|z| > 4 instead of |z|² > 4",
     _replace("dot(z, z) > 4.0", "dot(z, z) > 16.0"), "the default view"),
    ("fractals.mandelbrot_glsl", "x and y swapped",
     lambda s: _swap(s, "ij.x", "ij.y"), "the default view"),
    ("fractals.mandelbrot_glsl", "z² + c with the imaginary part's sign flipped",
     _replace("2.0 * z.x * z.y", "-2.0 * z.x * z.y"), "a zoom near the neck"),
    ("fractals.mandelbrot_glsl", "counting to k + 1",
     _replace("count = k;", "count = k + 1;"), "the default view"),
    ("blending.fog_glsl", "exp2 as e^(-density z²) instead of e^(-(density z)²)",
     _replace("exp(-(fogDensity * z) * (fogDensity * z))", "exp(-fogDensity * z * z)"),
     "exp2 fog, density 0.06"),
    ("blending.fog_glsl", "linear fog the wrong way round",
     _replace("(fogEnd - z) / (fogEnd - fogStart)", "(z - fogStart) / (fogEnd - fogStart)"),
     "linear fog, 4 to 24"),
    ("blending.fog_glsl", "f not clamped",
     _replace("f = clamp(f, 0.0, 1.0);", ""), "linear fog, 4 to 24"),
    ("blending.fog_glsl", "colour and fog colour swapped in the blend",
     _replace("f * colour + (1.0 - f) * fogColor", "(1.0 - f) * colour + f * fogColor"),
     "linear fog, 4 to 24"),
    ("imaging.sobel_glsl", "the lecture's 1-3-1 weights instead of 1-2-1",
     lambda s: s.replace("2.0 * texture", "3.0 * texture"), "a checkerboard, gain ⅛"),
    ("imaging.sobel_glsl", "|gx| + |gy| instead of the magnitude",
     _replace("sqrt(gx * gx + gy * gy)", "(abs(gx) + abs(gy))"), "terrain, gain 1"),
    ("imaging.sobel_glsl", "a neighbour read one row off",
     _replace("texture(image, tc + vec2(d.x, -d.y)) - texture",
              "texture(image, tc + vec2(d.x, d.y)) - texture"), "terrain, gain 1"),
    ("imaging.sobel_glsl", "gain forgotten",
     _replace("return gain * sqrt", "return sqrt"), "a checkerboard, gain ⅛"),
]


@pytest.fixture(scope="module", autouse=True)
def _helper() -> Iterator[None]:
    yield
    shared_renderer().close()


def test_each_lecture_has_a_shader_exercise() -> None:
    assert {i.partition(".")[0] for i in SHADERS} >= set(LECTURES)


@pytest.mark.parametrize("exercise_id", SHADERS)
def test_the_reference_passes_and_the_stub_is_not_attempted(exercise_id: str) -> None:
    exercise = get_exercise(exercise_id)
    feedback = labkit.check(exercise_id, exercise.glsl.solution, timeout=TIMEOUT)
    assert feedback.status == "passed" and feedback.points == exercise.points, str(feedback)
    stub = exercise.glsl.stub_source
    assert labkit.check(exercise_id, stub, timeout=TIMEOUT).status == "not attempted"
    # what it draws decides, not its text: the stub's line left below a right answer
    signature, _, body = exercise.glsl.solution.partition("{")
    right = f"{signature}{{{body.rstrip().removesuffix('}')}  {exercise.glsl.stub}\n}}\n"
    assert "labkitNotYet" in right
    feedback = labkit.check(exercise_id, right, timeout=TIMEOUT)
    assert feedback.status == "passed", str(feedback)
    broken = labkit.check(exercise_id, f"{signature}{{\n  return 1.0 +;\n}}\n",
                          timeout=TIMEOUT)
    assert broken.status == "error" and "line 3" in broken.message, str(broken)


@pytest.mark.parametrize("exercise_id", SHADERS)
def test_a_stub_compiles_and_draws_not_yet(exercise_id: str) -> None:
    """Both stubs, labkit assign's and nbgrader's, render the magenta stripes."""
    exercise = get_exercise(exercise_id)
    master = f'{exercise.function} = """\n' + exercise.glsl.solution.replace(
        "{\n", "{\n  ### BEGIN SOLUTION\n", 1).rstrip().removesuffix("}") + \
        '  ### END SOLUTION\n}\n"""'
    ours = stub_solution(master, exercise.function, glsl_stub=exercise.glsl.stub)
    nbgrader = re.sub(r"(?s)### BEGIN SOLUTION.*### END SOLUTION",
                      "# YOUR CODE HERE\n  raise NotImplementedError()", master)
    for cell in (ours, nbgrader):
        namespace: dict = {}
        exec(cell, namespace)
        source = namespace[exercise.function]
        assert is_stub(source)
        frame = exercise.glsl.render(source, **exercise.cases[0].kwargs).astype(int)
        magenta = (frame[..., 0] > 200) & (frame[..., 1] < 60) & (frame[..., 2] > 180)
        grey = np.all(np.abs(frame - 140) < 8, axis=-1)
        # stripes where the student's code draws (the whole frame, or the mirror)
        assert magenta.mean() > 0.05 and grey.mean() > 0.05
        assert 0.3 < magenta.sum() / (magenta.sum() + grey.sum()) < 0.7


@pytest.mark.parametrize(("exercise_id", "mistake", "change", "case"), MISTAKES,
                         ids=[m[1] for m in MISTAKES])
def test_a_typical_mistake_fails_with_a_helpful_message(
        exercise_id: str, mistake: str, change: Callable[[str], str], case: str) -> None:
    exercise = get_exercise(exercise_id)
    feedback = labkit.check(exercise_id, change(exercise.glsl.solution), timeout=TIMEOUT)
    assert feedback.status in ("failed", "partial"), f"{mistake}: {feedback}"
    failing = [o for o in feedback.outcomes if not o.passed]
    assert case in [o.case.name for o in failing], f"{mistake}: {feedback}"
    assert "% of pixels within" in feedback.message
    text = str(feedback)
    assert "frame (see the pictures)" in text and "hint" in text
    html = feedback._repr_html_()
    assert html.count("class='labkit-frame'") == 2 * len(failing)  # yours and the reference
    assert html.count("class='labkit-diff'") == len(failing)
    assert "your frame" in html and "reference" in html


def test_a_shader_that_never_ends_is_stopped_by_the_time_limit() -> None:
    feedback = labkit.check("fractals.mandelbrot_glsl", HANG, timeout=2)
    assert feedback.status == "timeout", str(feedback)
    # the helper was replaced: the next check works
    good = get_exercise("fractals.mandelbrot_glsl").glsl.solution
    assert labkit.check("fractals.mandelbrot_glsl", good, timeout=TIMEOUT).passed


def test_a_value_that_is_not_glsl_is_a_clear_error() -> None:
    with pytest.raises(TypeError, match="mandelbrot_glsl must be your GLSL source as a string"):
        labkit.check("fractals.mandelbrot_glsl", 42)


def test_the_live_view_runs_the_students_shader_once_it_passes(capsys) -> None:
    exercise = get_exercise("fractals.mandelbrot_glsl")
    wrong = exercise.glsl.solution.replace("> 4.0", "> 16.0")
    scene = labkit.shader_scene(exercise.id, wrong)
    assert scene.source == exercise.glsl.solution
    assert "reference" in capsys.readouterr().out
    scene = labkit.shader_scene(exercise.id, exercise.glsl.solution + "\n// mine\n")
    assert scene.source.endswith("// mine\n")
    assert "runs your shader" in capsys.readouterr().out
    scene.close()


@pytest.fixture(scope="module")
def worker() -> Iterator[ServerHandle]:
    with ServerHandle(shaders=True) as pool:
        yield pool


def _cell(exercise_id: str, source: str) -> str:
    return f"{get_exercise(exercise_id).function} = '''\n{source}'''\n"


@pytest.mark.parametrize("exercise_id", SHADERS)
def test_grading_renders_in_the_sandbox(worker: ServerHandle, exercise_id: str) -> None:
    exercise = get_exercise(exercise_id)
    calls = [((), dict(c.kwargs)) for c in exercise.cases]
    run = worker.run(_cell(exercise_id, exercise.glsl.solution), exercise.function, calls,
                     Limits(timeout=30), glsl=exercise_id)
    assert run.status == "ok", run.message
    assert any(s.startswith("seccomp") for s in run.sandbox), run.sandbox
    assert any(s.startswith("landlock") for s in run.sandbox), run.sandbox
    for (kind, frame), case in zip(run.answers, exercise.cases, strict=True):
        assert kind == "ok"
        assert np.array_equal(frame, exercise.reference(**case.kwargs))


def test_grading_a_shader_runs_none_of_its_cells_python(worker: ServerHandle) -> None:
    """The shader is read from the cell's string literal; the cell itself never runs."""
    exercise = get_exercise("fractals.mandelbrot_glsl")
    cell = ("import os, threading\nthreading.Thread(target=print).start()\nos._exit(3)\n"
            + _cell(exercise.id, exercise.glsl.solution))
    run = worker.run(cell, exercise.function, [((), dict(exercise.cases[0].kwargs))],
                     Limits(timeout=30), glsl=exercise.id)
    assert run.status == "ok", (run.status, run.message)
    assert np.array_equal(run.answers[0][1], exercise.reference(**exercise.cases[0].kwargs))
    computed = f"{exercise.function} = 'vec4 ' + 'mandelbrot(vec2 fragCoord) {{}}'\n"
    run = worker.run(computed, exercise.function, [((), dict(exercise.cases[0].kwargs))],
                     Limits(timeout=30), glsl=exercise.id)
    assert run.status == "error" and "one string literal" in run.message, run
    with pytest.raises(ValueError, match="shaders=True"):
        worker.run("def f(x):\n    return x\n", "f", [((1,), {})])


def test_grading_a_shader_that_never_ends_times_out(worker: ServerHandle) -> None:
    exercise = get_exercise("fractals.mandelbrot_glsl")
    run = worker.run(_cell(exercise.id, HANG), exercise.function,
                     [((), dict(exercise.cases[0].kwargs))], Limits(timeout=3), glsl=exercise.id)
    assert run.status == "timeout", (run.status, run.message)


@pytest.mark.parametrize(("cell", "read"), [
    ("s = 'a'\n", "a"),
    ("s = 'a'\nif x:\n    s = 'b'\ns: str = 'c'\n", "c"),  # the last binding counts
    ("s = 'a'\ndef s():\n    pass\n", None),  # rebound to a function when the cell runs
    ("s = 'a'\nif x:\n    s = 'b'\n", None),
    ("s = 'a'\ns += '!'\n", None),
    ("s = 'a'\nimport os as s\n", None),
    ("s = 'a'\nfor s in ['b']:\n    pass\n", None),
    ("s = 'a'\ntry:\n    pass\nexcept Exception as s:\n    pass\n", None),
    ("def f():\n    s = 'b'\ns = 'a'\n", "a"),  # a function's own name is not the cell's
    ("s = ''.join(['a'])\n", None),
    ("t = 'a'\n", None),
])
def test_the_shader_is_the_literal_the_cell_leaves_in_its_name(cell: str, read: str | None) -> None:
    from labkit.grading.shader_exercise import ShaderLiteralError, shader_literal

    if read is None:
        with pytest.raises(ShaderLiteralError):
            shader_literal(cell, "s")
    else:
        assert shader_literal(cell, "s") == read
