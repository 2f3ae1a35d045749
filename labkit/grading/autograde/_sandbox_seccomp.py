"""The system calls student code may make: an allow-list, compiled by libseccomp.

Everything not listed fails with ``EPERM``; starting a process or a thread (``fork``,
``vfork``, ``clone``, ``clone3``) ends the process with ``SIGSYS``, so a fork bomb stops at
once, whoever runs the grader. What is listed is what Python, numpy and labkit need to
compute on their own: memory, files (which Landlock confines), time, signals to itself,
and reading or writing sockets it already has. So there is no new socket of any family
(no UDP, raw, packet, netlink or unix socket), no System V IPC and no ``memfd`` (memory
the address-space limit does not count), no ``io_uring``, no namespaces (``unshare``,
``setns``), no ``execve``, no ``mount``, no ``ptrace`` and no call that names another
process: ``prlimit64``, ``setpriority``, ``sched_*`` and the signal calls are allowed only
on the process itself, and ``pidfd_*``, ``kcmp``, ``process_madvise``,
``process_vm_readv/writev``, ``ioprio_set`` and ``migrate_pages`` not at all. Nor is any
call that changes a file's metadata (``chmod``, ``chown``, ``utime`` and their variants,
extended attributes): Landlock governs reading, writing, linking, renaming and
truncating, but not these, so without the filter's word they would reach any file the
child's user owns.

The filter is built with `pyseccomp <https://pypi.org/project/pyseccomp/>`_ (ctypes
over the system's ``libseccomp.so.2``), which knows each machine's system-call numbers,
once in the fork server (:func:`compile_filter`); each child loads the compiled
program with one ``prctl`` (:func:`load_filter`).
"""

from __future__ import annotations

import ctypes
import errno
import os

try:  # loaded in the fork server: it looks for the library, which a child could not
    import pyseccomp as _sc
    _MISSING = ""
except (ImportError, OSError) as exc:  # no pyseccomp, or no libseccomp.so.2 under it
    _sc, _MISSING = None, f"libseccomp is not available ({exc})"

__all__ = ["ALLOWED", "compile_filter", "load_filter"]

#: Calls allowed whatever their arguments.
ALLOWED = (
    # memory
    "brk", "mmap", "munmap", "mprotect", "mremap", "madvise", "msync", "mincore", "mlock",
    "munlock", "membarrier",
    # files and folders (Landlock decides which)
    "read", "write", "pread64", "pwrite64", "readv", "writev", "preadv", "pwritev",
    "preadv2", "pwritev2", "open", "openat", "openat2", "close", "close_range", "lseek",
    "stat", "fstat", "lstat", "newfstatat", "statx", "statfs", "fstatfs", "access",
    "faccessat", "faccessat2", "readlink", "readlinkat", "getcwd", "getdents", "getdents64",
    "chdir", "fchdir", "mkdir", "mkdirat", "rmdir", "unlink", "unlinkat", "rename",
    "renameat", "renameat2", "link", "linkat", "symlink", "symlinkat", "truncate",
    "ftruncate", "fallocate", "fsync", "fdatasync", "umask", "fadvise64", "flock", "fcntl",
    "dup", "dup2", "dup3", "pipe", "pipe2", "copy_file_range", "sendfile", "splice", "tee",
    # sockets it already has (it cannot make new ones)
    "recvfrom", "recvmsg", "recvmmsg", "sendto", "sendmsg", "sendmmsg", "shutdown",
    "getsockname", "getpeername", "getsockopt",
    # waiting
    "poll", "ppoll", "select", "pselect6", "epoll_create", "epoll_create1", "epoll_ctl",
    "epoll_wait", "epoll_pwait", "epoll_pwait2", "eventfd", "eventfd2", "futex",
    "futex_waitv", "nanosleep", "clock_nanosleep", "sched_yield",
    # time and timers (its own)
    "clock_gettime", "clock_getres", "gettimeofday", "time", "times", "alarm", "getitimer",
    "setitimer", "timer_create", "timer_settime", "timer_gettime", "timer_getoverrun",
    "timer_delete", "timerfd_create", "timerfd_settime", "timerfd_gettime",
    # signals, handled by itself
    "rt_sigaction", "rt_sigprocmask", "rt_sigreturn", "rt_sigpending", "rt_sigtimedwait",
    "rt_sigsuspend", "sigaltstack", "signalfd", "signalfd4", "pause", "restart_syscall",
    # about itself
    "getpid", "getppid", "gettid", "getuid", "geteuid", "getgid", "getegid", "getgroups",
    "getresuid", "getresgid", "getpgrp", "getsid", "uname", "sysinfo", "getrusage",
    "getrlimit", "getrandom", "getcpu", "set_robust_list", "get_robust_list", "rseq",
    "set_tid_address", "arch_prctl", "sched_getparam", "sched_getscheduler",
    "sched_get_priority_max", "sched_get_priority_min", "capget",
    # the end
    "exit", "exit_group",
)

