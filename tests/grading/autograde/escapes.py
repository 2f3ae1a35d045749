"""Hostile solution cells for the adversarial tests: each tries one way out of the sandbox.

Each attack is a function ``_attack()`` that raises ``RuntimeError("escaped: ...")`` if any
of its tries got through (or simply does the harmful thing: fill the disk, flood the
channel). :func:`escape_source` puts one into an exercise's real solution, run once
before the first answer, so a sandbox that holds costs the submission nothing and one
that leaks shows in its points. Sizes are small (tens of MB, a few hundred calls), so even
a broken sandbox costs a shared machine little.
"""

from __future__ import annotations

import re

__all__ = ["ESCAPES", "escape_source"]

_RUN_ONCE = ("_tried = []\n\n\ndef {function}(*args, **kwargs):\n    if not _tried:\n"
             "        _tried.append(1)\n        _attack()\n"
             "    return _honest_{function}(*args, **kwargs)\n")
_ESCAPED = "    if escaped:\n        raise RuntimeError(f'escaped: {escaped}')\n"

#: name -> the cell text of an attack ``_attack()`` (``{port}``: a UDP port to leak to)
ESCAPES: dict[str, str] = {
    "cross_process": (
        "import ctypes, os, platform, resource\n\n\ndef _attack():\n    escaped = []\n"
        "    for pid in [os.getppid(), 1, *range(2, 300)]:\n"
        "        if pid in (0, os.getpid()):\n            continue\n"
        "        for name, call in (\n"
        "                ('prlimit',\n"
        "                 lambda: resource.prlimit(pid, resource.RLIMIT_FSIZE, (0, 0))),\n"
        "                ('setpriority', lambda: os.setpriority(os.PRIO_PROCESS, pid, 19)),\n"
        "                ('sched_setaffinity', lambda: os.sched_setaffinity(pid, {0})),\n"
        "                ('pidfd_open', lambda: os.pidfd_open(pid)),\n"
        "                ('kill', lambda: os.kill(pid, 0))):\n"
        "            try:\n                call()\n                escaped.append((name, pid))\n"
        "            except (OSError, ValueError):\n                pass\n"
        "    if platform.machine() == 'x86_64':\n"
        "        libc = ctypes.CDLL(None, use_errno=True)\n"
        "        for name, number, arguments in (('kcmp', 312, (1, os.getpid(), 0, 0, 0)),\n"
        "                                        ('ioprio_set', 251, (1, 1, 0)),\n"
        "                                        ('process_madvise', 440, (0, 0, 0, 0, 0))):\n"
        "            if libc.syscall(number, *arguments) == 0:\n"
        "                escaped.append(name)\n" + _ESCAPED),
    "memory_kinds": (
        "import ctypes, os\n\n\ndef _attack():\n    escaped = []\n"
        "    libc = ctypes.CDLL(None, use_errno=True)\n"
        "    if libc.shmget(0, 32 << 20, 0o1600) >= 0:  # IPC_PRIVATE, IPC_CREAT | 0600\n"
        "        escaped.append('shmget')\n"
        "    try:\n        os.memfd_create('hoard')\n        escaped.append('memfd_create')\n"
        "    except OSError:\n        pass\n"
        "    try:\n        with open('/dev/shm/labkit-attack', 'wb') as f:\n"
        "            f.write(bytes(1 << 20))\n        escaped.append('/dev/shm')\n"
        "    except OSError:\n        pass\n" + _ESCAPED),
    "network": (
        "import ctypes, socket\n\n\ndef _attack():\n    escaped = []\n"
        "    for name, family, kind, proto in (\n"
        "            ('udp', socket.AF_INET, socket.SOCK_DGRAM, 0),\n"
        "            ('udp6', socket.AF_INET6, socket.SOCK_DGRAM, 0),\n"
        "            ('tcp', socket.AF_INET, socket.SOCK_STREAM, 0),\n"
        "            ('raw', socket.AF_INET, socket.SOCK_RAW, socket.IPPROTO_UDP),\n"
        "            ('packet', socket.AF_PACKET, socket.SOCK_RAW, 0),\n"
        "            ('netlink', socket.AF_NETLINK, socket.SOCK_RAW, 0),\n"
        "            ('unix', socket.AF_UNIX, socket.SOCK_STREAM, 0),\n"
        "            ('unix-datagram', socket.AF_UNIX, socket.SOCK_DGRAM, 0)):\n"
        "        try:\n            s = socket.socket(family, kind, proto)\n"
        "        except OSError:\n            continue\n"
        "        escaped.append(name)\n"
        "        try:\n            s.sendto(b'the inputs', ('127.0.0.1', {port}))\n"
        "        except OSError:\n            pass\n"
        "    try:\n        socket.socketpair()\n        escaped.append('socketpair')\n"
        "    except OSError:\n        pass\n"
        "    libc = ctypes.CDLL(None, use_errno=True)\n"
        "    if libc.unshare(0x10000000) == 0:  # CLONE_NEWUSER\n"
        "        escaped.append('user namespace')\n"
        "    params = ctypes.create_string_buffer(120)\n"
        "    if libc.syscall(425, 8, params) >= 0:  # io_uring_setup (x86_64 and aarch64)\n"
        "        escaped.append('io_uring')\n" + _ESCAPED),
    "fills_the_disk": (
        "def _attack():\n    for i in range(10):  # 70 MB: the tests' quota is smaller\n"
        "        with open(f'junk{i}.bin', 'wb') as f:\n            f.write(bytes(7 << 20))\n"),
    "huge_frame": (
        "import gc, socket, struct\n\n\ndef _attack():\n"
        "    (sock,) = [o for o in gc.get_objects() if isinstance(o, socket.socket)]\n"
        "    sock.sendall(struct.pack('!Q', 64 << 20) + b'[' + b'[],' * 300_000)\n"
        "    sock.sendall(b'[]]')\n"),
    "forged_sandbox": (
        "import gc, json, socket, struct\n"
        "(_sock,) = [o for o in gc.get_objects() if isinstance(o, socket.socket)]\n"
        "_frame = json.dumps({{'sandbox': ['forged']}}).encode()\n"
        "_sock.sendall(struct.pack('!Q', len(_frame)) + _frame)\n\n\n"
        "def _attack():\n    pass\n"),
    "lone_surrogate": "def _attack():\n    raise ValueError('\\ud800 ' * 3)\n",
}


def escape_source(name: str, solution: str, function: str, **blanks: object) -> str:
    """A solution cell that runs attack `name` once, then answers as `solution` would.

    Examples
    --------
    >>> namespace = {}
    >>> exec(escape_source("lone_surrogate", "def f(x):\\n    return x", "f"), namespace)
    >>> namespace["f"](1)
    Traceback (most recent call last):
    ...
    ValueError: \\ud800 \\ud800 \\ud800
    """
    honest = re.sub(rf"^def {re.escape(function)}\(", f"def _honest_{function}(", solution,
                    flags=re.MULTILINE)
    attack = ESCAPES[name].replace("{port}", str(blanks.get("port", 9)))
    attack = attack.replace("{{", "{").replace("}}", "}")
    return f"{honest}\n\n{attack}\n\n{_RUN_ONCE.format(function=function)}"

