"""Deadlines: when a submission came in, how late it is, and what lateness costs.

``labkit grade … --deadline 2025-03-01T23:59+01:00 --late-penalty "10%/day,max=3d"``
records per submission when it was submitted, the deadline that applies to its student
(the roster's ``extension``: a duration added to the deadline, ``2d`` or ``36h``, or a
deadline of its own, an ISO 8601 time) and the penalty, a fraction of the raw points.
The raw points are never changed: the penalty is kept beside them, and the report and
the gradebook show both and the points after it.

The policy: ``RATE%/UNIT`` costs RATE percent of the raw points for each started UNIT
(``day``, ``hour`` or ``week``) after the deadline; ``max=Nd`` (or ``Nh``, ``Nw``) stops
counting after N days, ``max=P%`` caps the penalty at P percent. ``10%/day,max=3d``:
a minute late costs 10 %, three days and more cost 30 %.

The submission time comes from nbgrader's ``timestamp.txt`` beside the notebook, from
Gradescope's ``submission_metadata.json`` (``created_at``), or else from the file's
modification time (which copying can change: the record says which was used). A time
written without a zone is read as UTC.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass
from datetime import datetime, timedelta, timezone
from pathlib import Path
from typing import Any

__all__ = ["DeadlineError", "LatePolicy", "lateness", "parse_extension", "parse_penalty",
           "parse_time", "submission_time"]

_UNITS = {"h": 3600.0, "hour": 3600.0, "d": 86400.0, "day": 86400.0, "w": 604800.0,
          "week": 604800.0}


class DeadlineError(ValueError):
    """A deadline, policy or extension that cannot be read; the message says the form."""


def parse_time(text: str, what: str = "deadline") -> datetime:
    """Parse an ISO 8601 time (``2025-03-01T23:59:00+01:00``; ``Z`` for UTC; no zone: UTC).

    Raises
    ------
    DeadlineError
        Naming `what`, the form expected and what was received.
    """
    raw = str(text).strip()
    value = raw[:-1] + "+00:00" if raw.endswith(("Z", "z")) else raw
    if value.endswith(" UTC"):
        value = value[:-4]
    try:
        moment = datetime.fromisoformat(value)
    except ValueError:
        raise DeadlineError(f"{what} must be an ISO 8601 time such as "
                            f"2025-03-01T23:59:00+01:00; got {raw!r}") from None
    return moment if moment.tzinfo else moment.replace(tzinfo=timezone.utc)


def _duration(text: str) -> float | None:
    match = re.fullmatch(r"\s*(\d+(?:\.\d+)?)\s*(h|hours?|d|days?|w|weeks?)\s*", text)
    if not match:
        return None
    unit = match.group(2).rstrip("s") if len(match.group(2)) > 1 else match.group(2)
    return float(match.group(1)) * _UNITS[unit]


def parse_extension(text: str) -> float | datetime:
    """Parse a roster's ``extension``: seconds added to the deadline, or a deadline of its own."""
    seconds = _duration(text)
    if seconds is not None:
        return seconds
    try:
        return parse_time(text, "extension")
    except DeadlineError:
        raise DeadlineError(f"extension must be a duration (2d, 36h, 1w) or an ISO 8601 "
                            f"time; got {text!r}") from None


@dataclass(frozen=True)
class LatePolicy:
    """Charge `rate` of the raw points per started `unit` seconds late.

    At most `max_units` units count, and the penalty is at most `max_fraction`.
    """

    rate: float
    unit: float
    max_units: float = math.inf
    max_fraction: float = 1.0
    text: str = ""

    def fraction(self, late_seconds: float) -> float:
        """Return the share of the raw points lateness of `late_seconds` costs."""
        if late_seconds <= 0:
            return 0.0
        units = min(math.ceil(late_seconds / self.unit), self.max_units)
        return min(self.rate * units, self.max_fraction, 1.0)


