"""The limits a sandboxed child puts on itself before it runs student code.

Applied in the forked child, in this order, and never undone:

1. namespaces, entered once by its fork server (:func:`enter_namespaces`, root only):
   a network of its own (no interface but a loopback that is down: nothing is
   reachable), System V IPC apart from the machine's (gone with the server) and process
   ids of its own (the server is process 1 there; nothing else of the machine is seen);
2. resource limits: CPU seconds, address space (memory), file size (output floods),
   processes, no core dumps;
3. when running as root: a user id of its own (so the kernel itself refuses calls on
   any other process, and the process limit binds) and every capability dropped;
4. ``no_new_privs`` and a Landlock ruleset (Linux ≥ 5.13): read-only access to the
   Python installation and labkit, full access to its own fresh working directory only,
   no TCP, no signals to processes outside the sandbox. The autograder's folder is in
   none of these, so it cannot be read even by name;
5. a seccomp allow-list (:mod:`labkit.grading.autograde._sandbox_seccomp`).

Linux only (it forks); each layer that the kernel (or the grader's user) lacks is
skipped and reported as ``no-<layer> (why)``, so the grader can say what protected a
run.
"""

from __future__ import annotations

import ctypes
import os
import resource
import struct
import sys
from collections.abc import Iterable
from pathlib import Path

from labkit.grading.autograde._sandbox_seccomp import load_filter

__all__ = ["enter_namespaces", "enter_sandbox", "labkit_folder", "landlock_abi", "open_to_others",
           "own_uid", "readable_roots", "set_parent_death_signal"]

_SYS_LANDLOCK = {"x86_64": (444, 445, 446), "aarch64": (444, 445, 446)}
_CLONE_NEWNET, _CLONE_NEWIPC, _CLONE_NEWPID = 0x40000000, 0x08000000, 0x20000000
_PR_SET_NO_NEW_PRIVS = 38
_PR_SET_PDEATHSIG = 1
_PR_CAPBSET_DROP = 24
_PR_SET_SECUREBITS = 28
_PR_CAP_AMBIENT = 47
_PR_CAP_AMBIENT_CLEAR_ALL = 4
_SECBIT_NOROOT_ALL = 0x1 | 0x2 | 0x4 | 0x8  # NOROOT, its lock, NO_SETUID_FIXUP, its lock
_CAP_VERSION_3 = 0x20080522
#: Each fork server's children run as this plus its process id on the machine (root).
UID_BASE = 1_500_000_000

# Landlock access rights (linux/landlock.h)
_FS_EXECUTE, _FS_WRITE_FILE, _FS_READ_FILE, _FS_READ_DIR = 1, 2, 4, 8
_FS_TRUNCATE = 1 << 14
_READ = _FS_EXECUTE | _FS_READ_FILE | _FS_READ_DIR

_libc = ctypes.CDLL(None, use_errno=True)
if sys.platform.startswith("linux"):
    _libc.syscall.restype = ctypes.c_long
    _libc.prctl.restype = ctypes.c_int


def landlock_abi() -> int:
    """Return the kernel's Landlock ABI version, 0 where Landlock is missing or disabled.

    ``LABKIT_GRADE_NO_LANDLOCK=1`` in the fork server's environment also gives 0 (the
    tests use it to check that grading degrades gracefully on such kernels).
    """
    if os.environ.get("LABKIT_GRADE_NO_LANDLOCK") == "1":
        return 0
    numbers = _SYS_LANDLOCK.get(os.uname().machine)
    if numbers is None:
        return 0
    version = _libc.syscall(numbers[0], None, ctypes.c_size_t(0), ctypes.c_uint32(1))
    return max(int(version), 0)


def labkit_folder() -> str:
    """Return the folder of labkit's package (its modules, references included)."""
    import labkit

    return os.path.realpath(Path(labkit.__file__).parent)


def readable_roots(*, hide_labkit: bool = True) -> list[str]:
    """List the folders (and files) a sandboxed child may read.

    That is the Python installation, without labkit's own package when `hide_labkit` (where
    labkit is installed inside the installation, the folders around it are listed one by one
    instead).
    """
    roots = {sys.prefix, sys.base_prefix, sys.exec_prefix, sys.base_exec_prefix, "/usr",
             "/lib", "/lib64", "/etc/ld.so.cache", "/etc/localtime"}
    if not hide_labkit:
        roots.add(labkit_folder())
    for entry in sys.path:
        if entry and os.path.isdir(entry) and any(
                os.path.realpath(entry).startswith(os.path.realpath(p) + os.sep)
                for p in (sys.prefix, sys.base_prefix)):
            roots.add(entry)
    found = sorted({os.path.realpath(p) for p in roots if os.path.exists(p)})
    return _without(found, labkit_folder()) if hide_labkit else found


