"""The fork server: numpy and labkit's math pre-imported, one sandboxed child per exercise.

Started by the grader as ``python -m labkit.grading.autograde.worker FD`` with a scrubbed
environment, a temporary working directory and only one inherited descriptor: a Unix
socket to the grader (the *control* channel). It never learns where the autograder
bundle is and never sees a test input.

For each exercise the grader sends a request carrying a fresh socket (the *task*
channel); the server forks a child, reports its pid, waits for it and reports how it
ended (exit code or signal, peak memory, whether its folder filled up). The child
enters its own namespaces and forks once more (the grandchild is process 1 of a fresh
process-id namespace), confines itself (see :mod:`labkit.grading.autograde._sandbox`)
and says which layers hold *before* any student code runs; then it talks to the grader
alone over the task channel: it receives the cell's source and runs it, then one call's
inputs at a time, and sends back each answer as plain data
(:mod:`labkit.grading.autograde._wire`). The exercise's own reference is trapped first
(:mod:`labkit.grading._guard`): a call to it is reported to the grader and answers
nothing.

As root the server also lives in a mount namespace of its own and gives each exercise a
tmpfs of ``disk_mb`` as its working folder (:mod:`labkit.grading.autograde._disk`).
"""

from __future__ import annotations

import builtins
import gc
import importlib
import os
import resource
import select
import signal
import socket
import sys
import tempfile
import time
import traceback
from typing import Any

import numpy as np

from labkit.grading._guard import UsesReferenceError, trap_reference
from labkit.grading.autograde._disk import mount_folder, private_mounts, release_folder
from labkit.grading.autograde._sandbox import (
    enter_namespaces,
    enter_sandbox,
    landlock_abi,
    own_uid,
    readable_roots,
)
from labkit.grading.autograde._wire import (
    decode,
    encode,
    recv_message,
    recv_message_with_fds,
    send_message,
)

__all__ = ["PRELOADED", "serve"]

#: Imported once in the server so a child starts with them (students' cells may use them).
PRELOADED = ("numpy.linalg", "numpy.random", "numpy.fft", "numpy.polynomial", "math", "cmath",
             "itertools", "functools", "collections", "dataclasses", "typing", "fractions",
             "decimal", "statistics", "random", "colorsys", "re", "string", "heapq", "bisect",
             "operator", "copy", "warnings", "json", "labkit", "labkit._validation",
             "labkit.grading", "labkit.basics", "labkit.envmap", "labkit.bumpmap",
             "labkit.blending", "labkit.imaging", "labkit.fractals")

_CELL = "<your cell>"
_GRACE_SECONDS = 5.0  # past the exercise's limit, the server kills a child by itself
_MEMORY_MESSAGE = encode({"memory": "ran out of memory (MemoryError)"})


def _preload() -> list[str]:
    loaded = []
    for name in PRELOADED:
        try:
            importlib.import_module(name)
            loaded.append(name)
        except Exception:  # a lecture module not written yet, or one that cannot load
            continue
    return loaded


def _error_text(exc: BaseException) -> str:
    try:
        message = str(exc)
    except Exception:
        message = "(its message could not be shown)"
    if len(message) > 300:
        message = message[:297] + "..."
    where = ""
    # walk_tb reads no source files (extract_tb would, for every frame)
    for frame, line in reversed(list(traceback.walk_tb(exc.__traceback__))):
        if frame.f_code.co_filename == _CELL:
            where = f" (line {line} of your cell, in {frame.f_code.co_name})"
            break
    return f"{type(exc).__name__}: {message}{where}"


def _short_repr(value: Any) -> str:
    try:
        text = repr(value)
    except Exception:
        text = "..."
    return text if len(text) <= 60 else text[:57] + "..."


def _send(sock: socket.socket, reply: dict[str, Any]) -> None:
    try:
        payload = encode(reply, compact=True)
    except MemoryError:
        payload = _MEMORY_MESSAGE
    except Exception as exc:
        payload = encode({"error": f"the answer could not be sent: {_error_text(exc)}"})
    send_message(sock, payload)


