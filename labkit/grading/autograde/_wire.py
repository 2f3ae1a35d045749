"""Plain data over a pipe: JSON with tagged numpy arrays, length-prefixed. Never pickle.

What crosses between the trusted grader and the sandboxed child is numbers, strings,
None, booleans, lists, tuples, dicts with string keys and numeric numpy arrays. Anything
else a student's function returns is sent as ``{"__object__": "<type name>"}`` — the
grader sees a type name, never an object whose methods could lie about its value.

The child's side is student-controlled (its code can reach the socket and write raw
frames), so the grader reads at most `limit` bytes per message (what the answer can be)
and :func:`decode` refuses a message with more than :data:`MAX_VALUES` JSON values
before parsing it: decoding costs memory and time in proportion to the bytes read.
Answers therefore travel compactly: a long list of numbers is sent as an array.
"""

from __future__ import annotations

import base64
import binascii
import json
import math
import socket
import struct
import time
from typing import Any

import numpy as np

__all__ = ["MAX_MESSAGE", "MAX_VALUES", "NotPlain", "WireError", "decode", "encode", "recv_message",
           "recv_message_with_fds", "send_message"]

#: The largest message either side accepts (an answer of 64 M float64 values).
MAX_MESSAGE = 768 * 2**20
#: The most JSON values (counted by their separators) a message may hold.
MAX_VALUES = 200_000
_LONG_LIST = 64  # a list of numbers at least this long travels as an array
_HEADER = struct.Struct("!Q")
_DTYPES = frozenset("|b1 |i1 <i2 <i4 <i8 |u1 <u2 <u4 <u8 <f2 <f4 <f8".split())
_MAX_DEPTH = 8


class WireError(ValueError):
    """A message that is not well-formed plain data."""


class NotPlain:
    """Stands for an answer that was not plain data; only its type name crossed."""

    __slots__ = ("type_name",)

    def __init__(self, type_name: str) -> None:
        self.type_name = type_name

    def __repr__(self) -> str:
        return f"<{self.type_name}>"


def _as_array(value: list) -> np.ndarray | None:
    try:
        array = np.array(value)
    except (ValueError, TypeError, OverflowError, RecursionError, MemoryError):
        return None
    return array if array.dtype.kind in "biuf" else None


def _to_tree(value: Any, depth: int, compact: bool = False) -> Any:
    if depth > _MAX_DEPTH:
        return {"__object__": "nested too deeply"}
    if value is None or type(value) in (bool, str):
        return value
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value)
    if compact and isinstance(value, list) and len(value) >= _LONG_LIST:
        array = _as_array(value)
        if array is not None:
            value = array
    if isinstance(value, tuple):
        return {"__tuple__": [_to_tree(v, depth + 1, compact) for v in value]}
    if isinstance(value, list):
        return [_to_tree(v, depth + 1, compact) for v in value]
    if isinstance(value, dict):
        return {"__dict__": [[str(k), _to_tree(v, depth + 1, compact)]
                             for k, v in value.items()]}
    if isinstance(value, np.ndarray) and value.dtype.kind in "biuf":
        # ascontiguousarray makes a 0-d array 1-d: the shape is restored (an answer of
        # shape () must stay a shape () answer, as labkit.check judges it)
        array = np.ascontiguousarray(value, dtype=value.dtype.newbyteorder("<")
                                     if value.dtype.byteorder == ">" else value.dtype
                                     ).reshape(value.shape)
        if array.dtype.str not in _DTYPES:
            array = array.astype(np.float64)
        return {"__nd__": [array.dtype.str, list(array.shape),
                           base64.b64encode(array.tobytes()).decode("ascii")]}
    return {"__object__": type(value).__name__}


def encode(value: Any, *, compact: bool = False) -> bytes:
    """Encode plain data as JSON bytes (NaN and infinities included).

    With `compact`, lists of 64 numbers or more are sent as arrays (the judge treats a
    list of numbers as the array it makes, so nothing changes for grading).

    Examples
    --------
    >>> decode(encode((1, [2.5, None], np.arange(3))))
    (1, [2.5, None], array([0, 1, 2]))
    """
    return json.dumps(_to_tree(value, 0, compact), separators=(",", ":")).encode("utf-8")


