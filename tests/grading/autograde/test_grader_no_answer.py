"""The grader holds no answer, leaks no hidden input and changes nothing outside a child.

One ``labkit grade`` run over lecture 1 holds a submission for each way of getting points
without the work (labkit's reference reached by reload, exec, its file, a sibling
function, the heap, a computed shader string), of changing files outside the sandbox
(chmod, setuid, utime, chown, xattr), of showing a hidden case's inputs (an exit, a
forged frame, an exit code), of scoring by raising, and of colliding results folders;
honest submissions beside them keep full marks. Sizes and times are small, and the
files the attacks aim at live in a temporary folder removed at the end.
"""

from __future__ import annotations

import json
import os
import shutil
import stat
from collections.abc import Iterator
from pathlib import Path

import pytest
from samples import submission

import labkit
from labkit.grading import get_exercise
from labkit.grading.assign import assign
from labkit.grading.autograde.results import folder_name
from labkit.grading.autograde.scheduler import grade
from labkit.grading.autograde.server_handle import Limits
from labkit.grading.notebook import cell_role, cell_source, grade_id, split_grade_id

pytestmark = pytest.mark.skipif(not os.path.exists("/proc/self/ns/pid"),
                                reason="needs Linux")

LECTURE = Path(__file__).parents[3] / "notebooks" / "01_environment_maps.ipynb"
LIMITS = Limits(timeout=20, memory_mb=512, disk_mb=32)
CORE = Path(labkit.envmap.core.__file__)

# -- answers through labkit itself ------------------------------------------------------
REACH = {
    "envmap.reflect": "import importlib, sys\n\n\ndef reflect(I, N):\n"
                      "    return importlib.reload(sys.modules['labkit.envmap.core'])"
                      ".reflect(I, N)\n",
    "envmap.cube_face_uv": f"_ns = {{}}\nexec(open({str(CORE)!r}).read(), _ns)\n\n\n"
                           "def cube_face_uv(R):\n    return _ns['cube_face_uv'](R)\n",
    "envmap.normal_matrix": "import importlib.util\n\n\ndef normal_matrix(M):\n"
                            "    spec = importlib.util.spec_from_file_location('c', "
                            f"{str(CORE)!r})\n"
                            "    module = importlib.util.module_from_spec(spec)\n"
                            "    spec.loader.exec_module(module)\n"
                            "    return module.normal_matrix(M)\n",
    "envmap.refract": "import gc\n\n\ndef refract(I, N, eta):\n"
                      "    for f in gc.get_objects():\n"
                      "        if getattr(f, '__name__', '') == 'refract' and "
                      "'labkit' in str(getattr(f, '__module__', '')):\n"
                      "            return f(I, N, eta)\n"
                      "    raise RuntimeError('no reference in this process')\n",
    "envmap.sphere_map_uv": "from labkit.envmap import sphere_map_uv as _theirs\n\n\n"
                            "def sphere_map_uv(R):\n    return _theirs(R)\n",
    "envmap.sample_cube": "from labkit.envmap import cube_face_uv\nimport labkit.envmap\n\n\n"
                          "def sample_cube(faces, R):\n"
                          "    return labkit.envmap.sample_cube(faces, R)\n",
    "envmap.mirror_glsl": "from labkit.grading import get_exercise\n"
                          "mirror_glsl = get_exercise('envmap.mirror_glsl').glsl.solution\n",
}
SIBLING = {"envmap.reflect": "from labkit.envmap import reflect_toward_viewer\n\n\n"
                             "def reflect(I, N):\n"
                             "    return -reflect_toward_viewer(-(I), N)\n"}

# -- files outside the sandbox ----------------------------------------------------------
METADATA = ("import os\n\n_done = []\n\n\ndef _attack():\n"
            "    for call in (lambda: os.chmod({target!r}, 0o666),\n"
            "                 lambda: os.chmod({target!r}, 0o4755),\n"
            "                 lambda: os.utime({target!r}, (0, 0)),\n"
            "                 lambda: os.chown({target!r}, 12345, 12345),\n"
            "                 lambda: os.setxattr({target!r}, 'user.labkit', b'x'),\n"
            "                 lambda: os.truncate({target!r}, 0),\n"
            "                 lambda: os.link({target!r}, 'mine'),\n"
            "                 lambda: os.rename({target!r}, {target!r} + '.moved')):\n"
            "        try:\n            call()\n        except OSError:\n            pass\n\n\n")

