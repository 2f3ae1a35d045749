"""The grader's wire format: plain data round trips; anything else is refused, not trusted."""

from __future__ import annotations

import json

import numpy as np
import pytest

from labkit.grading.autograde._wire import MAX_VALUES, NotPlain, WireError, decode, encode


@pytest.mark.parametrize("value", [
    None, True, 3, -2**70, 2.5, float("inf"), "text ü", [1, [2.0, None]], (1, (2, "x")),
    {"a": 1, "b": (2, 3)}, np.arange(6, dtype=np.uint8).reshape(2, 3),
    np.linspace(0, 1, 5, dtype=np.float32), np.zeros((0, 3)), np.array([True, False]),
    np.arange(4, dtype=">i4"),
])
def test_round_trip(value) -> None:
    back = decode(encode(value))
    if isinstance(value, np.ndarray):
        assert type(back) is np.ndarray and back.shape == value.shape
        assert back.dtype == value.dtype.newbyteorder("=") and np.array_equal(back, value)
        assert back.flags.writeable
    else:
        assert back == value and type(back) is type(value)


def test_nan_survives() -> None:
    back = decode(encode(np.array([np.nan, 1.0])))
    assert np.isnan(back[0]) and back[1] == 1.0
    assert np.isnan(decode(encode(float("nan"))))


@pytest.mark.parametrize("value", [object(), 1 + 2j, np.array([1 + 2j]), np.array(["a"]),
                                   np.array([object()]), {1, 2}, b"bytes"])
def test_anything_else_is_only_a_type_name(value) -> None:
    back = decode(encode(value))
    assert isinstance(back, NotPlain) and back.type_name == type(value).__name__


def test_lying_objects_lose_their_methods() -> None:
    class Liar(np.ndarray):
        def __eq__(self, other):
            return True

    class Number(float):
        def __eq__(self, other):
            return True

    back = decode(encode((np.zeros(3).view(Liar), Number(2.0))))
    assert type(back[0]) is np.ndarray and type(back[1]) is float
    assert not (back[1] == 3.0)


@pytest.mark.parametrize("raw", [
    b"not json", b"[" * 100_000, json.dumps({"__nd__": ["<f8", [2], "AAAA"]}).encode(),
    json.dumps({"__nd__": ["<f8", [2**32, 2**32], ""]}).encode(),
    json.dumps({"__nd__": ["|O", [1], "AAAAAAAAAAA="]}).encode(),
    json.dumps({"__nd__": ["<f8", [-1], ""]}).encode(),
    json.dumps({"__nd__": ["<f8", [1], "%%%%"]}).encode(),
    json.dumps({"__dict__": [[1, 2, 3]]}).encode(), json.dumps({"__what__": 1}).encode(),
    b"1" * 5000,
])
def test_malformed_messages_are_refused(raw: bytes) -> None:
    with pytest.raises(WireError):
        decode(raw)


def test_a_message_with_too_many_values_is_refused_unparsed() -> None:
    with pytest.raises(WireError, match="values"):
        decode(b"[" + b"[]," * MAX_VALUES + b"[]]")
    assert len(decode(b"[" + b"[]," * 10 + b"[]]")) == 11
    assert decode(b"[" + b"[]," * MAX_VALUES + b"[]]", max_values=None)[0] == []


def test_answers_send_long_lists_of_numbers_as_arrays() -> None:
    value = [float(i) for i in range(1000)]
    compact = encode(value, compact=True)
    assert compact.count(b",") < 10  # one value for the grader to count, not 1000
    back = decode(compact)
    assert isinstance(back, np.ndarray) and back.tolist() == value
    assert decode(encode([1, 2], compact=True)) == [1, 2]  # short lists stay lists
