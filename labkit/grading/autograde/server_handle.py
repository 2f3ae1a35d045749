"""The grader's handle on one fork server: start it, run one exercise, read how it ended.

A :class:`ServerHandle` owns one fork server (:mod:`labkit.grading.autograde.fork_server`). Its
:meth:`ServerHandle.run` sends a solution cell and then each call's inputs, one at a time,
enforcing the exercise's wall-clock limit; whatever the child does — loop, exit, crash,
exhaust memory, flood its output — :meth:`ServerHandle.run` returns a :class:`TaskResult`
and the server is restarted if it ever went down.
"""

from __future__ import annotations

import builtins
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from labkit.grading.autograde._wire import WireError, decode, encode, recv_message, send_message

__all__ = ["Limits", "ServerHandle", "ServerHandles", "TaskResult"]

_START_TIMEOUT = 120.0  # seconds for a fork server to import numpy and labkit
_REPORT_TIMEOUT = 10.0  # seconds for the server to report a child's pid or its end
_MAX_ANSWER = 128 * 2**20  # bytes: a bigger answer is refused, not read
_MAX_REPLY = 64 * 2**10  # bytes: the sandbox's list of layers, the cell's reply, an error
_MAX_BLOCK_CALLS = 10_000  # building-block calls an exercise's run may make, at most
_MAX_BLOCK_ARGS = 8 * 2**20  # bytes: the inputs of one building-block call


@dataclass(frozen=True)
class Limits:
    """Per-exercise limits.

    Wall-clock `timeout` (s), `memory_mb`, largest file `fsize_mb`, and `disk_mb` in total
    in its working folder.
    """

    timeout: float = 10.0
    memory_mb: float = 512.0
    fsize_mb: float = 8.0
    disk_mb: float = 256.0


def answer_limit(expected: Any) -> int:
    """Return the most bytes the grader reads for an answer to a case.

    `expected` is the reference answer: 16 times its size as a message (a float64 image for
    a uint8 one is 8 times), plus 64 KB for a message.
    """
    return min(16 * len(encode(expected)) + _MAX_REPLY, _MAX_ANSWER)


@dataclass
class TaskResult:
    """How one exercise's run ended.

    `status` is ``"ok"`` (the calls ran; see `answers`), ``"timeout"``, ``"crashed"``,
    ``"memory"``, ``"error"`` (the cell raised before defining the function) or
    ``"missing"`` (the cell does not define it). `answers`
    holds one ``("ok", value)`` or ``("error", "Name: message")`` per call made.
    `ended_at` is the index of the call under way when the run ended early (None: it
    ended in the cell, or did not end early).
    """

    status: str
    message: str = ""
    answers: list[tuple[str, Any]] = field(default_factory=list)
    cell_error: str | None = None
    seconds: float = 0.0
    maxrss_kb: int = 0
    sandbox: tuple[str, ...] = ()
    ended_at: int | None = None


def _scrubbed_env(landlock: bool = True, shaders: bool = False,
                  course: str | Path | None = None) -> dict[str, str]:
    import labkit

    source_root = str(Path(labkit.__file__).resolve().parents[1])
    env = {"PATH": "/usr/bin:/bin", "LANG": "C.UTF-8", "LC_ALL": "C.UTF-8",
           "PYTHONDONTWRITEBYTECODE": "1", "PYTHONHASHSEED": "0", "PYTHONPATH": source_root,
           "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
           "NUMEXPR_NUM_THREADS": "1", "VECLIB_MAXIMUM_THREADS": "1"}
    if not landlock:
        env["LABKIT_GRADE_NO_LANDLOCK"] = "1"
    if shaders:  # the server loads VTK and readies Mesa (fork_server._prepare_rendering)
        env["LABKIT_GRADE_SHADERS"] = "1"
        # and the shader exercises of the bundle's course, if any (never guessed); a
        # Python server loads no exercise at all
        env["LABKIT_COURSE"] = os.fspath(course) if course else ""
    return env


