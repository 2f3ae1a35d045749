"""Servers started by a test, and the browser that visits them.

JupyterLab, Notebook 7 and Voilà on 127.0.0.1 with a free port and a random token, each bounded
(start-up within a timeout, always terminated with its kernels), and headless Debian
Chromium driven by Python playwright with a fresh profile; a browser is never
downloaded. Student copies come from ``labkit assign``.

Examples
--------
>>> port = free_port()
>>> 1024 < port < 65536
True
>>> Server(None, port, "abc", Path("log")).url("/lab?reset").endswith("?reset&token=abc")
True
"""

from __future__ import annotations

import json
import os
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
    "REPO",
    "Server",
    "chromium",
    "chromium_path",
    "free_port",
    "jupyter_lab",
    "jupyter_notebook",
    "require_chromium",
    "student_copies",
    "voila",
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


def require_chromium() -> str:
    """Chromium's path for a test; skips with the reason when absent, fails in CI.

    CI (``CI`` set to true, 1 or yes) must have a browser; elsewhere a missing browser
    or playwright is a skip that says what to install. Nothing is downloaded.
    """
    import pytest

    path, reason = chromium_path()
    if path is None:
        if os.environ.get("CI", "").strip().lower() in ("1", "true", "yes"):
            pytest.fail(f"CI needs a browser for the browser tests: {reason}")
        pytest.skip(reason)
    return path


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


def _die_with_parent() -> None:
    """In the child: ask Linux to SIGTERM it when the test process dies, however it dies.

    A test killed by a timeout never reaches its ``finally``; without this its server
    and the server's kernel would live on.
    """
    if sys.platform.startswith("linux"):
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG


@contextmanager
def _serve(argv: Sequence[str], home: Path, port: int, token: str, probe: str,
           timeout: float, *, any_status: bool = False) -> Iterator[Server]:
    home.mkdir(parents=True, exist_ok=True)
    log = home / "server.log"
    start = time.perf_counter()
    with open(log, "wb") as out:
        process = subprocess.Popen(list(argv), stdout=out, stderr=subprocess.STDOUT,
                                   stdin=subprocess.DEVNULL, env=_environment(home),
                                   cwd=str(home), start_new_session=True,
                                   preexec_fn=_die_with_parent)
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


def _lab_argv(module: str, app: str, root: Path, home: Path, port: int, token: str,
              extra: Sequence[str] = ()) -> list[str]:
    """The command line of a JupyterLab-based server (`module`, its application class
    `app`): the page exposes ``window.jupyterapp``; settings and workspaces in `home`."""
    settings = home / "lab-settings"
    for name, value in _LAB_SETTINGS.items():
        path = settings / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(value))
    return [
        sys.executable, "-m", module, "--no-browser",
        "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={port}", "--ServerApp.port_retries=0",
        f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={root}",
        f"--{app}.expose_app_in_browser=True", f"--{app}.user_settings_dir={settings}",
        f"--{app}.workspaces_dir={home / 'workspaces'}", *extra, *_root_flag("ServerApp"),
    ]


@contextmanager
def jupyter_lab(root: Path, home: Path, *, timeout: float = 90.0) -> Iterator[Server]:
    """Run JupyterLab on 127.0.0.1 (free port, random token) serving `root`."""
    port, token = free_port(), secrets.token_hex(16)
    argv = _lab_argv("jupyterlab", "LabApp", root, home, port, token, (
        "--LabApp.news_url=", "--LabApp.extension_manager=readonly",
        "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate"))
    with _serve(argv, home, port, token, "/api/status", timeout) as server:
        server.extra["root"] = root
        yield server


@contextmanager
def jupyter_notebook(root: Path, home: Path, *, timeout: float = 90.0) -> Iterator[Server]:
    """Run Notebook 7 (the ``notebook`` package) on 127.0.0.1 serving `root`; its pages
    open a notebook at ``/notebooks/<path>`` (see :class:`e2e_lab.LabPage`)."""
    port, token = free_port(), secrets.token_hex(16)
    argv = _lab_argv("notebook", "JupyterNotebookApp", root, home, port, token)
    with _serve(argv, home, port, token, "/api/status", timeout) as server:
        server.extra["root"] = root
        server.extra["app"] = "notebook"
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
    student = out / "student"  # labkit assign writes OUT/<name>/student/<name>.ipynb
    student.mkdir(exist_ok=True)
    for copy in sorted(out.glob("*/student/*.ipynb")):
        shutil.copy2(copy, student / copy.name)
    if not any(student.glob("*.ipynb")):
        raise RuntimeError(f"labkit assign wrote no notebooks under {student}:\n"
                           f"{result.stdout}")
    return student, "labkit assign"
