"""End-to-end harness: a Jupyter server on loopback and headless Chromium driving it.

Used by ``tests/test_browser*.py``. Everything here is bounded: servers start within a
timeout, every wait has a deadline, and servers are always terminated (their kernels
with them). Chromium is Debian's ``/usr/bin/chromium`` driven by Python playwright; a
browser is never downloaded.

Examples
--------
>>> port = free_port()
>>> 1024 < port < 65536
True
"""

from __future__ import annotations

import json
import os
import re
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

__all__ = [
    "ARTIFACTS",
    "CHROMIUM_ARGS",
    "LabPage",
    "Server",
    "chromium",
    "chromium_path",
    "free_port",
    "jupyter_lab",
    "live_view",
    "student_copies",
    "voila",
    "wait_image_change",
]

REPO = Path(__file__).resolve().parents[2]
ARTIFACTS = REPO / "tests" / "_artifacts"
# Without the background-networking flags Chromium keeps dialling Google's hosts, which
# this closed network refuses; the profile is a fresh temporary directory every time.
CHROMIUM_ARGS = (
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
)


def chromium_path() -> tuple[str | None, str]:
    """Where Chromium is and whether playwright imports: ``(path or None, reason)``."""
    wanted = os.environ.get("LABKIT_CHROMIUM")  # a path given is the only one tried
    path = (wanted if wanted and os.access(wanted, os.X_OK) else None) if wanted else (
        "/usr/bin/chromium" if os.access("/usr/bin/chromium", os.X_OK)
        else shutil.which("chromium"))
    wanted = wanted or "/usr/bin/chromium"
    if path is None:
        return None, (f"no Chromium at {wanted} (set LABKIT_CHROMIUM, or install Debian's "
                      "'chromium' package; browsers are never downloaded)")
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError as exc:
        return None, f"playwright is not importable ({exc}); pip install playwright"
    return path, ""


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on right now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


@dataclass
class Server:
    """A server process started by a test; ``url(path)`` adds the token."""

    process: subprocess.Popen
    port: int
    token: str
    log: Path
    started_s: float = 0.0
    extra: dict[str, Any] = field(default_factory=dict)

    def url(self, path: str = "/") -> str:
        sep = "&" if "?" in path else "?"
        return f"http://127.0.0.1:{self.port}{path}{sep}token={self.token}"

    def log_tail(self, lines: int = 40) -> str:
        try:
            return "\n".join(self.log.read_text(errors="replace").splitlines()[-lines:])
        except OSError:
            return "(no log)"


def _environment(home: Path) -> dict[str, str]:
    env = dict(os.environ)
    bin_dir = str(Path(sys.executable).parent)
    env["PATH"] = bin_dir + os.pathsep + env.get("PATH", "")
    for name, sub in (("JUPYTER_CONFIG_DIR", "config"), ("JUPYTER_RUNTIME_DIR", "runtime"),
                      ("IPYTHONDIR", "ipython")):
        (home / sub).mkdir(parents=True, exist_ok=True)
        env[name] = str(home / sub)
    env["JUPYTER_PLATFORM_DIRS"] = "1"
    env.pop("JUPYTER_TOKEN", None)
    return env


def _wait_ready(server: Server, probe: str, timeout: float, *, any_status: bool) -> None:
    deadline = time.monotonic() + timeout
    last = ""
    while time.monotonic() < deadline:
        if server.process.poll() is not None:
            raise RuntimeError(f"server exited with {server.process.returncode} before it was "
                               f"ready:\n{server.log_tail()}")
        try:
            with urllib.request.urlopen(server.url(probe), timeout=5) as response:
                if response.status == 200 or any_status:
                    return
        except urllib.error.HTTPError as exc:
            if any_status:  # it answers: it is up (Voilà redirects its API to a login)
                return
            last = str(exc)
        except (urllib.error.URLError, OSError) as exc:
            last = str(exc)
        time.sleep(0.25)
    raise TimeoutError(f"server not ready on port {server.port} after {timeout:.0f} s "
                       f"({last}):\n{server.log_tail()}")


