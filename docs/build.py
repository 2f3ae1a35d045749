"""Build the course website: ``python docs/build.py [OUT]`` (``bash .ci/site`` runs it).

The site is Sphinx with myst-nb (the lectures), the PyData theme and numpydoc (the API);
``docs/about.md`` says why. This script lays out Sphinx's source folder in
``OUT-work/src/`` and runs ``sphinx-build`` on it, writing the site to ``OUT``
(default ``build/site/``, its sources in ``build/site-work/src/``):

1. The lectures: ``labkit assign`` writes the student copies, so no solution cell and no
   hidden test ever reaches the site. Each copy is executed top to bottom, as a student's
   first run is, where every demo cell that needs an exercise goes through
   ``labkit.solution_or_reference`` and so shows labkit's reference at work. A shader
   exercise left as its stub would draw its "not yet" stripes; for the site a first
   cell, executed but not published, has ``labkit.shader_scene`` run labkit's reference
   shader instead (its source is not shown, only its picture), after the stub went
   through what a student's run does with it (its check, its first frame; their words
   are not printed). This execution follows nbmake's rule (300 s a cell, an error stops
   the build unless its cell is tagged ``raises-exception``), so it is also CI's check
   that every student copy runs top to bottom (``.ci/test``). A live view's output keeps
   the still frame it carries beside the widget; the widget itself, which needs a
   kernel, is dropped.
   ``feedback.ipynb``, the site's own page of what a wrong answer gets, is executed
   alike.
2. The gallery: every lecture's key figures (``labkit gallery``), each linking to its
   lecture.
3. The API reference: one page per package (the names its ``__all__`` lists), then one
   per other public module for the names no package re-exports, rendered by autodoc
   and numpydoc from the docstrings.
4. The guides, included from the repository's README files (one source for both).
5. MathJax, copied from the ``jupyter-server-mathjax`` package into the site, so that no
   page loads anything from another host.

Sphinx runs with warnings as errors: a docstring that does not parse, a broken
reference in a guide or a notebook that fails to execute stops the build with the
reason. A public name with no docstring is not a warning (its entry shows the
signature alone).
"""

from __future__ import annotations

import argparse
import importlib
import inspect
import json
import pkgutil
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[1]
DOCS = REPO / "docs"
NOTEBOOKS = REPO / "notebooks"
_LEVEL = re.compile(r"\b(WARNING|ERROR|CRITICAL|SEVERE):")

#: The packages a notebook imports from, in the order the API reference lists them.
PACKAGES = ("labkit", "labkit.basics", "labkit.envmap", "labkit.bumpmap", "labkit.blending",
            "labkit.imaging", "labkit.fractals", "labkit.widgets", "labkit.render",
            "labkit.render.basics", "labkit.render.envmap", "labkit.render.bumpmap",
            "labkit.render.blending", "labkit.render.imaging", "labkit.render.fractals",
            "labkit.grading")

#: The README files the guides include, copied into the source folder under _repo/.
INCLUDED = ("README.md", "CONTRIBUTING.md", "labkit/README.md", "labkit/render/README.md",
            "notebooks/README.md", "labkit/grading/autograde/README.md")

#: From jupyter-server-mathjax's MathJax 2: its one combined configuration (TeX in,
#: HTML-CSS out, with the menus) and the STIX web fonts it draws with. Left out: the
#: translations of the menus, the speech rules of the accessibility explorer, and the
#: SVG output's fonts (2.9 MB; conf.py hides the menu's choice of renderer).
MATHJAX_SKIP = ("localization", "extensions/a11y/mathmaps", "jax/output/SVG")

