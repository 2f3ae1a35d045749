"""labkit's command line: help, and a clear exit on an unknown command."""

from __future__ import annotations

import pytest

from labkit.cli import main

pytestmark = pytest.mark.render


def test_cli_help_and_misuse(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--help"]) == 0
    assert "doctor" in capsys.readouterr().out
    with pytest.raises(SystemExit) as info:
        main(["fly"])
    assert info.value.code == 2