def _describe_signal(number: int, limits: Limits) -> tuple[str, str]:
    if number == signal.SIGXCPU:
        return "timeout", f"used more than {limits.timeout:g} s of CPU time"
    if number == signal.SIGXFSZ:
        return "crashed", (f"wrote more than {limits.fsize_mb:g} MB to a file or its output "
                           "(an output flood?)")
    if number == signal.SIGSYS:
        return "crashed", ("tried to start a process or a thread, which grading does not "
                           "allow (a fork bomb?)")
    if number == signal.SIGSEGV:
        return "crashed", "crashed with a segmentation fault"
    if number == signal.SIGKILL:
        return "memory", "was killed by the system (most likely out of memory)"
    try:
        name = signal.Signals(number).name
    except ValueError:
        name = f"signal {number}"
    return "crashed", f"was killed by {name}"


class ServerHandle:
    """One fork server and the code to run exercises in its sandboxed children.

    With `shaders`, the server is ready to render and runs shader exercises only (no
    student Python runs in it), labkit's and those of the `course` folder (a bundle's
    copy); otherwise it runs Python exercises only.
    """

    def __init__(self, scratch: str | Path | None = None, *, landlock: bool = True,
                 shaders: bool = False, course: str | Path | None = None) -> None:
        if not sys.platform.startswith("linux"):
            raise RuntimeError("labkit grade needs Linux (a fork server and a kernel "
                               f"sandbox); this is {sys.platform}")
        self._landlock = landlock
        self._shaders = shaders
        self._course = course
        self._scratch = Path(scratch or tempfile.mkdtemp(prefix="labkit-grade-"))
        self._process: subprocess.Popen[bytes] | None = None
        self._control: socket.socket | None = None
        self.info: dict[str, Any] = {}
        self.restarts = 0
        self.peak_child_kb = 0
        self.last_sandbox: tuple[str, ...] = ()
        self.sandbox_seen: dict[str, None] = {}  # every layer any run reported, in order
        self._own_scratch = scratch is None

    # -- the fork server -------------------------------------------------------------
    def start(self) -> None:
        """Start (or restart) the fork server and wait until it has preloaded."""
        self.close()
        ours, theirs = socket.socketpair(socket.AF_UNIX, socket.SOCK_STREAM)
        workdir = tempfile.mkdtemp(prefix="worker-", dir=self._scratch)
        os.chmod(workdir, 0o711)  # a child under its own uid may pass through, not list
        self._process = subprocess.Popen(
            [sys.executable, "-s", "-m", "labkit.grading.autograde.fork_server",
             str(theirs.fileno())],
            pass_fds=(theirs.fileno(),), cwd=workdir,
            env=_scrubbed_env(self._landlock, self._shaders, self._course),
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        theirs.close()
        self._control = ours
        try:
            self.info = decode(recv_message(ours, deadline=time.monotonic() + _START_TIMEOUT))
        except (EOFError, TimeoutError, WireError, OSError) as exc:
            self.close()
            raise RuntimeError(f"the grading worker did not start: {exc}") from exc
        if self.info.get("exercises_error"):
            self.close()
            raise RuntimeError("the shader grading worker could not load the shader "
                               f"exercises (course {self._course or 'none'}): "
                               f"{self.info['exercises_error']}")

    def close(self) -> None:
        """Stop the fork server."""
        if self._control is not None:
            self._control.close()
            self._control = None
        if self._process is not None:
            try:
                self._process.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self._process.kill()
                self._process.wait()
            self._process = None

    def __enter__(self) -> ServerHandle:
        """Start the fork server unless it runs already."""
        if self._control is None:
            self.start()
        return self

    def __exit__(self, *exc: object) -> None:
        """Stop the fork server; remove the scratch folder if it is this handle's own."""
        self.close()
        if self._own_scratch:
            shutil.rmtree(self._scratch, ignore_errors=True)

    # -- one exercise ----------------------------------------------------------------
    def run(self, source: str, function: str,
            calls: Iterable[tuple[Sequence, dict] | bytes], limits: Limits | None = None,
            *, exercise: str | None = None, answer_limits: Sequence[int] | None = None,
            glsl: str | None = None, blocks: Sequence[str] = ()) -> TaskResult:
        """Run a cell in a fresh sandboxed child, then call `function` on each input.

        Each call is ``(args, kwargs)``, or those already encoded with
        :func:`~labkit.grading.autograde._wire.encode` as ``[args, kwargs]`` (the grader
        encodes each case once for the whole class). When the first call raises
        ``NotImplementedError`` (the untouched stub) no more calls are made. The child
        can import of labkit only `blocks` (import paths of functions), which this
        process computes when it asks; the answer to call ``i`` may be at most
        ``answer_limits[i]`` bytes.

        `glsl` names a shader exercise (a handle made with ``shaders=True``): `source` is
        the cell, and `function` the name of its GLSL string, which is read here from
        the cell's string literal (:func:`~labkit.grading.shader_exercise.shader_literal`); the
        child renders that text and runs none of the cell's Python.
        """
        if (glsl is not None) != self._shaders:
            raise ValueError("a shader exercise runs in a worker made with shaders=True, and "
                             "only there (it runs no student Python)")
        if glsl is not None:
            from labkit.grading.shader_exercise import ShaderLiteralError, shader_literal

            try:
                text = shader_literal(source, function)
            except ShaderLiteralError as exc:
                return TaskResult("error", str(exc))
            task: dict[str, Any] = {"glsl": text, "function": function, "exercise": glsl}
        else:
            task = {"source": source, "function": function, "exercise": exercise,
                    "blocks": list(blocks)}
        return self._run_task(task, calls, limits, answer_limits, blocks)

    def _run_task(self, task: dict[str, Any], calls: Iterable[tuple[Sequence, dict] | bytes],
                  limits: Limits | None, answer_limits: Sequence[int] | None,
                  blocks: Sequence[str]) -> TaskResult:
        limits = Limits() if limits is None else limits
        if self._control is None:
            self.start()
        for attempt in range(2):  # a server that died between exercises is restarted once
            ours, theirs = socket.socketpair(socket.AF_UNIX, socket.SOCK_STREAM)
            try:
                request = {"memory_mb": limits.memory_mb, "fsize_mb": limits.fsize_mb,
                           "cpu_seconds": limits.timeout, "disk_mb": limits.disk_mb}
                send_message(self._channel(), encode(request), fds=[theirs.fileno()])
                pid = decode(recv_message(self._channel(),
                                          deadline=time.monotonic() + _REPORT_TIMEOUT))["pid"]
                break
            except (OSError, EOFError, TimeoutError, WireError, KeyError, TypeError) as exc:
                ours.close()
                self.restarts += 1
                self.start()
                if attempt:
                    return TaskResult("crashed", f"the grading worker failed twice ({exc})")
            finally:
                theirs.close()
        started = time.monotonic()  # the child exists: its clock starts (not a restart's)
        result = self._converse(ours, pid, task, calls, limits, started, answer_limits,
                                _Blocks(blocks))
        ours.close()
        result.seconds = time.monotonic() - started
        self.last_sandbox = result.sandbox or self.last_sandbox
        self.sandbox_seen.update(dict.fromkeys(result.sandbox))
        end = self._read_end()  # how it ended, and whether its folder filled up
        result.maxrss_kb = _number(end.get("maxrss_kb"))
        if result.status == "died":
            if "signal" in end:
                result.status, result.message = _describe_signal(end["signal"], limits)
            else:
                result.status = "crashed"
                result.message = (f"exited with status {end.get('code', '?')} (os._exit, or "
                                  "the process crashed)")
        if end.get("disk_full") is True and result.status != "timeout":
            result.status, result.message = "crashed", (
                f"filled its working folder (more than the {limits.disk_mb:g} MB disk quota; "
                "'labkit grade --disk MB' changes it)")
        return result

    def _channel(self) -> socket.socket:
        """Return the control socket of the running fork server (OSError when none runs)."""
        if self._control is None:
            raise OSError("the fork server is not running")
        return self._control

    def _read_end(self) -> dict[str, Any]:
        """Read how the last child ended, as its fork server tells (restart a silent server)."""
        try:
            end = decode(recv_message(self._channel(),
                                      deadline=time.monotonic() + _REPORT_TIMEOUT))
        except (OSError, EOFError, TimeoutError, WireError):
            self.restarts += 1
            self.start()
            return {}
        end = end if isinstance(end, dict) else {}
        self.peak_child_kb = max(self.peak_child_kb, _number(end.get("maxrss_kb")))
        return end

    def _kill(self, pid: int) -> None:
        """End the running child.

        Through its server when `pid` is in the server's process-id namespace (the number
        means another process here), else directly.
        """
        if not self.info.get("pid_namespace"):
            _kill(pid)
            return
        try:
            send_message(self._channel(), encode({"kill": pid}))
        except OSError:
            pass  # the server is gone, and its namespace with it

    def _converse(self, sock: socket.socket, pid: int, task: dict[str, Any],
                  calls: Iterable[tuple[Sequence, dict] | bytes], limits: Limits,
                  started: float, answer_limits: Sequence[int] | None,
                  blocks: _Blocks) -> TaskResult:
        deadline = started + limits.timeout
        result = TaskResult("ok")
        function = task["function"]

        def receive(limit: int) -> dict[str, Any]:
            while True:  # building-block calls come first, as many as the child makes
                reply = decode(recv_message(sock, deadline=deadline,
                                            limit=blocks.frame_limit(limit)))
                if not isinstance(reply, dict):
                    return {"not an answer": True}
                if reply.keys() != {"block", "call"}:
                    return reply
                send_message(sock, blocks.answer(reply["block"], reply["call"]))

        try:
            # The source goes at once (the child reads it once confined); its first
            # message, sent before any student code ran, says how the sandbox went.
            send_message(sock, encode(task))
            first = decode(recv_message(sock, deadline=deadline, limit=_MAX_REPLY))
            if isinstance(first, dict) and isinstance(first.get("sandbox_error"), str):
                self._kill(pid)
                return TaskResult("crashed", f"the sandbox failed: {first['sandbox_error']}")
            if not isinstance(first, dict) or not isinstance(first.get("sandbox"), list):
                raise WireError("the sandbox did not report")
            result.sandbox = tuple(str(layer)[:200] for layer in first["sandbox"][:20])
            reply = receive(_MAX_REPLY)
            if _end_of_run(reply, result):
                return result
            if reply.keys() != {"defined", "cell_error"}:
                raise WireError("the cell's run did not report")
            cell_error = reply.get("cell_error")
            result.cell_error = None if cell_error is None else str(cell_error)[:400]
            if reply.get("defined") is not True:
                send_message(sock, encode("done"))
                if result.cell_error:  # e.g. a syntax error: the cell is there, but broken
                    return replace(result, status="error", message=(
                        f"the cell raised {result.cell_error} before defining {function}()"))
                return replace(result, status="missing",
                               message=f"the cell does not define a function {function}()")
            for index, call in enumerate(calls):
                result.ended_at = index
                send_message(sock, call if isinstance(call, bytes) else encode(
                    [tuple(call[0]), dict(call[1])]))
                limit = answer_limits[index] if answer_limits is not None else _MAX_ANSWER
                reply = receive(limit)
                if _end_of_run(reply, result):
                    return result
                if "ok" in reply and len(reply) == 1:
                    result.answers.append(("ok", reply["ok"]))
                elif isinstance(reply.get("error"), str) and len(reply) == 1:
                    result.answers.append(("error", reply["error"][:400]))
                    if len(result.answers) == 1 and reply["error"].startswith(
                            "NotImplementedError"):
                        break  # the untouched stub: the other cases would say the same
                else:
                    raise WireError("a reply that is neither an answer nor an error")
            result.ended_at = None
            send_message(sock, encode("done"))
        except TimeoutError:
            self._kill(pid)
            return replace(result, status="timeout", answers=[], message=(
                f"did not finish within {limits.timeout:g} s (an infinite loop?)"))
        except WireError as exc:
            self._kill(pid)
            return replace(result, status="crashed", answers=[],
                           message=f"sent something that is not an answer ({exc})")
        except (EOFError, ConnectionError, BrokenPipeError):
            return replace(result, status="died", answers=[])
        return result


class _Blocks:
    """The building blocks a run may ask for, computed here, in the trusted process."""

    def __init__(self, names: Sequence[str]) -> None:
        from labkit.grading.blocks import resolve

        self.functions = {name: resolve(name) for name in names}
        self.calls = 0

    def frame_limit(self, answer_limit: int) -> int:
        """Return the most bytes read for the next message: an answer, or a block's inputs."""
        return max(answer_limit, _MAX_BLOCK_ARGS) if self.functions else answer_limit

    def answer(self, name: Any, call: Any) -> bytes:
        """Answer one building-block call with its value, or its error.

        An error is sent as the name of the builtin exception it is.
        """
        self.calls += 1
        if self.calls > _MAX_BLOCK_CALLS:
            raise WireError(f"called labkit's building blocks more than {_MAX_BLOCK_CALLS} "
                            "times")
        if name not in self.functions or not (isinstance(call, list) and len(call) == 2 and
                                               isinstance(call[0], tuple) and
                                               isinstance(call[1], dict)):
            raise WireError("asked for a building block its exercise does not have")
        args, kwargs = call
        try:
            return encode({"kind": "ok", "value": self.functions[name](*args, **kwargs)},
                          compact=True)
        except Exception as exc:
            kind = next(k for k in type(exc).__mro__ if getattr(builtins, k.__name__, None) is k)
            return encode({"kind": "error", "value": f"{kind.__name__}: {str(exc)[:300]}"})


def _number(value: Any) -> int:
    return int(value) if isinstance(value, (int, float)) and not isinstance(value, bool) \
        and 0 <= value < 2**63 else 0


def _end_of_run(reply: Any, result: TaskResult) -> bool:
    """Fold a 'the run ended' reply (memory, sys.exit) into `result`."""
    if not isinstance(reply, dict):
        result.status, result.message = "crashed", "sent something that is not an answer"
        return True
    if "memory" in reply:
        result.status, result.message = "memory", str(reply["memory"])[:400]
        return True
    if "crashed" in reply:
        result.status, result.message = "crashed", str(reply["crashed"])[:400]
        return True
    if "not an answer" in reply:
        result.status, result.message = "crashed", "sent something that is not an answer"
        return True
    return False


def _kill(pid: int) -> None:
    for kill in (os.killpg, os.kill):
        try:
            kill(pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass


class ServerHandles:
    """One grading job's fork servers: a Python one, and a shader one when needed.

    The shader server is started when the bundle has shader exercises; each kind of fork
    server holds only its own.

    The statistics are the two servers' together.
    """

    def __init__(self, scratch: str | Path | None = None, *, shaders: bool = False,
                 landlock: bool = True, course: str | Path | None = None) -> None:
        self.python = ServerHandle(scratch, landlock=landlock)
        self.shader = ServerHandle(scratch, landlock=landlock, shaders=True,
                             course=course) if shaders else None

    @property
    def all(self) -> list[ServerHandle]:
        """List the job's handles: the Python one, then the shader one if any."""
        return [w for w in (self.python, self.shader) if w is not None]

    def start(self) -> None:
        """Start every fork server of the job."""
        for handle in self.all:
            handle.start()

    def close(self) -> None:
        """Stop every fork server of the job."""
        for handle in self.all:
            handle.close()

    def for_exercise(self, shader: bool) -> ServerHandle:
        """Return the handle that runs a shader exercise (`shader`) or a Python one."""
        if shader:
            if self.shader is None:
                raise ValueError("this job has no shader worker (ServerHandles(shaders=True))")
            return self.shader
        return self.python

    def isolation_problems(self) -> list[str]:
        """Return what no layer stops on this machine, as the servers found (empty: all held)."""
        found: dict[str, None] = {}
        for handle in self.all:
            for problem in (handle.info.get("isolation") or {}).values():
                if problem:
                    found.setdefault(str(problem))
        return list(found)

    @property
    def restarts(self) -> int:
        """Count the restarts of the job's fork servers."""
        return sum(w.restarts for w in self.all)

    @property
    def peak_child_kb(self) -> int:
        """Return the largest peak memory of any exercise process of the job."""
        return max(w.peak_child_kb for w in self.all)

    @property
    def rss_kb(self) -> int:
        """The largest fork server's resident memory when it was ready."""
        return max(int(w.info.get("rss_kb", 0) or 0) for w in self.all)

    @property
    def sandbox_seen(self) -> dict[str, None]:
        """Return every layer any child of the job reported, in order."""
        seen: dict[str, None] = {}
        for handle in self.all:
            seen.update(handle.sandbox_seen)
        return seen