def _stop(process: subprocess.Popen, grace: float = 10.0) -> None:
    """SIGTERM the server (it shuts its kernels down), then SIGKILL its process group."""
    if process.poll() is None:
        process.send_signal(signal.SIGTERM)
        try:
            process.wait(timeout=grace)
        except subprocess.TimeoutExpired:
            pass
    # The server ran in its own session: anything it left behind is in its group.
    try:
        os.killpg(process.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    try:
        process.wait(timeout=5)
    except subprocess.TimeoutExpired:
        pass


@contextmanager
def _serve(argv: Sequence[str], home: Path, port: int, token: str, probe: str,
           timeout: float, *, any_status: bool = False) -> Iterator[Server]:
    home.mkdir(parents=True, exist_ok=True)
    log = home / "server.log"
    start = time.perf_counter()
    with open(log, "wb") as out:
        process = subprocess.Popen(list(argv), stdout=out, stderr=subprocess.STDOUT,
                                   stdin=subprocess.DEVNULL, env=_environment(home),
                                   cwd=str(home), start_new_session=True)
    server = Server(process, port, token, log)
    try:
        _wait_ready(server, probe, timeout, any_status=any_status)
        server.started_s = time.perf_counter() - start
        yield server
    finally:
        _stop(process)


def _root_flag(app: str) -> list[str]:
    # CI containers run as root; Jupyter refuses root unless told it is meant.
    return [f"--{app}.allow_root=True"] if hasattr(os, "geteuid") and os.geteuid() == 0 else []


_LAB_SETTINGS = {
    # Every cell stays in the DOM, so outputs off screen can be found and read.
    "@jupyterlab/notebook-extension/tracker.jupyterlab-settings": {"windowingMode": "none"},
    # No news fetch and no update check: the network is closed.
    "@jupyterlab/apputils-extension/notification.jupyterlab-settings": {
        "fetchNews": "false", "checkForUpdates": False},
}


@contextmanager
def jupyter_lab(root: Path, home: Path, *, timeout: float = 90.0) -> Iterator[Server]:
    """Run JupyterLab on 127.0.0.1 (free port, random token) serving `root`."""
    port, token = free_port(), secrets.token_hex(16)
    settings = home / "lab-settings"
    for name, value in _LAB_SETTINGS.items():
        path = settings / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(value))
    argv = [
        sys.executable, "-m", "jupyterlab", "--no-browser",
        "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={port}", "--ServerApp.port_retries=0",
        f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={root}",
        "--LabApp.expose_app_in_browser=True", f"--LabApp.user_settings_dir={settings}",
        f"--LabApp.workspaces_dir={home / 'workspaces'}", "--LabApp.news_url=",
        "--LabApp.extension_manager=readonly",
        "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
        *_root_flag("ServerApp"),
    ]
    with _serve(argv, home, port, token, "/api/status", timeout) as server:
        server.extra["root"] = root
        yield server


@contextmanager
def voila(notebook: Path, home: Path, *, timeout: float = 90.0) -> Iterator[Server]:
    """Run Voilà on 127.0.0.1 (free port, random token) serving the one `notebook`."""
    port, token = free_port(), secrets.token_hex(16)
    argv = [
        sys.executable, "-m", "voila", str(notebook), "--no-browser",
        "--Voila.ip=127.0.0.1", f"--port={port}", "--Voila.port_retries=0",
        f"--Voila.token={token}", "--show_tracebacks=True", *_root_flag("Voila"),
    ]
    # Voilà's page runs the notebook, so readiness is probed on a static file instead.
    with _serve(argv, home, port, token, "/voila/static/", timeout, any_status=True) as server:
        yield server


