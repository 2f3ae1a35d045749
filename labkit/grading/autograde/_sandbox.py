"""The limits a sandboxed worker process puts on itself before it runs student code.

Applied in the forked child, in this order, and never undone:

1. its own process group (so the grader can kill it and anything it started);
2. resource limits: CPU seconds, address space (memory), file size (output floods),
   processes, no core dumps;
3. when running as root: every capability dropped (root without capabilities is bound
   by the process limit and cannot regain them on ``exec``);
4. ``no_new_privs`` and a Landlock ruleset (Linux ≥ 5.13): read-only access to the
   Python installation and labkit, full access to its own fresh working directory only,
   no TCP, no signals to processes outside the sandbox. The autograder's folder is in
   none of these, so it cannot be read even by name;
5. a seccomp filter under which fork, vfork, clone and clone3 kill the process (no
   fork bombs, no threads: the process limit alone does not bind root) and signals to
   other processes, ptrace and cross-process memory access fail.

Linux only (it forks); each layer that the kernel lacks is skipped and reported by
:func:`enter_sandbox`, so the grader can say what protected a run.
"""

from __future__ import annotations

import ctypes
import os
import resource
import struct
import sys
from collections.abc import Iterable
from pathlib import Path

__all__ = ["enter_sandbox", "landlock_abi", "readable_roots"]

_SYS_LANDLOCK = {"x86_64": (444, 445, 446), "aarch64": (444, 445, 446)}
# seccomp, per machine: (audit arch, calls that end the process: clone, fork, vfork,
# clone3; calls that fail: kill, tkill, tgkill, rt_sigqueueinfo, rt_tgsigqueueinfo,
# pidfd_send_signal, ptrace, process_vm_readv, process_vm_writev)
_SECCOMP = {"x86_64": (0xC000003E, (56, 57, 58, 435),
                       (62, 200, 234, 129, 297, 424, 101, 310, 311)),
            "aarch64": (0xC00000B7, (220, 435), (129, 130, 131, 138, 240, 424, 117, 270, 271))}
_PR_SET_SECCOMP, _SECCOMP_MODE_FILTER = 22, 2
_PR_SET_NO_NEW_PRIVS = 38
_PR_CAPBSET_DROP = 24
_PR_SET_SECUREBITS = 28
_PR_CAP_AMBIENT = 47
_PR_CAP_AMBIENT_CLEAR_ALL = 4
_SECBIT_NOROOT_ALL = 0x1 | 0x2 | 0x4 | 0x8  # NOROOT, its lock, NO_SETUID_FIXUP, its lock
_CAP_VERSION_3 = 0x20080522

# Landlock access rights (linux/landlock.h)
_FS_EXECUTE, _FS_WRITE_FILE, _FS_READ_FILE, _FS_READ_DIR = 1, 2, 4, 8
_FS_TRUNCATE = 1 << 14
_READ = _FS_EXECUTE | _FS_READ_FILE | _FS_READ_DIR

_libc = ctypes.CDLL(None, use_errno=True)
if sys.platform.startswith("linux"):
    _libc.syscall.restype = ctypes.c_long
    _libc.prctl.restype = ctypes.c_int