def parse_penalty(text: str) -> LatePolicy:
    """``"10%/day,max=3d"`` as a :class:`LatePolicy`.

    Raises
    ------
    DeadlineError
        For any other form, naming the part that could not be read.
    """
    form = "RATE%/UNIT[,max=N(h|d|w)|,max=P%], e.g. '10%/day,max=3d'"
    parts = [p.strip() for p in str(text).split(",") if p.strip()]
    match = re.fullmatch(r"(\d+(?:\.\d+)?)\s*%\s*/\s*(h|hour|d|day|w|week)", parts[0]
                         if parts else "")
    if not match:
        raise DeadlineError(f"late-penalty must be {form}; got {text!r}")
    rate, unit = float(match.group(1)) / 100.0, _UNITS[match.group(2)]
    max_units, max_fraction = math.inf, 1.0
    for part in parts[1:]:
        key, _, value = part.partition("=")
        if key.strip() != "max" or not value:
            raise DeadlineError(f"late-penalty must be {form}; {part!r} in {text!r} is not "
                                "'max=...'")
        value = value.strip()
        if value.endswith("%"):
            try:
                max_fraction = float(value[:-1]) / 100.0
            except ValueError:
                raise DeadlineError(f"late-penalty's max must be like 30%; got {value!r}"
                                    ) from None
        else:
            seconds = _duration(value)
            if seconds is None:
                raise DeadlineError(f"late-penalty's max must be like 3d, 72h or 30%; got "
                                    f"{value!r}")
            max_units = seconds / unit
    if rate <= 0 or rate > 1:
        raise DeadlineError(f"late-penalty's rate must be above 0% and at most 100%; got "
                            f"{match.group(1)}%")
    return LatePolicy(rate, unit, max_units, max_fraction, str(text))


def _nbgrader_timestamp(text: str) -> datetime | None:
    """Parse nbgrader's ``timestamp.txt``: ``2025-03-01 22:58:23.948203 UTC`` (or ISO)."""
    text = text.strip()
    try:
        return parse_time(text.replace(" ", "T", 1) if " " in text else text, "timestamp")
    except DeadlineError:
        pass
    head, _, zone = text.rpartition(" ")
    try:
        from zoneinfo import ZoneInfo

        return datetime.fromisoformat(head).replace(tzinfo=ZoneInfo(zone))
    except Exception:  # an unknown zone or form: fall back to the file's time
        return None


def submission_time(path: Path, meta: Mapping[str, Any] | None = None
                    ) -> tuple[datetime | None, str]:
    """(when the file at `path` was submitted, where that came from)."""
    stamp = path.parent / "timestamp.txt"
    if stamp.is_file():
        try:
            found = _nbgrader_timestamp(stamp.read_text(encoding="utf-8", errors="replace"))
        except OSError:
            found = None
        if found is not None:
            return found, "timestamp.txt"
    created = (meta or {}).get("created_at")
    if isinstance(created, str):
        try:
            return parse_time(created, "created_at"), "submission_metadata.json"
        except DeadlineError:
            pass
    try:
        return datetime.fromtimestamp(os.stat(path).st_mtime, timezone.utc), "file time"
    except OSError:
        return None, "unknown"


def _iso(moment: datetime) -> str:
    return moment.isoformat(timespec="seconds")


def lateness(submitted: datetime | None, source: str, deadline: datetime,
             policy: LatePolicy | None, extension: str = "") -> dict[str, Any]:
    """Return what grade.json records about a submission's lateness.

    Keys: ``submitted_at``, ``source``, ``deadline`` (the one that applies, the
    extension included), ``extension``, ``late_seconds`` (0 when on time), ``policy``
    and ``penalty`` (the fraction of the raw points it costs).
    """
    applies = deadline
    if extension:
        granted = parse_extension(extension)
        applies = granted if isinstance(granted, datetime) else deadline + timedelta(
            seconds=granted)
    late = 0.0 if submitted is None else max(0.0, (submitted - applies).total_seconds())
    return {"submitted_at": _iso(submitted) if submitted else None, "source": source,
            "deadline": _iso(applies), "extension": extension, "late_seconds": late,
            "policy": policy.text if policy else None,
            "penalty": policy.fraction(late) if policy else 0.0}


def describe(late: Mapping[str, Any]) -> str:
    """One line about a lateness record: ``"late 1 d 2 h: −10 %"`` or ``"on time"``."""
    seconds = float(late.get("late_seconds") or 0.0)
    if seconds <= 0:
        return "on time" + (" (extension " + late["extension"] + ")"
                            if late.get("extension") else "")
    days, rest = divmod(math.ceil(seconds), 86400)
    hours, rest = divmod(rest, 3600)
    span = (f"{days} d " if days else "") + (f"{hours} h" if hours else
                                               f"{max(1, rest // 60)} min" if not days else "")
    penalty = float(late.get("penalty") or 0.0)
    return f"late {span.strip()}" + (f": penalty {penalty * 100:g} %" if penalty else "")