#: Run first in every lecture, and removed before the page is made (see the module doc).
PRELUDE = '''\
def _labkit_site():
    import contextlib
    import io

    import labkit.grading
    from labkit.grading.shader_exercise import is_stub
    from labkit.grading.registry import get_exercise

    checked = labkit.grading.shader_scene

    def shader_scene(exercise_id, source):
        exercise = get_exercise(exercise_id)
        if exercise.glsl is None or not is_stub(source):
            return checked(exercise_id, source)
        # First what a student's first run does with the stub (its check, then the
        # view's first frame of the stripes), its words kept off the page, so that this
        # execution is also the student copy's run-all check; then the reference.
        with contextlib.redirect_stdout(io.StringIO()), \
                contextlib.redirect_stderr(io.StringIO()):
            stub = checked(exercise_id, source)
            try:
                stub.render()
            finally:
                stub.close()
        print(f"labkit: {exercise_id} is not written yet, so this view runs labkit's "
              "reference shader.")
        return exercise.glsl.scene(exercise.glsl.solution)

    labkit.grading.shader_scene = shader_scene


_labkit_site()
del _labkit_site
'''

WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"


class SiteError(RuntimeError):
    """The site cannot be built; the message says which input and why."""


def log(message: str) -> None:
    """Print one line of the build's log, ``site: <message>``.

    ``benchmarks/bench_site.py`` reads its rows from these lines.
    """
    print(f"site: {message}", flush=True)


# --- the lectures ------------------------------------------------------------------------


@dataclass
class Lecture:
    """One executed lecture, for the lectures' page and the gallery.

    It holds the lecture's file name, its title (the first heading) and how long its
    execution took.
    """

    name: str
    title: str
    seconds: float

    @property
    def doc(self) -> str:
        """The lecture's Sphinx document name, ``lectures/<stem>``."""
        return f"lectures/{Path(self.name).stem}"

    @property
    def number(self) -> str:
        """The lecture's two-digit number, as the gallery's figures name their lecture."""
        return self.name[:2]


def student_copies(into: Path) -> list[Path]:
    """Run ``labkit assign notebooks INTO`` and return the student copies it wrote.

    One copy per lecture (``INTO/<lecture>/student/<lecture>.ipynb``), in the lectures'
    order; a copy missing or left over stops the build.
    """
    done = subprocess.run([sys.executable, "-m", "labkit", "assign", "--quiet",
                           str(NOTEBOOKS), str(into)], capture_output=True, text=True)
    if done.returncode != 0:
        raise SiteError(f"labkit assign failed (exit {done.returncode}):\n{done.stdout}"
                        f"{done.stderr}")
    copies = sorted(into.glob("*/student/[0-9][0-9]_*.ipynb"), key=lambda p: p.name)
    masters = sorted(p.name for p in NOTEBOOKS.glob("[0-9][0-9]_*.ipynb"))
    if [p.name for p in copies] != masters:
        raise SiteError(f"labkit assign wrote student copies {[p.name for p in copies]} "
                        f"into {into}/<lecture>/student/; the masters are {masters}")
    return copies


def keep_stills(notebook: Any, name: str) -> None:
    """Drop each output's widget view, which needs a kernel, keeping its still picture.

    A widget output with no picture beside it would leave only its text form
    ("VBox(...)") on the page, so it stops the build instead.
    """
    for index, cell in enumerate(notebook.cells):
        for output in cell.get("outputs", ()):
            data = output.get("data", {})
            if WIDGET_VIEW not in data:
                continue
            if not any(key.startswith("image/") for key in data):
                raise SiteError(f"{name}, cell {index}: a widget output carries no still "
                                f"picture (it has {sorted(data)}); a page would show only "
                                f"{data.get('text/plain', '')!r}")
            del data[WIDGET_VIEW]


def title_of(notebook: Any, name: str) -> str:
    """Return the notebook's first level-1 heading, its page title; stop the build without one."""
    for cell in notebook.cells:
        if cell.cell_type == "markdown":
            for line in cell.source.splitlines():
                if line.startswith("# "):
                    return line[2:].strip()
    raise SiteError(f"{name} has no level-1 heading ('# ...') to be its page title")