@contextmanager
def chromium(path: str, artifacts: Path) -> Iterator[Any]:
    """A fresh headless Chromium context (own temporary profile); yields the context.

    Console errors of every page go to ``artifacts/console.log``.
    """
    from playwright.sync_api import sync_playwright

    artifacts.mkdir(parents=True, exist_ok=True)
    profile = tempfile.mkdtemp(prefix="labkit-chromium-")
    try:
        with open(artifacts / "console.log", "w") as console, \
                sync_playwright() as playwright:
            context = playwright.chromium.launch_persistent_context(
                profile, executable_path=path, headless=True, args=list(CHROMIUM_ARGS),
                viewport={"width": 1280, "height": 1000})
            context.set_default_timeout(30_000)
            context.on("page", lambda page: page.on(
                "console", lambda msg: console.write(f"[{msg.type}] {msg.text}\n")))
            try:
                yield context
            finally:
                context.close()
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def student_copies(notebooks: Path, out: Path, *, timeout: float = 120.0) -> tuple[Path, str]:
    """Generate student copies with ``labkit assign notebooks out``.

    Returns ``(OUT/student, a note on how they were made)``.
    """
    result = subprocess.run([sys.executable, "-m", "labkit", "assign", str(notebooks), str(out)],
                            capture_output=True, text=True, timeout=timeout)
    if result.returncode != 0:
        raise RuntimeError(f"labkit assign failed ({result.returncode}):\n{result.stdout}\n"
                           f"{result.stderr}")
    student = out / "student"  # labkit assign writes OUT/student/<name>.ipynb
    if not any(student.glob("*.ipynb")):
        raise RuntimeError(f"labkit assign wrote no notebooks under {student}:\n"
                           f"{result.stdout}")
    return student, "labkit assign"


# -- JupyterLab in the page -------------------------------------------------------------

_NOTEBOOK_JS = """() => {
  const app = window.jupyterapp;
  const w = app && app.shell.currentWidget;
  return w && w.content && w.sessionContext ? w : null;
}"""

_CELLS_JS = """() => {
  const w = window.jupyterapp.shell.currentWidget;
  return w.content.widgets.map((cell, index) => {
    const m = cell.model;
    const outputs = m.type === 'code' ? m.outputs.toJSON() : [];
    return {index, type: m.type, source: m.sharedModel.getSource(),
            count: m.type === 'code' ? m.executionCount : null,
            tags: m.getMetadata('tags') || [], nbgrader: m.getMetadata('nbgrader') || {},
            errors: outputs.filter(o => o.output_type === 'error')
                           .map(o => o.ename + ': ' + o.evalue)};
  });
}"""


