"""The course website in a real browser: ``docs/build.py`` builds it once into a temporary
folder (the student copies executed, the gallery, the API reference), a server on
127.0.0.1 serves it, and Debian's Chromium opens every page. Every page loads with no
console error and no request to another host, every picture loads and is not blank,
every internal link resolves (its anchor too), MathJax typesets the math, the search
finds "cube map", and no solution or hidden test of a master notebook is on any page.
The index and a lecture are also opened from disk (``file://``), as a reader who
downloaded the site would. Screenshots go to ``tests/_artifacts/site/``.

``LABKIT_SITE=build/site`` tests a site built before instead (by ``bash .ci/site``, or
``python docs/build.py SITE``, which leaves its sources in ``SITE-work/``). Outside CI a
missing Chromium, playwright or Sphinx skips these tests with the reason; in CI it fails
them.
"""

from __future__ import annotations

import base64
import functools
import html
import http.server
import io
import json
import os
import re
import subprocess
import sys
import threading
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import unquote, urldefrag, urlparse

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "browser"))
import e2e_servers as servers

pytestmark = [pytest.mark.browser, pytest.mark.slow]

REPO = servers.REPO
ARTIFACTS = servers.ARTIFACTS / "site"
BUILD_TIMEOUT_S = 1200
_IN_CI = os.environ.get("CI", "").strip().lower() in ("1", "true", "yes")


@dataclass
class Site:
    """A built site: its folder, the Sphinx sources it was built from, the build's log."""

    root: Path
    src: Path
    log: str

    def pages(self) -> list[Path]:
        return sorted(p for p in self.root.rglob("*.html")
                      if not p.relative_to(self.root).parts[0].startswith("_"))


@dataclass
class Visit:
    """What one page did in the browser."""

    problems: list[str] = field(default_factory=list)
    images: list[dict] = field(default_factory=list)
    links: list[str] = field(default_factory=list)
    ids: set[str] = field(default_factory=set)
    cards: list[str] = field(default_factory=list)
    math: tuple[int, int, int] = (0, 0, 0)


@pytest.fixture(scope="module")
def chromium_path() -> str:
    return servers.require_chromium()


@pytest.fixture(scope="module")
def site(chromium_path: str, tmp_path_factory: pytest.TempPathFactory) -> Site:
    """The site, built by ``docs/build.py`` (what ``bash .ci/site`` runs)."""
    try:
        import myst_nb  # noqa: F401
        import pydata_sphinx_theme  # noqa: F401
        import sphinx  # noqa: F401
    except ImportError as exc:
        reason = f"the site's tools are not installed ({exc}): pip install -e '.[docs]'"
        if _IN_CI:
            pytest.fail(f"CI builds the site: {reason}")
        pytest.skip(reason)
    given = os.environ.get("LABKIT_SITE")
    if given:  # a site built before, with its sources beside it in SITE-work/
        root = Path(given).resolve()
        work = root.with_name(root.name + "-work")
        assert (root / "index.html").is_file() and (work / "src").is_dir(), (
            f"LABKIT_SITE={given} must be a site built by 'python docs/build.py {given}', "
            f"with its sources in {work}/src")
        return Site(root, work / "src", "")
    root = tmp_path_factory.mktemp("site") / "site"
    done = subprocess.run([sys.executable, str(REPO / "docs" / "build.py"), str(root)],
                          capture_output=True, text=True,
                          timeout=BUILD_TIMEOUT_S, cwd=REPO)
    log = done.stdout + done.stderr
    assert done.returncode == 0, f"docs/build.py failed ({done.returncode}):\n{log[-6000:]}"
    assert (root / "index.html").is_file(), log
    return Site(root, root.with_name("site-work") / "src", log)


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format: str, *args: object) -> None:
        pass


@pytest.fixture(scope="module")
def server(site: Site) -> Iterator[str]:
    """The site over HTTP on 127.0.0.1 (a free port); yields its base URL."""
    handler = functools.partial(_Quiet, directory=str(site.root))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{httpd.server_address[1]}/"
    finally:
        httpd.shutdown()
        httpd.server_close()
        thread.join(timeout=10)


@pytest.fixture(scope="module")
def browser(chromium_path: str) -> Iterator[object]:
    with servers.chromium(chromium_path, ARTIFACTS) as context:
        yield context


