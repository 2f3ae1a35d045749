"""The notebook's render helper: a process that renders shader exercises for ``labkit.check``.

A fragment shader that never ends (an unbounded ``for``) hangs inside the OpenGL driver,
where no Python signal reaches it. So ``labkit.check`` renders students' shaders in this
helper process, started once per kernel (``python -m labkit.grading._render_helper``) and
killed and replaced when a render overruns the time limit.

The two talk through the helper's stdin and stdout: length-prefixed pickles of
``(glsl, source, args, kwargs)`` one way (`glsl` the exercise's declaration,
:class:`labkit.grading.shader_exercise.GLSL`, whose scene class is pickled by name), ``("ok",
frame)`` or ``("error", "Name: message")`` the other. Only labkit's own process writes
to the helper, which renders only with the declaration it is given.
"""

from __future__ import annotations

import importlib
import os
import pickle
import select
import struct
import subprocess
import sys
import time
from typing import IO, Any

__all__ = ["RenderTimeout", "Renderer", "shared_renderer"]

_HEADER = struct.Struct("!Q")
_START_SECONDS = 120.0  # importing VTK in a fresh process, on a loaded machine


class RenderTimeout(BaseException):
    """The helper did not answer within the time limit (it was killed)."""


def _write(stream: IO[bytes], value: Any) -> None:
    data = pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL)
    stream.write(_HEADER.pack(len(data)) + data)
    stream.flush()


def _read_exactly(fd: int, count: int, deadline: float | None) -> bytes:
    chunks, got = [], 0
    while got < count:
        if deadline is not None:
            remaining = deadline - time.monotonic()
            if remaining <= 0 or not select.select([fd], [], [], remaining)[0]:
                raise RenderTimeout
        chunk = os.read(fd, count - got)
        if not chunk:
            raise EOFError("the render helper ended")
        chunks.append(chunk)
        got += len(chunk)
    return b"".join(chunks)


def _read(fd: int, deadline: float | None) -> Any:
    (length,) = _HEADER.unpack(_read_exactly(fd, _HEADER.size, deadline))
    return pickle.loads(_read_exactly(fd, length, deadline))


def _pipes(process: subprocess.Popen[bytes]) -> tuple[IO[bytes], IO[bytes]]:
    """Return the helper's stdin and stdout, the pipes it was started with."""
    if process.stdin is None or process.stdout is None:
        raise RuntimeError("the render helper was started without its pipes")
    return process.stdin, process.stdout


class Renderer:
    """The helper process, started on first use."""

    def __init__(self) -> None:
        self._process: subprocess.Popen[bytes] | None = None

    def _start(self) -> subprocess.Popen[bytes]:
        process = subprocess.Popen([sys.executable, "-m", "labkit.grading._render_helper"],
                                   stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                   stderr=subprocess.DEVNULL)
        if _read(_pipes(process)[1].fileno(), time.monotonic() + _START_SECONDS) != "ready":
            raise RuntimeError("the render helper did not start")
        return process

    def start(self) -> subprocess.Popen[bytes]:
        """Start the helper now if it is not running, and return its process.

        Starting it before the first check keeps its start-up out of the student's time.
        """
        if self._process is None or self._process.poll() is not None:
            self._process = self._start()
        return self._process

    def render(self, glsl: Any, source: str, args: tuple, kwargs: dict, *,
               deadline: float) -> Any:
        """Run ``glsl.render(source, *args, **kwargs)`` in the helper by `deadline`.

        `glsl` is a shader exercise's declaration; `deadline` a :func:`time.monotonic`
        time. Past the deadline (or on any interruption) the helper is killed and
        :class:`RenderTimeout` raised; the next call starts a fresh one.
        """
        stdin, stdout = _pipes(self.start())
        try:
            _write(stdin, (glsl, source, tuple(args), dict(kwargs)))
            kind, value = _read(stdout.fileno(), deadline)
        except (EOFError, OSError):
            self.close()
            raise RuntimeError("the render helper crashed while drawing your shader") from None
        except BaseException:  # out of time, or interrupted: it may be stuck in a loop
            self.close()
            raise
        if kind == "error":
            raise _raised_as(value) from None
        return value

    def close(self) -> None:
        """Kill the helper and close its pipes; the next render starts a fresh one."""
        if self._process is not None:
            self._process.kill()
            self._process.wait()
            for stream in (self._process.stdin, self._process.stdout):
                if stream is not None:
                    stream.close()
            self._process = None


_shared: Renderer | None = None


def shared_renderer() -> Renderer:
    """Return the kernel's one helper (made on first use)."""
    global _shared
    if _shared is None:
        _shared = Renderer()
    return _shared


def _raised_as(text: str) -> Exception:
    """`text` ("Name: message") as an exception of that name where labkit knows it."""
    name, _, message = text.partition(": ")
    import labkit

    cls = getattr(labkit, name, None) if name in ("ShaderError", "RenderError") else None
    if cls is None:
        cls = {"ValueError": ValueError, "TypeError": TypeError}.get(name, RuntimeError)
    return cls(message)


def _warm_up() -> None:
    """Import VTK and draw one tiny frame: the first render's seconds are not the student's."""
    try:
        plotter = importlib.import_module("labkit.render.plotter")
        window = plotter.make_plotter((8, 8), lighting=None)
        plotter.grab(window)
        window.close()
    except Exception:  # the render itself will say what is wrong
        pass


def _serve() -> None:
    stdin, stdout = sys.stdin.buffer, sys.stdout.buffer
    sys.stdout = sys.stderr  # nothing printed by a renderer may corrupt the channel
    _warm_up()
    _write(stdout, "ready")
    while True:
        try:
            glsl, source, args, kwargs = _read(stdin.fileno(), None)
        except EOFError:
            return
        except Exception as exc:  # a declaration whose scene this process cannot import
            _write(stdout, ("error", f"{type(exc).__name__}: {exc}"))
            continue
        try:
            reply = ("ok", glsl.render(source, *args, **kwargs))
        except Exception as exc:
            reply = ("error", f"{type(exc).__name__}: {exc}")
        _write(stdout, reply)


if __name__ == "__main__":
    _serve()