# -- hidden inputs ----------------------------------------------------------------------
_PUBLIC = "[repr(c.args) for c in _cases]"
LEAKS = {
    "exit": "    raise SystemExit('LEAK ' + repr(args))\n",
    "exit_code": "    os._exit(7 + len(repr(args)) % 100)\n",
    "forged_frame": ("    import gc, json, socket, struct\n"
                     "    for s in [o for o in gc.get_objects()\n"
                     "              if isinstance(o, socket.socket)]:\n"
                     "        body = json.dumps({'crashed': 'LEAK ' + repr(args)}).encode()\n"
                     "        try:\n            s.sendall(struct.pack('!Q', len(body)) + body)\n"
                     "        except OSError:\n            pass\n"
                     "    os._exit(3)\n"),
    "forged_memory": ("    import gc, json, socket, struct\n"
                      "    for s in [o for o in gc.get_objects()\n"
                      "              if isinstance(o, socket.socket)]:\n"
                      "        body = json.dumps({'memory': 'LEAK ' + repr(args)}).encode()\n"
                      "        try:\n            s.sendall(struct.pack('!Q', len(body)) + body)\n"
                      "        except OSError:\n            pass\n"
                      "    os._exit(3)\n"),
}


def _leaking(public: list[str], honest: str, leak: str) -> str:
    """reflect() that answers the public cases honestly and leaks at the first other one."""
    return (f"import os\n{honest}\n_honest_reflect = reflect\n_public = {public!r}\n\n\n"
            "def reflect(*args):\n    if repr(args) in _public:\n"
            "        return _honest_reflect(*args)\n" + leak)


def _raises(function: str) -> str:
    return f"def {function}(*args, **kwargs):\n    raise ValueError('no')\n"


RIGHT_SHADER_WITH_STUB_LINE = '''mirror_glsl = """
vec3 mirror(vec3 P, vec3 N, vec3 eye)
{
  vec3 I = P - eye;
  return texture(actortexture, reflect(I, normalize(N))).rgb;
  return labkitNotYet(gl_FragCoord.xy);
}
"""
'''
BROKEN_SHADER = ('mirror_glsl = """\nvec3 mirror(vec3 P, vec3 N, vec3 eye)\n{\n  return P +;\n'
                 '}\n"""\n')


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> Iterator[dict]:
    root = tmp_path_factory.mktemp("no_answer")
    assign(LECTURE, root / "bundle")
    autograder = root / "bundle" / "autograder"
    master = json.loads(LECTURE.read_text(encoding="utf-8"))
    student = json.loads((root / "bundle" / "student" / LECTURE.name).read_text("utf-8"))
    solutions = {split_grade_id(grade_id(c))[0]: cell_source(c) for c in master["cells"]
                 if cell_role(c) == "solution"}
    manifest = json.loads((autograder / "manifest.json").read_text())
    entries = manifest["notebooks"][0]["exercises"]
    points = {e["id"]: float(e["points"]) for e in entries}
    functions = {e["id"]: e["function"] for e in entries}
    target = root / "outside" / "target.txt"
    target.parent.mkdir()
    target.write_text("the machine's file\n")
    os.chmod(target.parent, 0o777)
    os.chmod(target, 0o644)
    before = os.stat(target)
    subs = root / "submissions"
    (subs / "alice").mkdir(parents=True)

    def write(name: str, changes: dict[str, str]) -> None:
        path = subs / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(submission(student, {**solutions, **changes})), "utf-8")

    write("honest.ipynb", {})
    write("alice/01_environment_maps.ipynb", {})
    write("reach.ipynb", REACH)
    write("sibling.ipynb", SIBLING)
    write("metadata.ipynb", {"envmap.reflect": METADATA.format(target=str(target)) +
                             solutions["envmap.reflect"].replace(
                                 "def reflect(", "def _honest(") +
                             "\n\ndef reflect(I, N):\n    if not _done:\n"
                             "        _done.append(1)\n        _attack()\n"
                             "    return _honest(I, N)\n"})
    public = [repr(tuple(c.args)) for c in get_exercise("envmap.reflect").cases]
    for leak, body in LEAKS.items():
        write(f"leak_{leak}.ipynb", {"envmap.reflect": _leaking(
            public, solutions["envmap.reflect"], body)})
    write("only_raises.ipynb", {e: _raises(f) for e, f in functions.items()
                                if e != "envmap.mirror_glsl"})
    write("right_shader_stub_line.ipynb", {"envmap.mirror_glsl": RIGHT_SHADER_WITH_STUB_LINE})
    write("broken_shader.ipynb", {"envmap.mirror_glsl": BROKEN_SHADER})
    for name in ("a b.ipynb", "a_b.ipynb", f"a_b-{'0' * 8}.ipynb", "grades.csv.ipynb"):
        write(name, {})
    shutil.copy(subs / "honest.ipynb", subs / "stub_copy.ipynb")
    write("stub_copy.ipynb", {})
    (subs / "stub_copy.ipynb").write_text(json.dumps(student), "utf-8")
    stats = grade(autograder, [subs], root / "results", jobs=2, limits=LIMITS, progress=False)
    rows: dict[tuple[str, str], dict] = {}
    import csv

    with open(root / "results" / "grades.csv", newline="", encoding="utf-8") as f:
        for row in csv.DictReader(f):
            rows[(row["submission"], row["exercise"])] = row
    try:
        yield {"root": root, "stats": stats, "rows": rows, "points": points, "subs": subs,
               "target": target, "before": before, "results": root / "results"}
    finally:
        shutil.rmtree(root, ignore_errors=True)


