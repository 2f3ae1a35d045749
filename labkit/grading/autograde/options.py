"""The command-line options every grading route shares: jobs and per-exercise limits.

``labkit grade`` and ``labkit grade --nbgrader`` take the same ``--jobs``, ``--timeout``,
``--memory`` and ``--disk``, with the same defaults and checks, so they are declared once.
"""

from __future__ import annotations

import argparse
import os
from typing import Any

from labkit.grading.autograde.server_handle import Limits

__all__ = ["add_run_options", "limits_from", "positive"]


def positive(kind: type) -> Any:
    """Return an argparse type: a number of `kind` above 0, or an error that says so.

    Examples
    --------
    >>> positive(int)("3")
    3
    >>> positive(float)("0")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: must be positive; got 0
    """
    def parse(text: str) -> Any:
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be a number; got {text!r}") from None
        if value <= 0:
            raise argparse.ArgumentTypeError(f"must be positive; got {text}")
        return value
    return parse


def add_run_options(parser: argparse.ArgumentParser) -> None:
    """Add ``--jobs``, ``--timeout``, ``--memory`` and ``--disk`` to `parser`."""
    defaults = Limits()
    parser.add_argument("--jobs", type=positive(int), default=min(2, os.cpu_count() or 1),
                        help="parallel workers (default: %(default)s)")
    parser.add_argument("--timeout", type=positive(float), default=defaults.timeout,
                        metavar="SECONDS",
                        help="wall-clock limit per exercise (default: %(default)s)")
    parser.add_argument("--memory", type=positive(float), default=defaults.memory_mb,
                        metavar="MB", help="memory limit per exercise (default: %(default)s)")
    parser.add_argument("--disk", type=positive(float), default=defaults.disk_mb,
                        metavar="MB", help="disk space per exercise, all files together "
                                           "(default: %(default)s)")


def limits_from(args: argparse.Namespace) -> Limits:
    """Return the per-exercise limits the options of :func:`add_run_options` asked for."""
    return Limits(timeout=args.timeout, memory_mb=args.memory, disk_mb=args.disk)