def execute(path: Path, into: Path, *, timeout: float) -> tuple[Any, float]:
    """Execute the notebook `path` in its folder (as nbmake does), the prelude first.

    The notebook is written with its outputs (the prelude removed, the stills kept) to
    `into`; returns the notebook and the seconds it took.
    """
    import nbformat
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError

    notebook = nbformat.read(path, as_version=4)
    notebook.cells.insert(0, nbformat.v4.new_code_cell(PRELUDE))
    client = NotebookClient(notebook, timeout=timeout, kernel_name="python3",
                            store_widget_state=False,
                            resources={"metadata": {"path": str(path.parent)}})
    start = time.perf_counter()
    try:
        client.execute()
    except CellExecutionError as exc:
        raise SiteError(f"{path.name}: a cell failed while the site executed it:\n"
                        f"{exc}") from None
    except TimeoutError as exc:
        raise SiteError(f"{path.name}: a cell ran past {timeout:.0f} s ({exc})") from None
    seconds = time.perf_counter() - start
    del notebook.cells[0]
    keep_stills(notebook, path.name)
    into.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(notebook, into)
    log(f"executed {path.name} in {seconds:.1f} s")
    return notebook, seconds


def execute_lectures(copies: list[Path], into: Path, *, timeout: float) -> list[Lecture]:
    """Execute each student copy (in its folder) and write it into `into`."""
    lectures = []
    for path in copies:
        notebook, seconds = execute(path, into / path.name, timeout=timeout)
        lectures.append(Lecture(path.name, title_of(notebook, path.name), seconds))
    return lectures


# --- the gallery -------------------------------------------------------------------------


def gallery_page(lectures: list[Lecture], images: Path) -> str:
    """Render the gallery's figures into `images` and return the gallery page (MyST)."""
    from labkit.render.gallery import figures, render_gallery

    start = time.perf_counter()
    render_gallery(images, log=None)
    found = figures()
    log(f"rendered the gallery's {len(found)} figures in {time.perf_counter() - start:.1f} s")
    by_number = {lecture.number: lecture for lecture in lectures}
    lines = ["# Gallery", "",
             "Every lecture's key figures, as `labkit gallery` renders them headless. Each "
             "links to its lecture, where the same scenes are live views and the numbers "
             "behind them are worked out.", ""]
    for number in sorted({fig.lecture for fig in found.values()}):
        lecture = by_number.get(number)
        if lecture is None:
            raise SiteError(f"gallery figures name lecture {number!r}, which no notebook in "
                            f"{NOTEBOOKS} is")
        lines += [f"## [{lecture.title}]({lecture.doc}.ipynb)", "", "::::{grid} 1 2 2 3",
                  ":gutter: 3", ""]
        for fig in (f for f in found.values() if f.lecture == number):
            lines += [":::{grid-item-card}", f":img-top: gallery/{fig.filename}",
                      f":img-alt: {fig.description or fig.filename}",
                      f":link: {lecture.doc}", ":link-type: doc",
                      ":class-card: labkit-figure", "",
                      fig.description or fig.filename, ":::", ""]
        lines += ["::::", ""]
    return "\n".join(lines)


# --- the API reference -------------------------------------------------------------------


#: Modules the API reference leaves out: the exercises' data holds the reference
#: answers (the shader exercises' solutions among them), which the site never shows.
PRIVATE = ("labkit.grading.exercises",)


def public_modules() -> list[str]:
    """List the modules the API reference documents, the packages first.

    Then every other module none of whose dotted parts starts with an underscore, in the
    order :func:`pkgutil.walk_packages` finds them (those under :data:`PRIVATE` left out).
    """
    import labkit

    found = [info.name for info in pkgutil.walk_packages(labkit.__path__, prefix="labkit.")
             if not any(part.startswith("_") for part in info.name.split("."))
             and not any(info.name == p or info.name.startswith(p + ".") for p in PRIVATE)]
    return [*PACKAGES, *(name for name in found if name not in PACKAGES)]


def _directive(obj: Any) -> str:
    if inspect.isclass(obj):
        return "autoexception" if issubclass(obj, BaseException) else "autoclass"
    if inspect.isroutine(obj) or callable(obj):
        return "autofunction"
    return "autodata"


def _first_paragraph(module: Any, name: str) -> str:
    """Return a function's or a class's first docstring paragraph, on one line.

    A constant's docstring, if any, is a comment autodoc reads: its entry below shows it.
    """
    obj = getattr(module, name)
    if not (inspect.isclass(obj) or callable(obj)):
        return "(constant)"
    doc = inspect.getdoc(obj) or ""
    return " ".join(doc.strip().split("\n\n", 1)[0].split()) or "(no docstring yet)"