def _without(roots: list[str], hidden: str) -> list[str]:
    """Return `roots` with `hidden` left out.

    A root that holds it is replaced by what lies beside each folder on the way down to it
    (Landlock can only allow, never deny).
    """
    kept: set[str] = set()
    for root in roots:
        if hidden == root:
            continue
        if not hidden.startswith(root + os.sep):
            kept.add(root)
            continue
        folder = root
        for part in Path(os.path.relpath(hidden, root)).parts:
            try:
                names = os.listdir(folder)
            except OSError:
                names = []
            kept.update(os.path.join(folder, n) for n in names if n != part)
            folder = os.path.join(folder, part)
    inside = {p for p in kept if p == hidden or p.startswith(hidden + os.sep)}
    return sorted(kept - inside)


def _set_limits(memory_mb: float, cpu_seconds: float, fsize_mb: float) -> None:
    with open("/proc/self/statm") as f:
        virtual = int(f.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
    address_space = virtual + int(memory_mb * 2**20)
    cpu = int(cpu_seconds + 0.999) + 1  # the wall-clock limit normally ends it first
    fsize = int(fsize_mb * 2**20)
    resource.setrlimit(resource.RLIMIT_AS, (address_space, address_space))
    resource.setrlimit(resource.RLIMIT_CPU, (cpu, cpu + 1))
    resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    resource.setrlimit(resource.RLIMIT_NPROC, (1, 1))


def own_uid(readable: Iterable[str], key: int) -> tuple[int | None, str]:
    """Return the user id this fork server's children take, or None and why not.

    It is made of `key`, unique on the machine while the server runs.

    Only root can change user; the folders student code reads must then be readable by
    any user (a Python installation normally is).
    """
    if os.geteuid() != 0:
        return None, "no-own-uid (the grader does not run as root)"
    for root in readable:
        if not open_to_others(root):
            return None, f"no-own-uid ({root} is not readable by other users)"
    return UID_BASE + key, "own-uid"


def open_to_others(path: str) -> bool:
    """Tell whether any user can read `path`.

    Every folder above it must be searchable by others (``/root`` usually is not, and a
    Python installed under it then is not either).
    """
    path = os.path.realpath(path)
    try:
        mode = os.stat(path).st_mode
        folders = [os.stat(p).st_mode for p in Path(path).parents]
    except OSError:
        return False
    need = 0o005 if os.path.isdir(path) else 0o004
    return mode & need == need and all(m & 0o001 for m in folders)


def enter_namespaces() -> tuple[bool, str]:
    """Unshare network, IPC and process ids (the fork server, once); True when done.

    A new process-id namespace takes effect for the caller's next child, which is
    process 1 there. Needs root (no user namespace is made).
    """
    if os.geteuid() != 0:
        return False, "no-namespaces (the grader does not run as root)"
    if _libc.unshare(_CLONE_NEWNET | _CLONE_NEWIPC | _CLONE_NEWPID) != 0:
        error = ctypes.get_errno()
        return False, f"no-namespaces ({os.strerror(error)})"
    return True, "namespaces (net, ipc, pid)"


def set_parent_death_signal() -> None:
    """SIGKILL this process when its parent ends."""
    _libc.prctl(_PR_SET_PDEATHSIG, 9, 0, 0, 0)


def _drop_privileges(uid: int | None) -> list[str]:
    if os.geteuid() != 0:
        return []
    _libc.prctl(_PR_SET_SECUREBITS, _SECBIT_NOROOT_ALL, 0, 0, 0)
    for cap in range(64):
        if _libc.prctl(_PR_CAPBSET_DROP, cap, 0, 0, 0) != 0:
            break
    _libc.prctl(_PR_CAP_AMBIENT, _PR_CAP_AMBIENT_CLEAR_ALL, 0, 0, 0)
    layers = []
    if uid is not None:
        os.setgroups([])
        os.setresgid(uid, uid, uid)
        os.setresuid(uid, uid, uid)
        layers.append("own-uid")
    header = (ctypes.c_uint32 * 2)(_CAP_VERSION_3, 0)
    data = (ctypes.c_uint32 * 6)()
    if _libc.capset(header, data) != 0:
        raise OSError(ctypes.get_errno(), "capset failed: " + os.strerror(ctypes.get_errno()))
    return [*layers, "capabilities-dropped"]


def _landlock(abi: int, workdir: str, readable: Iterable[str]) -> None:
    create, add_rule, restrict = _SYS_LANDLOCK[os.uname().machine]
    handled_fs = (1 << 13) - 1
    if abi >= 2:
        handled_fs |= 1 << 13  # REFER
    if abi >= 3:
        handled_fs |= _FS_TRUNCATE
    if abi >= 5:
        handled_fs |= 1 << 15  # IOCTL_DEV
    handled_net = 0b11 if abi >= 4 else 0  # BIND_TCP, CONNECT_TCP: no rules, so no TCP
    scoped = 0b11 if abi >= 6 else 0  # abstract unix sockets and signals stay inside
    attr = struct.pack("=QQQ", handled_fs, handled_net, scoped)[: 8 if abi < 4 else
                                                                  16 if abi < 6 else 24]
    buffer = ctypes.create_string_buffer(attr, len(attr))
    ruleset = _libc.syscall(create, buffer, ctypes.c_size_t(len(attr)), ctypes.c_uint32(0))
    if ruleset < 0:
        raise OSError(ctypes.get_errno(), "landlock_create_ruleset failed")
    file_rights = _FS_EXECUTE | _FS_WRITE_FILE | _FS_READ_FILE | (
        _FS_TRUNCATE if abi >= 3 else 0)
    rules = [(p, _READ) for p in readable] + [(workdir, handled_fs),
                                              ("/dev/null", _FS_READ_FILE | _FS_WRITE_FILE |
                                               (_FS_TRUNCATE if abi >= 3 else 0))]
    for path, allowed in rules:
        try:
            fd = os.open(path, os.O_PATH | os.O_CLOEXEC)
        except OSError:
            continue
        if not os.path.isdir(path):
            allowed &= file_rights
        rule = ctypes.create_string_buffer(struct.pack("=Qi", allowed, fd), 12)
        result = _libc.syscall(add_rule, ctypes.c_int(ruleset), ctypes.c_int(1), rule,
                               ctypes.c_uint32(0))
        os.close(fd)
        if result != 0:
            raise OSError(ctypes.get_errno(), f"landlock_add_rule({path}) failed")
    if _libc.syscall(restrict, ctypes.c_int(ruleset), ctypes.c_uint32(0)) != 0:
        raise OSError(ctypes.get_errno(), "landlock_restrict_self failed")
    os.close(ruleset)


def enter_sandbox(workdir: str, *, memory_mb: float, cpu_seconds: float, fsize_mb: float,
                  readable: Iterable[str], abi: int, uid: int | None = None,
                  seccomp: bytes | str = "not compiled") -> list[str]:
    """Confine the calling (forked) process; return the names of the layers applied.

    `seccomp` is the compiled filter (:func:`~labkit.grading.autograde._sandbox_seccomp.
    compile_filter`), or why there is none.

    The working directory, the resource limits, the user id and
    dropping capabilities and ``no_new_privs`` must succeed (OSError otherwise: the
    caller must then not run student code); Landlock and seccomp are applied where the
    kernel allows, and a ``no-...`` entry in the result says where it did not.
    """
    layers = []
    os.chdir(workdir)  # the process group is the fork server's child's: not left
    _set_limits(memory_mb, cpu_seconds, fsize_mb)
    layers.append("rlimits")
    layers += _drop_privileges(uid)
    if _libc.prctl(_PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0:
        raise OSError(ctypes.get_errno(), "prctl(PR_SET_NO_NEW_PRIVS) failed")
    # The next two depend on the kernel (and a container's seccomp profile); where one
    # cannot be applied, grading goes on and the grader reports which layers held.
    if abi > 0:
        try:
            _landlock(abi, ".", readable)  # by the open cwd: no search rights needed
            layers.append(f"landlock-abi{abi}")
        except OSError as exc:
            layers.append(f"no-landlock ({exc.strerror or exc})")
    else:
        layers.append("no-landlock (kernel without Landlock: files are not isolated)")
    if isinstance(seccomp, str):
        layers.append(f"no-seccomp ({seccomp})")
        return layers
    try:
        load_filter(seccomp)
        layers.append("seccomp-allowlist")
    except OSError as exc:
        layers.append(f"no-seccomp ({exc.strerror or exc})")
    return layers