def landlock_abi() -> int:
    """The kernel's Landlock ABI version, 0 where Landlock is missing or disabled.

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


def readable_roots() -> list[str]:
    """The folders a sandboxed worker may read: the Python installation and labkit."""
    import labkit

    roots = {sys.prefix, sys.base_prefix, sys.exec_prefix, sys.base_exec_prefix,
             str(Path(labkit.__file__).resolve().parent), "/usr", "/lib", "/lib64",
             "/etc/ld.so.cache", "/etc/localtime"}
    for entry in sys.path:
        if entry and os.path.isdir(entry) and any(
                os.path.realpath(entry).startswith(os.path.realpath(p) + os.sep)
                for p in (sys.prefix, sys.base_prefix)):
            roots.add(entry)
    return sorted(os.path.realpath(p) for p in roots if os.path.exists(p))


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


def _drop_capabilities() -> bool:
    if os.geteuid() != 0:
        return False
    _libc.prctl(_PR_SET_SECUREBITS, _SECBIT_NOROOT_ALL, 0, 0, 0)
    for cap in range(64):
        if _libc.prctl(_PR_CAPBSET_DROP, cap, 0, 0, 0) != 0:
            break
    _libc.prctl(_PR_CAP_AMBIENT, _PR_CAP_AMBIENT_CLEAR_ALL, 0, 0, 0)
    header = (ctypes.c_uint32 * 2)(_CAP_VERSION_3, 0)
    data = (ctypes.c_uint32 * 6)()
    if _libc.capset(header, data) != 0:
        raise OSError(ctypes.get_errno(), "capset failed: " + os.strerror(ctypes.get_errno()))
    return True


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


class _SockFilter(ctypes.Structure):
    _fields_ = (("code", ctypes.c_uint16), ("jt", ctypes.c_uint8), ("jf", ctypes.c_uint8),
                ("k", ctypes.c_uint32))


class _SockFprog(ctypes.Structure):
    _fields_ = (("len", ctypes.c_ushort), ("filter", ctypes.POINTER(_SockFilter)))


def _seccomp_filter() -> bool:
    """A seccomp filter for what student code has no business doing.

    fork, vfork, clone and clone3 end the process (SIGSYS): the process limit
    (RLIMIT_NPROC) does not bind root, so this is what stops a fork bomb (or a thread)
    whoever runs the grader, at once rather than at the time limit. Signalling other
    processes, ptrace and reading or writing another process's memory fail with EPERM
    (Landlock already confines these where the kernel has it).
    """
    machine = os.uname().machine
    if machine not in _SECCOMP:
        return False
    arch, end, refuse = _SECCOMP[machine]
    load, jeq, jge, ret = 0x20, 0x15, 0x35, 0x06
    allow, kill, eperm = 0x7FFF0000, 0x80000000, 0x00050000 | 1
    program = [(load, 0, 0, 4), (jeq, 1, 0, arch), (ret, 0, 0, kill), (load, 0, 0, 0)]
    if machine == "x86_64":  # the x32 ABI numbers its system calls differently
        program += [(jge, 0, 1, 0x40000000), (ret, 0, 0, kill)]
    for numbers, action in ((end, kill), (refuse, eperm)):
        for number in numbers:  # "if nr == number: return action"
            program += [(jeq, 0, 1, number), (ret, 0, 0, action)]
    program.append((ret, 0, 0, allow))
    filters = (_SockFilter * len(program))(*[_SockFilter(*op) for op in program])
    prog = _SockFprog(len(program), filters)
    if _libc.prctl(_PR_SET_SECCOMP, _SECCOMP_MODE_FILTER, ctypes.byref(prog), 0, 0) != 0:
        raise OSError(ctypes.get_errno(), "prctl(PR_SET_SECCOMP) failed")
    return True


def enter_sandbox(workdir: str, *, memory_mb: float, cpu_seconds: float, fsize_mb: float,
                  readable: Iterable[str], abi: int) -> list[str]:
    """Confine the calling (forked) process; return the names of the layers applied.

    The process group, the working directory, the resource limits, dropping
    capabilities and ``no_new_privs`` must succeed (OSError otherwise: the caller must
    then not run student code); Landlock and seccomp are applied where the kernel
    allows, and a ``no-...`` entry in the result says where it did not.
    """
    layers = []
    try:
        os.setpgid(0, 0)
    except OSError:
        pass  # the fork server already made us a group leader
    os.chdir(workdir)
    _set_limits(memory_mb, cpu_seconds, fsize_mb)
    layers.append("rlimits")
    if _drop_capabilities():
        layers.append("no-capabilities")
    if _libc.prctl(_PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0:
        raise OSError(ctypes.get_errno(), "prctl(PR_SET_NO_NEW_PRIVS) failed")
    # The next two depend on the kernel (and a container's seccomp profile); where one
    # cannot be applied, grading goes on and the grader reports which layers held.
    if abi > 0:
        try:
            _landlock(abi, workdir, readable)
            layers.append(f"landlock-abi{abi}")
        except OSError as exc:
            layers.append(f"no-landlock ({exc.strerror or exc})")
    else:
        layers.append("no-landlock (kernel without Landlock: files are not isolated)")
    try:
        if _seccomp_filter():
            layers.append("seccomp")
    except OSError as exc:
        layers.append(f"no-seccomp ({exc.strerror or exc})")
    return layers