# ioctl requests a Python program makes on its own files (asm-generic numbers)
_IOCTLS = (0x5401, 0x5413, 0x541B, 0x5421, 0x5450, 0x5451)  # TCGETS TIOCGWINSZ FIONREAD
#                                                              FIONBIO FIONCLEX FIOCLEX
_PR_GET_NAME, _PR_SET_NAME, _PR_GET_DUMPABLE = 16, 15, 3
_PRIO_PROCESS = 0
_PR_SET_SECCOMP, _SECCOMP_MODE_FILTER = 22, 2


def compile_filter(me: int | None) -> bytes:
    """Compile the filter as a BPF program for the process whose id is `me`.

    `me` None means unknown, and then the process may not signal itself either.

    Raises
    ------
    OSError
        When libseccomp is missing; the caller then reports the layer as missing.
    """
    sc = _sc
    if sc is None:
        raise OSError(errno.ENOSYS, _MISSING)
    rules = sc.SyscallFilter(sc.ERRNO(errno.EPERM))
    for name in ALLOWED:
        try:
            rules.add_rule(sc.ALLOW, name)
        except OSError:  # a call this machine does not have (e.g. open on aarch64)
            continue
    for name in ("fork", "vfork", "clone", "clone3"):
        try:
            rules.add_rule(sc.KILL_PROCESS, name)
        except OSError:
            continue
    for request in _IOCTLS:
        rules.add_rule(sc.ALLOW, "ioctl", sc.Arg(1, sc.EQ, request))
    for option in (_PR_GET_NAME, _PR_SET_NAME, _PR_GET_DUMPABLE):
        rules.add_rule(sc.ALLOW, "prctl", sc.Arg(0, sc.EQ, option))
    # calls that name a process: only itself (0 means "the caller" for most of them)
    for name in ("prlimit64", "sched_getaffinity", "sched_setaffinity", "getpgid",
                 "sched_getattr"):
        for pid in {0, me} - {None}:
            rules.add_rule(sc.ALLOW, name, sc.Arg(0, sc.EQ, pid))
    for name in ("getpriority", "setpriority"):
        rules.add_rule(sc.ALLOW, name, sc.Arg(0, sc.EQ, _PRIO_PROCESS), sc.Arg(1, sc.EQ, 0))
    if me is not None:
        for name in ("kill", "tkill", "rt_sigqueueinfo"):
            rules.add_rule(sc.ALLOW, name, sc.Arg(0, sc.EQ, me))
        for name in ("tgkill", "rt_tgsigqueueinfo"):
            rules.add_rule(sc.ALLOW, name, sc.Arg(0, sc.EQ, me), sc.Arg(1, sc.EQ, me))
    read, write = os.pipe()
    try:
        with os.fdopen(write, "wb", closefd=False) as target:
            rules.export_bpf(target)
        os.close(write)
        write = -1
        chunks = []
        while chunk := os.read(read, 1 << 16):
            chunks.append(chunk)
    finally:
        os.close(read)
        if write >= 0:
            os.close(write)
    return b"".join(chunks)


class _SockFprog(ctypes.Structure):
    _fields_ = (("len", ctypes.c_ushort), ("filter", ctypes.c_void_p))


def load_filter(program: bytes) -> None:
    """Load a program from :func:`compile_filter` into the calling process, for good.

    ``no_new_privs`` must already be set.
    """
    buffer = ctypes.create_string_buffer(program, len(program))
    prog = _SockFprog(len(program) // 8, ctypes.cast(buffer, ctypes.c_void_p))
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.prctl(_PR_SET_SECCOMP, _SECCOMP_MODE_FILTER, ctypes.byref(prog), 0, 0) != 0:
        error = ctypes.get_errno()
        raise OSError(error, f"prctl(PR_SET_SECCOMP) failed: {os.strerror(error)}")
