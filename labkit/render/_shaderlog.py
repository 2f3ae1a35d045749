"""Turning VTK's shader log into a ShaderError that quotes the offending lines."""

from __future__ import annotations

import re

from labkit._errors import ShaderError
from labkit.render._vtklog import errors

__all__ = ["raise_for_shader_errors"]

# Mesa writes "0:172(21): error: ..."; NVIDIA "0(172) : error C1008: ..."; both mean line 172.
_MESSAGE = re.compile(
    r"^\s*\d+[:(](?P<line>\d+)\)?(?:\(\d+\))?\s*:\s*(?P<text>.*(?:error|ERROR).*)$", re.M)
_NUMBERED = re.compile(r"^(\d+): ?(.*)$", re.M)


def _stage(source: str) -> str:
    return "vertex" if "gl_Position" in source else "fragment"


def raise_for_shader_errors(text: str, *, context: str = "") -> None:
    """Raise ShaderError if `text` (VTK's output) reports a compile or link failure."""
    blocks = [body for file, body in errors(text) if "vtkShaderProgram" in file]
    if not blocks:
        return
    source = ""
    messages: list[tuple[int | None, str]] = []
    for body in blocks:
        body = re.sub(r"^vtkShaderProgram \(0x[0-9a-f]+\): ", "", body)
        if _NUMBERED.match(body) and body.startswith("1: "):
            source = body
            continue
        found: list[tuple[int | None, str]] = [
            (int(m["line"]), m["text"].strip()) for m in _MESSAGE.finditer(body)]
        messages.extend(found or [(None, body.strip())])
    lines = dict((int(n), code) for n, code in _NUMBERED.findall(source))
    quoted = []
    for number, message in messages:
        quoted.append(f"  {message}")
        if number is not None and number in lines:
            for n in range(max(1, number - 1), number + 2):
                if n in lines:
                    marker = ">>" if n == number else "  "
                    quoted.append(f"    {marker} {n:4d} | {lines[n]}")
    where = f" in {context}" if context else ""
    stage = _stage(source) if source else "shader"
    raise ShaderError(f"the {stage} shader{where} failed to compile or link:\n" + "\n".join(quoted),
                      log="\n\n".join(blocks), source=source)