def _from_tree(tree: Any, depth: int) -> Any:
    if depth > _MAX_DEPTH + 1:
        raise WireError("message nested too deeply")
    if tree is None or isinstance(tree, (bool, str, int, float)):
        return tree
    if isinstance(tree, list):
        return [_from_tree(v, depth + 1) for v in tree]
    if isinstance(tree, dict) and len(tree) == 1:
        ((tag, body),) = tree.items()
        if tag == "__tuple__" and isinstance(body, list):
            return tuple(_from_tree(v, depth + 1) for v in body)
        if tag == "__dict__" and isinstance(body, list):
            return {str(k): _from_tree(v, depth + 1) for k, v in body}
        if tag == "__object__" and isinstance(body, str):
            return NotPlain(body[:100])
        if tag == "__nd__" and isinstance(body, list) and len(body) == 3:
            dtype, shape, data = body
            if dtype not in _DTYPES or not isinstance(shape, list) or len(shape) > 32 or \
                    not all(isinstance(n, int) and n >= 0 for n in shape):
                raise WireError(f"bad array header {dtype!r} {shape!r}")
            raw = base64.b64decode(data, validate=True)
            if len(raw) != math.prod(shape) * np.dtype(dtype).itemsize:  # exact, no overflow
                raise WireError("array data does not match its shape")
            return np.frombuffer(raw, dtype=dtype).reshape(shape).astype(
                np.dtype(dtype).newbyteorder("="))
    raise WireError(f"unexpected value in message: {str(tree)[:80]}")


def decode(data: bytes, *, max_values: int | None = MAX_VALUES) -> Any:
    """Decode what :func:`encode` wrote; raises :class:`WireError` for anything else.

    A message with more than `max_values` JSON values is refused unparsed (None: no
    limit, for what the trusted grader sends).
    """
    values = data.count(b",") + data.count(b"[") + data.count(b"{")
    if max_values is not None and values > max_values:
        raise WireError(f"message holds {values} values or more; at most {max_values} "
                        "(return an array, not a long list)")
    try:
        tree = json.loads(data)
    except (ValueError, RecursionError) as exc:
        raise WireError(f"message is not JSON: {exc}") from None
    try:
        return _from_tree(tree, 0)
    except WireError:
        raise
    except (ValueError, TypeError, binascii.Error) as exc:
        raise WireError(f"malformed message: {exc}") from None


def send_message(sock: socket.socket, payload: bytes, fds: list[int] | None = None) -> None:
    """Send one length-prefixed message (and optionally file descriptors)."""
    header = _HEADER.pack(len(payload))
    if fds:
        socket.send_fds(sock, [header], fds)
        sock.sendall(payload)
    else:
        sock.sendall(header + payload)


def _recv_exactly(sock: socket.socket, count: int, deadline: float | None) -> bytes:
    chunks = []
    while count:
        if deadline is not None:
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                raise TimeoutError("no answer in time")
            sock.settimeout(remaining)
        chunk = sock.recv(min(count, 1 << 20))
        if not chunk:
            raise EOFError("the other side closed the connection")
        chunks.append(chunk)
        count -= len(chunk)
    return b"".join(chunks)


def recv_message(sock: socket.socket, *, deadline: float | None = None,
                 limit: int = MAX_MESSAGE) -> bytes:
    """Receive one message; `deadline` is a ``time.monotonic()`` value.

    Raises ``TimeoutError`` past the deadline, ``EOFError`` when the peer is gone and
    :class:`WireError` for a message over `limit` bytes.
    """
    (size,) = _HEADER.unpack(_recv_exactly(sock, _HEADER.size, deadline))
    if size > limit:
        raise WireError(f"message of {size} bytes is over the limit of {limit}")
    return _recv_exactly(sock, size, deadline)


def recv_message_with_fds(sock: socket.socket) -> tuple[bytes, list[int]]:
    """Receive a message sent with file descriptors (blocking)."""
    header, fds, _flags, _addr = socket.recv_fds(sock, _HEADER.size, 4)
    if not header:
        raise EOFError("the other side closed the connection")
    if len(header) < _HEADER.size:
        header += _recv_exactly(sock, _HEADER.size - len(header), None)
    (size,) = _HEADER.unpack(header)
    return _recv_exactly(sock, size, None), list(fds)
