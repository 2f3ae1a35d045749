"""Deadlines: the late-penalty policy, ISO times, an extension's own deadline."""

from __future__ import annotations

from datetime import datetime, timedelta, timezone

import pytest

from labkit.grading.autograde.deadlines import (
    DeadlineError,
    lateness,
    parse_penalty,
    parse_time,
)

DEADLINE = datetime(2025, 3, 1, 23, 59, tzinfo=timezone.utc)


def test_late_policy() -> None:
    policy = parse_penalty("10%/day,max=3d")
    assert policy.fraction(0) == 0 and policy.fraction(60) == pytest.approx(0.1)
    assert policy.fraction(86400 * 1.5) == pytest.approx(0.2)
    assert policy.fraction(86400 * 9) == pytest.approx(0.3)
    assert parse_penalty("5%/hour,max=20%").fraction(3600 * 10) == pytest.approx(0.2)
    for bad in ("10%", "ten%/day", "10%/day,max=soon", "10%/day,cap=3d", "150%/day"):
        with pytest.raises(DeadlineError, match="late-penalty"):
            parse_penalty(bad)
    with pytest.raises(DeadlineError, match=r"ISO 8601.*'tomorrow'"):
        parse_time("tomorrow")
    own = lateness(DEADLINE + timedelta(days=4), "x", DEADLINE, policy,
                   "2025-03-06T00:00:00+00:00")
    assert own["penalty"] == 0 and own["deadline"].startswith("2025-03-06")