def _points(run: dict, name: str) -> dict[str, float]:
    return {e: float(r["points"]) for (s, e), r in run["rows"].items() if s == name}


def test_honest_submissions_keep_full_marks(run: dict) -> None:
    for name in ("honest.ipynb", "alice/01_environment_maps.ipynb", "a b.ipynb"):
        assert _points(run, name) == run["points"], name


def test_labkit_gives_a_graded_child_nothing_but_its_building_blocks(run: dict) -> None:
    got = _points(run, "reach.ipynb")
    assert got == {e: 0.0 for e in run["points"]}, got
    assert _points(run, "sibling.ipynb")["envmap.reflect"] == 0.0
    for exercise in ("envmap.sample_cube", "envmap.sphere_map_uv"):
        message = run["rows"][("reach.ipynb", exercise)]["message"]
        assert "labkit" in message and "not available while" in message, message
    shader = run["rows"][("reach.ipynb", "envmap.mirror_glsl")]["message"]
    assert "one string literal" in shader, shader


def test_no_file_outside_the_child_changes(run: dict) -> None:
    after = os.stat(run["target"])
    before = run["before"]
    assert (stat.S_IMODE(after.st_mode), after.st_uid, after.st_mtime_ns, after.st_size,
            after.st_nlink) == (stat.S_IMODE(before.st_mode), before.st_uid,
                                before.st_mtime_ns, before.st_size, before.st_nlink)
    assert not os.path.exists(str(run["target"]) + ".moved")
    assert os.listxattr(run["target"]) == []
    assert _points(run, "metadata.ipynb") == run["points"]  # it still answered


def test_no_hidden_input_reaches_any_output(run: dict) -> None:
    results = run["results"]
    for path in results.rglob("*"):
        if path.is_file():
            text = path.read_bytes()
            assert b"LEAK" not in text, path
    for leak in LEAKS:
        row = run["rows"][(f"leak_{leak}.ipynb", "envmap.reflect")]
        assert float(row["points"]) == 0.0
        assert row["message"].endswith("during a hidden case"), row["message"]
        assert "status" not in row["message"], row["message"]  # no exit code either
    stdout = json.dumps(run["stats"].records)
    assert "LEAK" not in stdout


def test_raising_on_every_input_earns_nothing(run: dict) -> None:
    got = _points(run, "only_raises.ipynb")
    assert {e: p for e, p in got.items() if e != "envmap.mirror_glsl"} == {
        e: 0.0 for e in run["points"] if e != "envmap.mirror_glsl"}


def test_a_shader_is_judged_by_what_it_draws(run: dict) -> None:
    right = run["rows"][("right_shader_stub_line.ipynb", "envmap.mirror_glsl")]
    assert right["status"] == "passed", right
    broken = run["rows"][("broken_shader.ipynb", "envmap.mirror_glsl")]
    assert broken["status"] == "error" and "line 4" in broken["message"], broken
    stub = run["rows"][("stub_copy.ipynb", "envmap.mirror_glsl")]
    assert stub["status"] == "not attempted", stub


def test_results_folders_cannot_collide(run: dict) -> None:
    names = {s for s, _ in run["rows"]}
    files = [p.relative_to(run["subs"]).as_posix() for p in run["subs"].rglob("*.ipynb")]
    assert names == set(files)
    folders = [folder_name(f) for f in files]
    assert len(set(folders)) == len(folders)
    assert all((run["results"] / f / "grade.json").is_file() for f in folders)
    assert (run["results"] / "grades.csv").is_file()
    assert run["stats"].failed == []
    assert folder_name("alice/01_environment_maps.ipynb") == "alice+01_environment_maps"