def _local(url: str, base: str) -> bool:
    return url.startswith((base, "file://", "data:", "blob:", "about:blank"))


_VISIT_JS = """() => ({
    images: [...document.images].map(i => ({src: i.currentSrc || i.src,
        complete: i.complete, width: i.naturalWidth, height: i.naturalHeight})),
    links: [...document.querySelectorAll('a[href]')].map(a => a.href),
    ids: [...document.querySelectorAll('[id]')].map(e => e.id),
    cards: [...document.querySelectorAll('.sd-card a[href]')].map(a => a.href),
    // Sphinx marks math "math notranslate"; MathJax 2 leaves its TeX in a script there
    math: [document.querySelectorAll('.math.notranslate').length,
           [...document.querySelectorAll('.math.notranslate')].filter(
               e => e.querySelector('script[type^="math/tex"]')).length,
           document.querySelectorAll('.MathJax_Error, .merror, .noError').length],
})"""


class Visitor:
    """One browser tab that opens pages in turn and says what each did."""

    def __init__(self, context: object, base: str) -> None:
        self.base, self.seen = base, Visit()
        self.page = page = context.new_page()
        page.on("console", lambda m: self.seen.problems.append(
            f"console {m.type}: {m.text}") if m.type == "error" else None)
        page.on("pageerror", lambda exc: self.seen.problems.append(f"page error: {exc}"))
        page.on("requestfailed", lambda r: self.seen.problems.append(
            f"request failed: {r.url} ({r.failure})"))
        page.on("request", lambda r: None if _local(r.url, self.base) else
                self.seen.problems.append(f"request to another host: {r.url}"))
        page.on("response", lambda r: self.seen.problems.append(
            f"HTTP {r.status}: {r.url}") if r.status >= 400 else None)

    def visit(self, url: str) -> Visit:
        """Open `url`, let MathJax finish, and gather what the page loaded and links to."""
        self.seen = seen = Visit()
        page = self.page
        page.goto(url, wait_until="load")
        if page.locator(".math.notranslate").count():
            page.wait_for_function("() => window.MathJax && MathJax.Hub && MathJax.isReady",
                                   timeout=30_000)
            page.evaluate("() => new Promise(done => MathJax.Hub.Queue(done))")
        found = page.evaluate(_VISIT_JS)
        seen.images, seen.links = found["images"], found["links"]
        seen.ids, seen.math = set(found["ids"]), tuple(found["math"])
        seen.cards = found["cards"]
        return seen

    def close(self) -> None:
        self.page.close()


def _image_bytes(src: str, base: str, root: Path) -> bytes:
    if src.startswith("data:"):
        header, _, payload = src.partition(",")
        return base64.b64decode(payload) if header.endswith(";base64") else payload.encode()
    return _target_file(src, base, root).read_bytes()


def _target_file(url: str, base: str, root: Path) -> Path:
    path = root / unquote(urlparse(url).path).lstrip("/") if url.startswith(base) else \
        Path(unquote(urlparse(url).path))
    return path / "index.html" if path.is_dir() else path


def _blank(data: bytes) -> bool:
    from PIL import Image

    if data.lstrip()[:5] in (b"<svg ", b"<?xml"):  # the logo: drawn shapes, no pixels
        return b"<polygon" not in data and b"<path" not in data

    pixels = np.asarray(Image.open(io.BytesIO(data)).convert("RGBA"))
    return bool((pixels == pixels[0, 0]).all())


@pytest.fixture(scope="module")
def visits(site: Site, server: str, browser: object) -> dict[str, Visit]:
    """Every page of the site, visited once over HTTP: {url: Visit}."""
    found, visitor = {}, Visitor(browser, server)
    try:
        for path in site.pages():
            url = server + path.relative_to(site.root).as_posix()
            found[url] = visitor.visit(url)
    finally:
        visitor.close()
    return found


