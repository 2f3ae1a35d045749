"""The fork server: numpy pre-imported, one sandboxed child per exercise.

Started by the grader as ``python -m labkit.grading.autograde.fork_server FD`` with a scrubbed
environment, a temporary working directory and only one inherited descriptor: a Unix
socket to the grader (the *control* channel). It never learns where the autograder
bundle is and never sees a test input.

For each exercise the grader sends a request carrying a fresh socket (the *task*
channel); the server forks a child, reports its pid, waits for it and reports how it
ended (exit code or signal, peak memory, whether its folder filled up). The child
enters its own namespaces and forks once more (the grandchild is process 1 of a fresh
process-id namespace), confines itself (see :mod:`labkit.grading.autograde._sandbox`)
and says which layers hold *before* any student code runs; then it talks to the grader
alone over the task channel (:mod:`labkit.grading.autograde._wire`).

There are two kinds of server, and neither holds an answer a student could use:

* a **Python** server (the default) imports numpy and the standard library, and of
  labkit only its own sandbox modules: no lecture module, no exercise, no reference.
  As root it also lays an empty folder over labkit's package, and Landlock leaves that
  folder out of what a child may read. A child replaces ``labkit`` by a stand-in that
  holds the exercise's building blocks alone (:mod:`labkit.grading.blocks`), each
  computed by the grader on request; then it runs the cell and one call at a time.
* a **shader** server (``LABKIT_GRADE_SHADERS=1``) has VTK, Mesa and labkit's
  renderers loaded, and runs no student Python at all: a child gets the GLSL text the
  grader read from the cell's string literal and renders it at each case.

As root the server also lives in a mount namespace of its own and gives each exercise a
tmpfs of ``disk_mb`` as its working folder (:mod:`labkit.grading.autograde._sandbox_disk`).
"""

from __future__ import annotations

import builtins
import gc
import importlib
import os
import select
import signal
import socket
import sys
import tempfile
import time
from typing import Any

import numpy as np

from labkit.grading.autograde._sandbox import (
    enter_namespaces,
    enter_sandbox,
    labkit_folder,
    landlock_abi,
    open_to_others,
    own_uid,
    readable_roots,
    set_parent_death_signal,
)
from labkit.grading.autograde._sandbox_disk import (
    hide_folder,
    mount_folder,
    open_to_children,
    private_mounts,
    release_folder,
)
from labkit.grading.autograde._sandbox_seccomp import compile_filter
from labkit.grading.autograde._wire import (
    decode,
    encode,
    recv_message,
    recv_message_with_fds,
    send_message,
)
from labkit.grading.blocks import install_stand_in
from labkit.grading.scoring import error_text

__all__ = ["PRELOADED", "SHADERS_ENV", "main", "serve"]

#: Imported once in the server so a child starts with them (students' cells may use them).
#: Nothing of labkit: a Python child must hold no code that computes an exercise.
PRELOADED = ("numpy.linalg", "numpy.random", "numpy.fft", "numpy.polynomial", "math", "cmath",
             "itertools", "functools", "collections", "dataclasses", "typing", "fractions",
             "decimal", "statistics", "random", "colorsys", "re", "string", "heapq", "bisect",
             "operator", "copy", "warnings", "json")

#: Set to "1" in the server's environment when the bundle has shader exercises.
SHADERS_ENV = "LABKIT_GRADE_SHADERS"

_CELL = "<your cell>"
_GRACE_SECONDS = 5.0  # past the exercise's limit, the server kills a child by itself
_MEMORY_MESSAGE = encode({"memory": "ran out of memory (MemoryError)"})


def _preload(shaders: bool) -> list[str]:
    loaded = []
    for name in PRELOADED:
        try:
            importlib.import_module(name)
            loaded.append(name)
        except Exception:  # a module this Python lacks
            continue
    if shaders:  # a shader server's children render the exercises' scenes
        try:
            from labkit.grading.registry import all_exercises

            # labkit's and the bundle's course's (LABKIT_COURSE), found before any fork:
            # a child, in its sandbox, looks them up here and reads no file for them
            _SHADER_EXERCISES.update((i, e) for i, e in all_exercises().items()
                                     if e.glsl is not None)
        except Exception as exc:  # said in the greeting: the grader refuses to go on
            _SHADER_EXERCISES.clear()
            _SHADER_EXERCISES[_LOAD_ERROR] = f"{type(exc).__name__}: {exc}"[:500]
    return loaded


#: A shader server's exercises, by id (see :func:`_preload`); why they could not be
#: loaded under :data:`_LOAD_ERROR`.
_SHADER_EXERCISES: dict[str, Any] = {}
_LOAD_ERROR = " load error"