def _child(sock: socket.socket, workdir: str, request: dict[str, Any], readable: list[str],
           abi: int, uid: int | None, outer_layers: list[str]) -> None:
    try:
        layers = enter_sandbox(workdir, memory_mb=request["memory_mb"],
                               cpu_seconds=request["cpu_seconds"], fsize_mb=request["fsize_mb"],
                               readable=readable, abi=abi, uid=uid)
        output = os.open("output.txt", os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
        os.dup2(output, 1)
        os.dup2(output, 2)
        os.close(output)
    except Exception as exc:
        send_message(sock, encode({"sandbox_error": _error_text(exc)}))
        return
    # Said before any student code runs: nothing the cell sends later can change it.
    send_message(sock, encode({"sandbox": outer_layers + layers}))
    task = decode(recv_message(sock), max_values=None)

    def refuse(exercise_id: str, args: tuple, kwargs: dict) -> Any:
        send_message(sock, encode({"uses_reference": exercise_id}))
        raise UsesReferenceError(f"labkit's reference of {exercise_id} cannot be used to "
                                 "answer it")

    if task.get("exercise"):
        trap_reference(task["exercise"], refuse)
    namespace: dict[str, Any] = {"__name__": "__main__", "__builtins__": builtins, "np": np}
    cell_error = None
    try:
        exec(compile(task["source"], _CELL, "exec"), namespace)
    except SystemExit as exc:
        _send(sock, {"crashed": f"your cell called sys.exit({_short_repr(exc.code)})"})
        return
    except MemoryError:
        send_message(sock, _MEMORY_MESSAGE)
        return
    except BaseException as exc:
        cell_error = _error_text(exc)
    function = namespace.get(task["function"])
    _send(sock, {"defined": callable(function), "cell_error": cell_error})
    while True:
        message = decode(recv_message(sock), max_values=None)
        if message == "done":
            return
        args, kwargs = message
        try:
            reply = {"ok": function(*args, **kwargs)}
        except SystemExit as exc:
            _send(sock, {"crashed": f"your function called sys.exit({_short_repr(exc.code)})"})
            return
        except MemoryError:
            reply = None
        except BaseException as exc:
            reply = {"error": _error_text(exc)}
        if reply is None:
            send_message(sock, _MEMORY_MESSAGE)
            return
        _send(sock, reply)


def _run_child(sock: socket.socket, workdir: str, request: dict[str, Any],
               readable: list[str], abi: int, uid: int | None, outer: list[str]) -> int:
    """In the forked child: namespaces, then the sandboxed grandchild.

    In a new process-id namespace the first child is its init, which the kernel spares
    the signals it sends itself (a CPU or file-size limit would not end it), so that
    one only waits; the second is the sandbox. This process ends the way the sandbox
    did (same exit code, or killed by the same signal), so the fork server's report
    reads as if it were one.
    """
    os.setpgid(0, 0)
    fork_again, layer = enter_namespaces()
    if not fork_again:
        _child(sock, workdir, request, readable, abi, uid, [*outer, layer])
        return 0
    init = os.fork()
    if init == 0:
        sock.close()
        while True:
            signal.pause()
    pid = os.fork()
    if pid == 0:
        _child(sock, workdir, request, readable, abi, uid, [*outer, layer])
        return 0
    sock.close()
    _, status = os.waitpid(pid, 0)
    os.kill(init, signal.SIGKILL)
    os.waitpid(init, 0)
    if os.WIFSIGNALED(status):
        number = os.WTERMSIG(status)
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        signal.signal(number, signal.SIG_DFL)
        signal.pthread_sigmask(signal.SIG_UNBLOCK, [number])
        os.kill(os.getpid(), number)
        return 128 + number
    return os.waitstatus_to_exitcode(status)


def _exit_report(status: int, usage: Any) -> dict[str, Any]:
    report: dict[str, Any] = {"maxrss_kb": int(usage.ru_maxrss),
                              "cpu_seconds": usage.ru_utime + usage.ru_stime}
    if os.WIFSIGNALED(status):
        report["signal"] = os.WTERMSIG(status)
    else:
        report["code"] = os.waitstatus_to_exitcode(status)
    return report


def _await_child(pid: int, control: socket.socket, limit: float) -> bool:
    """Wait until the child ends; kill it past `limit` s. False if the grader went away.

    The grader enforces the time limit itself; this is for when it cannot, e.g. it was
    killed while a child slept: the child must not outlive it for long.
    """
    try:
        pidfd = os.pidfd_open(pid)
    except (AttributeError, OSError):
        return True  # an old kernel: wait4 alone (the CPU limit still applies)
    poller = select.poll()
    poller.register(pidfd, select.POLLIN)
    poller.register(control.fileno(), select.POLLIN | select.POLLHUP)
    deadline = time.monotonic() + limit
    try:
        while True:
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                _kill_group(pid)
                return True
            for fd, _ in poller.poll(remaining * 1000):
                if fd == pidfd:
                    return True
                if not control.recv(1, socket.MSG_PEEK):  # nothing is sent mid-run: EOF
                    _kill_group(pid)
                    os.wait4(pid, 0)
                    return False
    finally:
        os.close(pidfd)


def _kill_group(pid: int) -> None:
    try:
        os.killpg(pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def serve(control: socket.socket) -> None:
    """Answer the grader's requests on `control` until it closes the connection."""
    loaded = _preload()
    readable = readable_roots()
    abi = landlock_abi()
    uid, uid_layer = own_uid(readable)
    why_not = private_mounts()
    outer = [uid_layer] if uid is None else []
    outer.append(f"no-disk-quota ({why_not})" if why_not else "")
    gc.collect()
    gc.freeze()  # children then share the preloaded pages instead of copying them
    with open("/proc/self/status") as f:
        rss_kb = next((int(line.split()[1]) for line in f if line.startswith("VmRSS")), 0)
    send_message(control, encode({"ready": True, "pid": os.getpid(), "landlock": abi,
                                  "rss_kb": rss_kb, "preloaded": loaded,
                                  "vtk_loaded": "vtk" in sys.modules}))
    base = os.getcwd()
    while True:
        try:
            payload, fds = recv_message_with_fds(control)
        except (EOFError, ConnectionError):
            return
        request = decode(payload)
        workdir = tempfile.mkdtemp(prefix="task-", dir=base)
        if uid is not None:
            os.chown(workdir, uid, uid)
        layers = [layer for layer in outer if layer]
        quota = not why_not
        if quota:
            try:
                mount_folder(workdir, float(request["disk_mb"]), uid)
                layers.append(f"disk-quota {float(request['disk_mb']):g} MB")
            except OSError as exc:
                quota = False
                layers.append(f"no-disk-quota ({exc.strerror or exc})")
        pid = os.fork()
        if pid == 0:
            code = 0
            try:
                control.close()
                signal.signal(signal.SIGPIPE, signal.SIG_DFL)
                signal.signal(signal.SIGXFSZ, signal.SIG_DFL)  # a flood ends the child
                code = _run_child(socket.socket(fileno=fds[0]), workdir, request, readable,
                                  abi, uid, layers)
            except BaseException:
                code = 70
            os._exit(code)
        for fd in fds:
            os.close(fd)
        try:
            os.setpgid(pid, pid)
        except OSError:
            pass  # the child already did it, or is already gone
        send_message(control, encode({"pid": pid}))
        if not _await_child(pid, control, float(request["cpu_seconds"]) + _GRACE_SECONDS):
            release_folder(workdir, quota)
            return  # the grader is gone: so are the child and this server
        _, status, usage = os.wait4(pid, 0)
        _kill_group(pid)  # anything it left behind
        report = _exit_report(status, usage)
        report["disk_full"] = release_folder(workdir, quota)
        send_message(control, encode(report))


if __name__ == "__main__":
    serve(socket.socket(fileno=int(sys.argv[1])))