def test_every_page_loads_with_its_pictures_and_nothing_from_another_host(
        site: Site, server: str, visits: dict[str, Visit]) -> None:
    assert len(visits) > 40, sorted(visits)  # the lectures, the guides, the API pages
    problems = [f"{url}: {p}" for url, seen in visits.items() for p in seen.problems]
    assert not problems, "\n".join(problems[:40])
    broken, blank, checked = [], [], {}
    for url, seen in visits.items():
        for image in seen.images:
            src = image["src"]
            if not (image["complete"] and image["width"] > 0 and image["height"] > 0):
                broken.append(f"{url}: {src[:100]}")
            elif src not in checked:
                checked[src] = _blank(_image_bytes(src, server, site.root))
                if checked[src]:
                    blank.append(f"{url}: {src[:100]}")
    assert not broken, "images that did not load:\n" + "\n".join(broken)
    assert not blank, "images of one colour:\n" + "\n".join(blank)
    # the gallery's 33 figures and the lectures' outputs, at the least
    assert len(checked) > 60, len(checked)


def test_every_internal_link_resolves(site: Site, server: str,
                                      visits: dict[str, Visit]) -> None:
    missing, internal = [], 0
    for url, seen in visits.items():
        for link in seen.links:
            if not link.startswith(server):
                continue
            internal += 1
            target, fragment = urldefrag(link)
            path = _target_file(target, server, site.root)
            if not path.is_file():
                missing.append(f"{url} → {link} (no file {path})")
                continue
            if fragment and path.suffix == ".html":
                page_url = server + path.relative_to(site.root).as_posix()
                ids = visits[page_url].ids if page_url in visits else set(
                    re.findall(r'\bid="([^"]+)"', path.read_text()))
                if unquote(fragment) not in ids:
                    missing.append(f"{url} → {link} (no element #{fragment})")
    assert internal > 500, internal
    assert not missing, "\n".join(missing[:40])


def test_math_is_typeset(visits: dict[str, Visit]) -> None:
    with_math = {url: seen.math for url, seen in visits.items() if seen.math[0]}
    lectures = [url for url in with_math if "/lectures/" in url]
    assert len(lectures) >= 5, sorted(with_math)
    for url, (marked, typeset, errors) in with_math.items():
        assert typeset == marked and errors == 0, (url, marked, typeset, errors)


def test_site_opens_from_disk(site: Site, browser: object) -> None:
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    for relative, name in (("index.html", "index"),
                           ("lectures/01_environment_maps.html", "lecture-01"),
                           ("gallery.html", "gallery")):
        url = (site.root / relative).as_uri()
        visitor = Visitor(browser, "file://")
        try:
            seen = visitor.visit(url)
            visitor.page.screenshot(path=str(ARTIFACTS / f"{name}.png"))
        finally:
            visitor.close()
        assert not seen.problems, (url, seen.problems)
        assert seen.images and all(i["complete"] and i["width"] > 0 for i in seen.images), url


def test_search_finds_cube_map(server: str, browser: object) -> None:
    page = browser.new_page()
    problems: list[str] = []
    page.on("console", lambda m: problems.append(m.text) if m.type == "error" else None)
    try:
        page.goto(server + "search.html?q=cube+map")
        page.wait_for_function("""() => [...document.querySelectorAll('ul.search li a')]
            .some(a => a.href.includes('lectures/01_environment_maps.html'))""",
                               timeout=60_000)
        hits = page.eval_on_selector_all("ul.search li a", "els => els.map(a => a.href)")
        page.screenshot(path=str(ARTIFACTS / "search.png"))
    finally:
        page.close()
    assert any("lectures/01_environment_maps.html" in hit for hit in hits), hits
    assert not problems, problems


def _notebook_pictures(notebook: dict) -> int:
    """How many pictures a notebook's outputs carry (images, and <img> in HTML)."""
    count = 0
    for cell in notebook["cells"]:
        for output in cell.get("outputs", ()):
            data = output.get("data", {})
            if any(key.startswith("image/") for key in data):
                count += 1
            elif "text/html" in data:
                count += "".join(data["text/html"]).count("<img")
    return count