def _summary(module: Any) -> str:
    doc = inspect.getdoc(module) or ""
    first = doc.strip().split("\n\n", 1)[0].replace("\n", " ")
    return first


def api_pages(into: Path) -> list[tuple[str, int]]:
    """Write one page per module into `into`, and the index.

    Returns (module, names documented there), in order.

    A name is documented once, on the first page whose module exports it (by
    ``__all__``); a later module exporting the same object under the same name links
    to it.
    """
    into.mkdir(parents=True, exist_ok=True)
    documented: dict[str, list[tuple[str, Any]]] = {}
    written: list[tuple[str, int]] = []
    for module_name in public_modules():
        try:
            module = importlib.import_module(module_name)
        except Exception as exc:  # a module that does not import is a broken site
            raise SiteError(f"the API reference cannot import {module_name}: "
                            f"{type(exc).__name__}: {exc}") from None
        exported = [name for name in getattr(module, "__all__", ())
                    if not (name.startswith("__") and name.endswith("__"))]
        own, elsewhere = [], []
        for name in exported:
            obj = getattr(module, name)
            first = next((where for where, obj_there in documented.get(name, ())
                          if obj_there is obj), None)
            (elsewhere if first else own).append((name, first))
        if not own and module_name not in PACKAGES:
            continue
        for name, _ in own:
            documented.setdefault(name, []).append((module_name, getattr(module, name)))
        # reStructuredText, not MyST: a docstring's own headings ("Examples", underlined)
        # stay implicit targets there, where MyST would make each page's an explicit
        # label that the next page's duplicates
        title = f"``{module_name}``"
        lines = [title, "=" * len(title), "", f".. automodule:: {module_name}",
                 "", f".. currentmodule:: {module_name}", ""]
        if own:
            lines += [".. list-table::", "   :widths: 30 70", "   :class: labkit-summary", ""]
            for name, _ in own:
                lines += [f"   * - :py:obj:`{name}`", f"     - {_first_paragraph(module, name)}"]
            lines.append("")
        if elsewhere:
            links = ", ".join(f":py:obj:`{name} <{where}.{name}>`" for name, where in elsewhere)
            lines += [f"Also importable from here: {links}.", ""]
        for name, _ in own:
            directive = _directive(getattr(module, name))
            lines.append(f".. {directive}:: {name}")
            if directive in ("autoclass", "autoexception"):
                lines.append("   :members:")
            lines.append("")
        (into / f"{module_name}.rst").write_text("\n".join(lines) + "\n")
        written.append((module_name, len(own)))
    packages = [(name, count) for name, count in written if name in PACKAGES]
    others = [(name, count) for name, count in written if name not in PACKAGES]

    def table(rows: list[tuple[str, int]]) -> list[str]:
        out = ["| module | names | what it is |", "|---|---|---|"]
        for name, count in rows:
            summary = _summary(importlib.import_module(name)).replace("|", "\\|")
            out.append(f"| [`{name}`]({name}.rst) | {count} | {summary} |")
        return out

    index = ["# API reference", "",
             "Generated from the numpydoc docstrings of every public name: what each "
             "package's `__all__` lists first (the names the notebooks use), then the "
             "modules beneath them for the names no package re-exports. A name is "
             "documented once, where it is first listed.", "",
             "## The packages", "", *table(packages), "",
             "## Every other module", "", *table(others), "",
             "```{toctree}", ":hidden:", "", *(name for name, _ in written), "```", ""]
    (into / "index.md").write_text("\n".join(index))
    return written


# --- the rest ----------------------------------------------------------------------------


def copy_mathjax(into: Path) -> int:
    """Copy MathJax 2 from jupyter-server-mathjax into `into`; returns the bytes copied."""
    try:
        import jupyter_server_mathjax
    except ImportError as exc:
        raise SiteError("the site needs MathJax from the jupyter-server-mathjax package: "
                        "pip install -e '.[docs]'") from exc
    source = Path(jupyter_server_mathjax.__file__).parent / "static"
    if not (source / "MathJax.js").is_file():
        raise SiteError(f"jupyter-server-mathjax has no MathJax.js in {source}")

    def skip(folder: str, names: list[str]) -> list[str]:
        relative = Path(folder).relative_to(source)
        return [n for n in names if (relative / n).as_posix() in MATHJAX_SKIP]

    shutil.copytree(source, into, ignore=skip)
    return sum(p.stat().st_size for p in into.rglob("*") if p.is_file())


