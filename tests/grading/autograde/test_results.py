"""What the results files hold: text UTF-8 cannot hold is escaped, never lost."""

from __future__ import annotations

import os


def test_text_utf8_cannot_hold_is_escaped() -> None:
    from labkit.grading.autograde.results import clean_text

    assert clean_text("\ud800!") == "\\ud800!"
    assert clean_text(os.fsdecode(b"caf\xe9")) == "caf\\xe9"
    assert clean_text("Zoë") == "Zoë"