class LabPage:
    """One notebook open in JupyterLab, driven through the page and JupyterLab's commands."""

    def __init__(self, page: Any, server: Server, path: str) -> None:
        self.page = page
        self.server = server
        self.path = path

    def open(self, timeout: float = 120.0) -> float:
        """Open the notebook and wait until its kernel is idle; returns the seconds taken."""
        start = time.perf_counter()
        self.page.goto(self.server.url(f"/lab/tree/{self.path}") + "&reset",
                       timeout=timeout * 1000)
        self.page.wait_for_function(
            f"""() => {{ const w = ({_NOTEBOOK_JS})();
                 return w && w.context.path === {json.dumps(self.path)} && w.context.isReady
                   && w.sessionContext.session && w.sessionContext.session.kernel
                   && w.sessionContext.session.kernel.status === 'idle'; }}""",
            timeout=timeout * 1000, polling=200)
        return time.perf_counter() - start

    def cells(self) -> list[dict]:
        return self.page.evaluate(_CELLS_JS)

    def _kernel_idle(self) -> bool:
        return self.page.evaluate(
            "() => window.jupyterapp.shell.currentWidget.sessionContext.session.kernel.status"
            " === 'idle'")

    def _run(self, command: str, index: int, timeout: float) -> None:
        self.page.evaluate(
            """([command, index]) => {
                 const w = window.jupyterapp.shell.currentWidget;
                 w.content.activeCellIndex = index;
                 w.content.deselectAll();
                 window.__labkitDone = undefined;
                 window.jupyterapp.commands.execute(command).then(
                   r => { window.__labkitDone = {ok: r}; },
                   e => { window.__labkitDone = {error: String(e)}; });
               }""", [command, index])
        self.page.wait_for_function("() => window.__labkitDone !== undefined",
                                    timeout=timeout * 1000, polling=100)
        # The command resolves when the last reply arrives; outputs may trail a little.
        deadline = time.monotonic() + 10
        while not self._kernel_idle() and time.monotonic() < deadline:
            time.sleep(0.05)

    def run_cell(self, index: int, timeout: float = 60.0) -> dict:
        """Run the cell at `index` and return its record (see :meth:`cells`)."""
        self._run("notebook:run-cell", index, timeout)
        return self.cells()[index]

    def run_all(self, timeout: float = 180.0) -> list[dict]:
        """Run every code cell top to bottom, going on past cells tagged ``raises-exception``.

        Returns the cells; raises ``AssertionError`` naming any cell that raised without
        the tag, or that never ran.
        """
        deadline = time.monotonic() + timeout
        start = 0
        while True:
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                raise TimeoutError(f"running all cells took over {timeout:.0f} s")
            self._run("notebook:run-all-below", start, remaining)
            cells = self.cells()
            pending = [c for c in cells if c["type"] == "code" and c["count"] is None
                       and c["source"].strip() and c["index"] >= start]
            if not pending:
                break
            before = [c for c in cells if c["index"] < pending[0]["index"] and c["errors"]]
            if not before or pending[0]["index"] == start:
                raise AssertionError(f"cell {pending[0]['index']} never ran; errors so far: "
                                     f"{[(c['index'], c['errors']) for c in before]}")
            start = pending[0]["index"]
        unexpected = [(c["index"], c["errors"]) for c in cells
                      if c["errors"] and "raises-exception" not in c["tags"]]
        assert not unexpected, f"cells raised without the raises-exception tag: {unexpected}"
        return cells

    def find_cell(self, grade_id: str) -> dict:
        for cell in self.cells():
            if cell["nbgrader"].get("grade_id") == grade_id:
                return cell
        raise LookupError(f"no cell with nbgrader grade_id {grade_id!r} in {self.path}")

    def set_source(self, index: int, source: str) -> None:
        """Replace the text of cell `index`, as a student typing into it would."""
        self.page.evaluate(
            """([index, source]) => window.jupyterapp.shell.currentWidget.content
                 .widgets[index].model.sharedModel.setSource(source)""", [index, source])

    def cell_locator(self, index: int) -> Any:
        return self.page.locator(".jp-Notebook .jp-Cell").nth(index)


# -- what a student sees ----------------------------------------------------------------

def _slider_label(page: Any, slider: str | None, selector: str = ".widget-slider .widget-label"
                  ) -> Any:
    if slider is None:
        return page.locator(selector)
    return page.locator(selector, has_text=re.compile("^" + re.escape(slider) + "$"))


def live_view(page: Any, slider: str | None, *, timeout: float = 60.0) -> Any:
    """The first ``.labkit-live-view`` with a slider described `slider` (None: any)."""
    view = page.locator(".labkit-live-view").filter(has=_slider_label(page, slider)).first
    view.wait_for(state="visible", timeout=timeout * 1000)
    return view


_IMAGE_JS = """(img, mode) => {
  if (!img.complete || !img.naturalWidth) return null;
  const canvas = document.createElement('canvas');
  canvas.width = img.naturalWidth; canvas.height = img.naturalHeight;
  const g = canvas.getContext('2d');
  g.drawImage(img, 0, 0);
  const data = g.getImageData(0, 0, canvas.width, canvas.height).data;
  if (mode === 'keep') { window.__labkitBefore = data; return data.length; }
  const before = window.__labkitBefore;
  if (!before || before.length !== data.length) return 1.0;
  let changed = 0;
  for (let i = 0; i < data.length; i += 4) {
    if (Math.abs(data[i] - before[i]) > 8 || Math.abs(data[i + 1] - before[i + 1]) > 8
        || Math.abs(data[i + 2] - before[i + 2]) > 8) changed++;
  }
  return changed / (data.length / 4);
}"""