def lectures_page(lectures: list[Lecture], thumbnails: dict[str, str]) -> str:
    """Return the lectures' index page (MyST): one card per lecture, with its thumbnail."""
    lines = ["# The lectures", "",
             "Six notebooks, executed as a student's copy runs before any exercise is "
             "solved: each demo that needs an exercise shows labkit's reference at work, "
             "each check cell the feedback an untouched stub gets, and each live view the "
             "picture it opens with. To move the sliders, run the notebooks "
             "(`bash .ci/course`). What a wrong answer gets instead, pictures and all: "
             "[the feedback](../feedback.ipynb).", "",
             "::::{grid} 1 2 2 3", ":gutter: 3", ""]
    for lecture in lectures:
        lines += [":::{grid-item-card} " + lecture.title]
        if lecture.number in thumbnails:
            lines += [f":img-top: ../gallery/{thumbnails[lecture.number]}",
                      f":img-alt: a figure of {lecture.title}"]
        lines += [f":link: {Path(lecture.name).stem}", ":link-type: doc", "",
                  f"`{lecture.name}`", ":::", ""]
    lines += ["::::", "", "```{toctree}", ":hidden:", "",
              *(Path(lecture.name).stem for lecture in lectures), "```", ""]
    return "\n".join(lines)


def stage(src: Path, timeout: float, *, reuse: bool = False
          ) -> tuple[list[Lecture], list[tuple[str, int]]]:
    """Lay out Sphinx's source folder in `src`.

    With `reuse`, the lectures executed by the previous build there are kept instead of
    executed again.
    """
    kept = None
    if reuse:
        info = src / "_build_info.json"
        if not info.is_file():
            raise SiteError(f"--reuse needs an earlier build's {info}; build once without it")
        kept = Path(tempfile.mkdtemp(prefix="labkit-site-lectures-"))
        shutil.copytree(src / "lectures", kept / "lectures")
        shutil.copyfile(info, kept / info.name)
    if src.exists():
        shutil.rmtree(src)
    shutil.copytree(DOCS, src, ignore=shutil.ignore_patterns("build.py", "__pycache__"))
    for relative in INCLUDED:
        target = src / "_repo" / relative
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(REPO / relative, target)
    if kept is not None:
        shutil.copytree(kept / "lectures", src / "lectures")
        import nbformat

        times = dict(json.loads((kept / "_build_info.json").read_text())["lectures"])
        lectures = [Lecture(path.name, title_of(nbformat.read(path, as_version=4), path.name),
                            times.get(path.name, 0.0))
                    for path in sorted((src / "lectures").glob("[0-9][0-9]_*.ipynb"))]
        shutil.rmtree(kept)
        log(f"reused the {len(lectures)} lectures executed by the previous build")
    else:
        with tempfile.TemporaryDirectory(prefix="labkit-site-") as folder:
            # The grader's bundle (hidden tests) lands here too, outside the source folder.
            copies = student_copies(Path(folder) / "course")
            lectures = execute_lectures(copies, src / "lectures", timeout=timeout)
    for page in sorted(src.glob("*.ipynb")):  # the site's own notebooks (feedback.ipynb)
        execute(page, page, timeout=timeout)
    (src / "gallery.md").write_text(gallery_page(lectures, src / "gallery"))
    from labkit.render.gallery import figures

    thumbnails: dict[str, str] = {}
    for fig in figures().values():
        thumbnails.setdefault(fig.lecture, fig.filename)
    (src / "lectures" / "index.md").write_text(lectures_page(lectures, thumbnails))
    api = api_pages(src / "api")
    size = copy_mathjax(src / "_static" / "mathjax")
    log(f"copied MathJax ({size / 1e6:.1f} MB)")
    (src / "_build_info.json").write_text(json.dumps(
        {"lectures": [[lec.name, round(lec.seconds, 1)] for lec in lectures]}))
    return lectures, api