def _error_text(exc: BaseException) -> str:
    """`exc` as scoring reports it, located in the student's cell."""
    return error_text(exc, _CELL)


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
           abi: int, uid: int | None, outer_layers: list[str], seccomp: bytes | str,
           shaders: bool) -> None:
    try:
        layers = enter_sandbox(workdir, memory_mb=request["memory_mb"],
                               cpu_seconds=request["cpu_seconds"], fsize_mb=request["fsize_mb"],
                               readable=readable, abi=abi, uid=uid, seccomp=seccomp)
        os.environ["HOME"] = workdir  # its user id has no home (PyVista asks for one)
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
    if shaders:  # the GLSL the grader read from the cell; no student Python runs here
        function = _shader(task["exercise"], task["glsl"])
        _send(sock, {"defined": callable(function), "cell_error": None})
    else:
        function = _run_cell(sock, task)
        if function is _ENDED:
            return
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


_ENDED: Any = object()  # the cell ended the run


def _run_cell(sock: socket.socket, task: dict[str, Any]) -> Any:
    """Put the stand-in labkit in place, run the student's cell, report what it defined.

    Returns the function it defined, or :data:`_ENDED`.
    """

    def call_block(block: str, args: tuple, kwargs: dict) -> tuple[str, Any]:
        _send(sock, {"block": block, "call": [args, kwargs]})
        reply = decode(recv_message(sock), max_values=None)
        return reply["kind"], reply["value"]

    install_stand_in(task.get("blocks") or (), call_block, graded=task.get("exercise") or
                     task["function"])
    namespace: dict[str, Any] = {"__name__": "__main__", "__builtins__": builtins, "np": np}
    cell_error = None
    try:
        exec(compile(task["source"], _CELL, "exec"), namespace)
    except SystemExit as exc:
        _send(sock, {"crashed": f"your cell called sys.exit({_short_repr(exc.code)})"})
        return _ENDED
    except MemoryError:
        send_message(sock, _MEMORY_MESSAGE)
        return _ENDED
    except BaseException as exc:
        cell_error = _error_text(exc)
    function = namespace.get(task["function"])
    _send(sock, {"defined": callable(function), "cell_error": cell_error})
    return function


def _shader(exercise_id: str, source: Any) -> Any:
    """Bind the student's GLSL to the exercise's renderer (None if not a string).

    This runs in a shader server's child, where no student Python runs.
    """
    from labkit.grading.shader_exercise import student_function

    if not isinstance(source, str) or exercise_id not in _SHADER_EXERCISES:
        return None
    return student_function(_SHADER_EXERCISES[exercise_id], source)


def _prepare_rendering() -> str:
    """With ``LABKIT_GRADE_SHADERS=1``: make this server ready to render in its children."""
    if os.environ.get(SHADERS_ENV) != "1":
        return ""
    try:
        from labkit.grading.exercises._prepare_rendering import prepare_rendering

        prepare_rendering()
    except Exception as exc:  # the shader exercises will report that they cannot render
        return f"cannot render: {_error_text(exc)}"
    return "ready"


def _isolation(abi: int, uid: int | None, seccomp: bytes | str, hidden: str | None,
               mounts: str | None, shaders: bool, *, closed: bool = False
               ) -> dict[str, str | None]:
    """Name, for each thing a child must not do, what is missing to stop it.

    None where a layer stops it, else what is missing and how to get it (``labkit grade``
    refuses to start on such a machine unless told to accept a weaker sandbox). `closed`:
    labkit's folder is closed to the children's user (a disposable container may make it
    so, e.g. Gradescope's).
    """
    landlock = abi > 0
    filtered = not isinstance(seccomp, str)
    why_uid = "run labkit grade as root (each child then has a user id of its own)"
    why_landlock = "a Linux kernel with Landlock (5.13 or later, enabled in the LSM list)"
    why_seccomp = "libseccomp and the pyseccomp package (pip install pyseccomp)"
    return {
        "files": None if landlock or uid is not None else
        f"nothing isolates the machine's files: needs {why_landlock}, or to {why_uid}",
        "metadata": None if uid is not None or filtered else
        f"nothing stops chmod, chown or utime on the machine's files: needs {why_seccomp}, "
        f"or to {why_uid}",
        "labkit": None if shaders or landlock or closed or (hidden is None and not mounts) else
        f"labkit's own files (its references) are readable: needs {why_landlock}, or to "
        f"{why_uid}",
    }


def _child_end(status: int, usage: Any) -> dict[str, Any]:
    """Return how a child ended, the message its handle reads: memory, CPU, signal or code."""
    end: dict[str, Any] = {"maxrss_kb": int(usage.ru_maxrss),
                           "cpu_seconds": usage.ru_utime + usage.ru_stime}
    if os.WIFSIGNALED(status):
        end["signal"] = os.WTERMSIG(status)
    else:
        end["code"] = os.waitstatus_to_exitcode(status)
    return end