def test_lectures_show_every_picture_and_the_gallery_links_to_them(
        site: Site, server: str, visits: dict[str, Visit]) -> None:
    lectures = sorted((site.src / "lectures").glob("[0-9][0-9]_*.ipynb"))
    masters = sorted(p.name for p in (REPO / "notebooks").glob("[0-9][0-9]_*.ipynb"))
    assert [p.name for p in lectures] == masters
    index = visits[server + "lectures/index.html"]
    for notebook in lectures:
        url = f"{server}lectures/{notebook.stem}.html"
        assert url in index.links, f"the lectures' page does not link to {notebook.stem}"
        wanted = _notebook_pictures(json.loads(notebook.read_text()))
        shown = [i for i in visits[url].images if "/_images/" in i["src"]
                 or i["src"].startswith("data:")]
        assert wanted > 0 and len(shown) >= wanted, (notebook.name, wanted, len(shown))
    gallery = visits[server + "gallery.html"]
    figures = sorted(p.name for p in (site.src / "gallery").glob("*.png"))
    assert len(figures) >= 30, figures
    shown = {Path(urlparse(i["src"]).path).name for i in gallery.images}
    assert set(figures) <= shown, set(figures) - shown
    # every figure's card links to a lecture, and every lecture has figures
    assert len(gallery.cards) == len(figures), (len(gallery.cards), len(figures))
    assert set(gallery.cards) == {f"{server}lectures/{p.stem}.html" for p in lectures}


def test_feedback_page_shows_the_frames_of_a_wrong_shader(server: str,
                                                          visits: dict[str, Visit]) -> None:
    feedback = visits[server + "feedback.html"]
    frames = [i for i in feedback.images if i["src"].startswith("data:image/png")]
    # each case of the shader exercise: your frame, the reference, the difference
    assert len(frames) >= 3, feedback.images
    assert server + "feedback.html" in visits[server + "lectures/index.html"].links


def test_api_reference_documents_the_public_names(server: str,
                                                  visits: dict[str, Visit]) -> None:
    import labkit.envmap
    import labkit.grading

    index = visits[server + "api/index.html"]
    for module in ("labkit", "labkit.envmap", "labkit.render", "labkit.widgets",
                   "labkit.grading"):
        assert f"{server}api/{module}.html" in index.links, module
    envmap = visits[server + "api/labkit.envmap.html"]
    assert {f"labkit.envmap.{name}" for name in labkit.envmap.__all__} <= envmap.ids
    top = visits[server + "api/labkit.html"]
    assert "labkit.check" in top.ids and "labkit.solution_or_reference" in top.ids
    grading = visits[server + "api/labkit.grading.html"]
    assert "labkit.grading.Exercise" in grading.ids  # not re-exported by labkit itself


def _public_text() -> str:
    """The repository's Markdown (its guides, which the site includes), whitespace
    normalised: a line a guide shows is public, wherever else it occurs."""
    skip = {".venv", "build", "node_modules", ".git"}
    texts = [path.read_text(errors="replace") for path in sorted(REPO.rglob("*.md"))
             if not skip & set(path.relative_to(REPO).parts)]
    return " ".join(" ".join(texts).split())


def _secret_lines(master: Path, student_text: str) -> set[str]:
    """Lines of a master notebook's solutions and hidden tests that neither its student
    copy nor the repository's guides have (so that finding one on the site means it
    leaked)."""
    regions = re.compile(r"### BEGIN (SOLUTION|HIDDEN TESTS)\n(.*?)### END \1", re.DOTALL)
    public = _public_text()
    secret = set()
    for cell in json.loads(master.read_text())["cells"]:
        for _, body in regions.findall("".join(cell["source"])):
            for line in body.splitlines():
                line = " ".join(line.split())
                if line.startswith("labkit.check("):  # names the exercise; its cases follow
                    continue
                if len(line) >= 12 and line not in student_text and line not in public:
                    secret.add(line)
    return secret


def _page_text(path: Path) -> str:
    text = re.sub(r"<[^>]+>", "", path.read_text())
    return " ".join(html.unescape(text).split())


def test_no_solution_or_hidden_test_is_on_the_site(site: Site) -> None:
    texts = {path: _page_text(path) for path in site.pages()}
    texts[site.root / "searchindex.js"] = (site.root / "searchindex.js").read_text()
    leaked, checked = [], 0
    for student in sorted((site.src / "lectures").glob("[0-9][0-9]_*.ipynb")):
        student_text = " ".join("".join(
            "".join(c["source"]) + "\n" for c in json.loads(student.read_text())["cells"]
        ).split())
        for line in _secret_lines(REPO / "notebooks" / student.name, student_text):
            checked += 1
            leaked += [f"{path.name}: {line}" for path, text in texts.items() if line in text]
    assert checked > 50, checked  # the masters' solutions and hidden cases were read
    assert not leaked, "\n".join(leaked[:20])