def known_warnings() -> list[re.Pattern[str]]:
    """Read the patterns of docs/known-warnings.txt (comments and blank lines skipped)."""
    lines = (DOCS / "known-warnings.txt").read_text().splitlines()
    return [re.compile(line) for line in lines if line.strip() and not line.startswith("#")]


def sphinx(work: Path, out: Path) -> None:
    """Run sphinx-build on ``work/src`` and move the site to `out`.

    Any warning not in docs/known-warnings.txt fails the build.

    Sphinx writes into ``work/html`` (myst-nb keeps copies of the outputs' pictures
    beside that folder, in ``work/jupyter_execute``), so a failed build leaves `out` as
    it was.
    """
    src, doctrees, warning_file = work / "src", work / "doctrees", work / "warnings.txt"
    html = work / "html"
    for stale in (doctrees, html, work / "jupyter_execute"):
        if stale.exists():
            shutil.rmtree(stale)
    warning_file.unlink(missing_ok=True)
    command = [sys.executable, "-m", "sphinx", "-b", "html", "-q", "-d", str(doctrees),
               "--warning-file", str(warning_file), str(src), str(html)]
    done = subprocess.run(command, stderr=subprocess.PIPE, text=True)
    text = warning_file.read_text() if warning_file.exists() else ""
    warnings = [line.replace(f"{src}/", "SRC/").replace(f"{REPO}/", "")
                for line in text.splitlines() if _LEVEL.search(line)]
    known = known_warnings()
    new = [w for w in warnings if not any(p.search(w) for p in known)]
    for pattern in known:
        if not any(pattern.search(w) for w in warnings):
            log(f"docs/known-warnings.txt: {pattern.pattern!r} matched no warning; remove it")
    if warnings and not new:
        log(f"{len(warnings)} known warnings (docs/known-warnings.txt)")
    if new:
        raise SiteError(f"sphinx-build warned {len(new)} times (each warning is an error "
                        "here; a known one belongs in docs/known-warnings.txt):\n"
                        + "\n".join(new))
    if done.returncode != 0:
        raise SiteError(f"sphinx-build failed (exit {done.returncode}):\n{done.stderr}")
    if out.exists():
        shutil.rmtree(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    shutil.move(html, out)


def folder_size(folder: Path) -> tuple[int, int]:
    """Return the number of files under `folder` and their bytes."""
    files = [p for p in folder.rglob("*") if p.is_file()]
    return len(files), sum(p.stat().st_size for p in files)


def main(argv: list[str] | None = None) -> int:
    """Build the site (``python docs/build.py [OUT]``); returns the exit status."""
    parser = argparse.ArgumentParser(prog="python docs/build.py",
                                     description="Build the course website.")
    parser.add_argument("out", nargs="?", default=str(REPO / "build" / "site"),
                        help="the folder to write the site into (default build/site)")
    parser.add_argument("--timeout", type=float, default=300.0,
                        help="seconds a notebook cell may run (default 300)")
    parser.add_argument("--work", default=None,
                        help="the folder for Sphinx's sources (src/), its caches and its "
                             "warnings (default: OUT-work beside OUT)")
    parser.add_argument("--reuse", action="store_true",
                        help="keep the lectures the previous build executed (for work on "
                             "the pages; CI never reuses)")
    args = parser.parse_args(argv)
    out = Path(args.out).resolve()
    work = Path(args.work).resolve() if args.work else out.with_name(out.name + "-work")
    start = time.perf_counter()
    try:
        stage(work / "src", args.timeout, reuse=args.reuse)
        staged = time.perf_counter()
        sphinx(work, out)
    except SiteError as exc:
        print(f"site: {exc}", file=sys.stderr)
        return 1
    files, size = folder_size(out)
    log(f"sphinx-build took {time.perf_counter() - staged:.1f} s")
    log(f"wrote {out}: {files} files, {size / 1e6:.1f} MB, in "
        f"{time.perf_counter() - start:.1f} s; open {out / 'index.html'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