def _await_child(pid: int, control: socket.socket, limit: float) -> bool:
    """Wait until the child ends; kill it past `limit` s or when the grader says so.

    False if the grader went away.

    The grader enforces the time limit itself (it asks for the kill); the limit here is
    for when it cannot, e.g. it was killed while a child slept: the child must not
    outlive it for long.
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
                if not control.recv(1, socket.MSG_PEEK):  # the grader is gone
                    _kill_group(pid)
                    os.wait4(pid, 0)
                    return False
                recv_message_with_fds(control)  # mid-run, the grader asks only this:
                _kill_group(pid)  # "kill it" (its process ids are this namespace's)
    finally:
        os.close(pidfd)


def _kill_group(pid: int) -> None:
    try:
        os.killpg(pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def serve(control: socket.socket, namespaces: str = "no-namespaces (not asked for)",
          mounts: str | None = "not asked for", key: int | None = None) -> None:
    """Answer the grader's requests on `control` until it closes the connection.

    `namespaces` and `mounts` say how :func:`main` set the server up (``mounts``: None
    when it has a mount namespace of its own, else why not); `key` makes the children's
    user id (the server's process id on the machine).
    """
    shaders = os.environ.get(SHADERS_ENV) == "1"
    loaded = _preload(shaders)
    rendering = _prepare_rendering()
    readable = readable_roots(hide_labkit=not shaders)
    abi = landlock_abi()
    hidden = None
    if not mounts:  # root, in a mount namespace of its own
        if not shaders:  # labkit's files, references included, out of every child's reach
            hidden = hide_folder(labkit_folder())
        open_to_children([*readable, os.getcwd()])  # a Python (or scratch) under /root
    uid, uid_layer = own_uid(readable, os.getpid() if key is None else key)
    try:
        seccomp: bytes | str = compile_filter(None)
    except OSError as exc:
        seccomp = exc.strerror or str(exc)
    outer = [namespaces, *([uid_layer] if uid is None else [])]
    if not shaders:
        outer.append("labkit-hidden" if hidden is None and not mounts else
                     f"no-labkit-hidden ({hidden or mounts})")
    outer.append(f"no-disk-quota ({mounts})" if mounts else "")
    gc.collect()
    gc.freeze()  # children then share the preloaded pages instead of copying them
    with open("/proc/self/status") as f:
        rss_kb = next((int(line.split()[1]) for line in f if line.startswith("VmRSS")), 0)
    send_message(control, encode({"ready": True, "pid": os.getpid(), "landlock": abi,
                                  "rss_kb": rss_kb, "preloaded": loaded,
                                  "vtk_loaded": "vtk" in sys.modules or "vtkmodules" in sys.modules,
                                  "rendering": rendering, "shaders": shaders,
                                  "exercises_error": _SHADER_EXERCISES.get(_LOAD_ERROR),
                                  "labkit_modules": sorted(m for m in sys.modules
                                                           if m.split(".")[0] == "labkit"),
                                  "isolation": _isolation(
                                      abi, uid, seccomp, hidden, mounts, shaders,
                                      closed=uid is not None and not open_to_others(
                                          labkit_folder())),
                                  "pid_namespace": not namespaces.startswith("no-")}))
    base = os.getcwd()
    while True:
        try:
            payload, fds = recv_message_with_fds(control)
        except (EOFError, ConnectionError):
            return
        request = decode(payload)
        if not fds:
            continue  # a kill that came after its child had ended
        workdir = tempfile.mkdtemp(prefix="task-", dir=base)
        if uid is not None:
            os.chown(workdir, uid, uid)
        layers = [layer for layer in outer if layer]
        quota = not mounts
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
                os.setpgid(0, 0)
                _child(socket.socket(fileno=fds[0]), workdir, request, readable, abi, uid,
                       layers, seccomp, shaders)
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
        end = _child_end(status, usage)
        end["disk_full"] = release_folder(workdir, quota)
        send_message(control, encode(end))


def main(fd: int) -> None:
    """Run the server's process: namespaces first (root), then :func:`serve`.

    In its own network, IPC, mount and process-id namespaces, the server forks once:
    the child is process 1 of the new namespace and serves; this process waits for it.
    Each exercise's child then has no network, System V IPC apart from the machine's,
    and sees no process but the server's (and its mounts never reach the machine).
    """
    control = socket.socket(fileno=fd)
    key = os.getpid()  # this process's id on the machine: the children's uid is made of it
    entered, namespaces = enter_namespaces()
    mounts = private_mounts()
    if entered:
        server = os.fork()
        if server:
            control.close()
            _, status = os.waitpid(server, 0)
            os._exit(os.waitstatus_to_exitcode(status) & 0xFF)
        set_parent_death_signal()
    serve(control, namespaces, mounts, key)


if __name__ == "__main__":
    main(int(sys.argv[1]))