def keep_image(image: Any, timeout: float = 30.0) -> None:
    """Remember the image's current pixels (waits until it has loaded)."""
    deadline = time.monotonic() + timeout
    while image.evaluate(_IMAGE_JS, "keep") is None:
        if time.monotonic() > deadline:
            raise TimeoutError("the live image never loaded")
        time.sleep(0.05)


def wait_image_change(image: Any, *, within: float, since: float,
                      min_fraction: float = 0.001) -> tuple[float, float]:
    """Poll until the image's pixels differ from :func:`keep_image`'s.

    Returns ``(seconds since `since` (a perf_counter time), fraction of pixels changed)``;
    the fraction is 0.0 if nothing changed within `within` seconds of `since`.
    """
    while True:
        value = image.evaluate(_IMAGE_JS, "compare")
        now = time.perf_counter()
        if value is not None and value >= min_fraction:
            return now - since, float(value)
        if now - since > within:
            return now - since, float(value or 0.0)
        time.sleep(0.02)


def drag_slider(view: Any, slider: str | None, to_fraction: float, steps: int = 1
                ) -> tuple[str, str, float]:
    """Drag the slider described `slider` (None: the first) to `to_fraction` of its track.

    One step (the default) is one value change. Returns ``(its description, its readout
    after the drag, the perf_counter time just before the first move of the handle)``.

    """
    box = view.locator(".widget-slider").filter(
        has=_slider_label(view.page, slider, ".widget-label")).first
    box.scroll_into_view_if_needed()
    handle = box.locator(".noUi-handle").first
    track = box.locator(".noUi-base, .noUi-target").first.bounding_box()
    grip = handle.bounding_box()
    assert track and grip, f"slider {slider!r} has no visible track"
    mouse = view.page.mouse
    x0, y = grip["x"] + grip["width"] / 2, grip["y"] + grip["height"] / 2
    x1 = track["x"] + to_fraction * track["width"]
    mouse.move(x0, y)
    mouse.down()
    moved = time.perf_counter()
    for i in range(1, steps + 1):
        mouse.move(x0 + (x1 - x0) * i / steps, y)
    mouse.up()
    return (box.locator(".widget-label").first.inner_text(),
            box.locator(".widget-readout").first.inner_text(), moved)


def slider_changes_picture(view: Any, slider: str | None, to_fraction: float,
                           artifacts: Path, *, wait: float = 5.0) -> dict[str, Any]:
    """Drag a slider of `view` and time how long its picture takes to change.

    Screenshots the view before and after into `artifacts`. Returns the figures:
    ``slider``, ``readout``, ``drag_s`` (press to release, as the page was driven),
    ``slider_to_new_pixels_s`` (from the handle's move, so it includes the drag's own
    round trips; about ``wait`` if nothing changed) and ``pixels_changed`` (a fraction).
    """
    image = view.locator("img.labkit-live-image").first
    keep_image(image)
    view.screenshot(path=str(artifacts / "view_before.png"))
    pressed = time.perf_counter()
    label, readout, moved = drag_slider(view, slider, to_fraction)
    released = time.perf_counter()
    latency, fraction = wait_image_change(image, within=wait, since=moved)
    time.sleep(0.5)  # let the last frame of the drag land before the picture is kept
    view.screenshot(path=str(artifacts / "view_after.png"))
    return {"slider": label, "readout": readout, "drag_s": released - pressed,
            "slider_to_new_pixels_s": latency, "pixels_changed": fraction}
