"""The ``labkit`` command, dispatching to one module per subcommand.

The subcommands are doctor, gallery, assign, new-exercise, grade, report, gradebook and
feedback. Each imports what it needs only when it runs, so ``labkit --help`` is instant.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

__all__ = ["main"]

# subcommand -> (module whose main(argv) runs it, one-line help)
_COMMANDS = {
    "doctor": ("labkit.doctor", "check that this machine can render, and say how to fix it"),
    "gallery": ("labkit.render.gallery_cli", "render every lecture's key figures to PNG"),
    "assign": ("labkit.grading.assign", "write student copies and the autograder bundle"),
    "new-exercise": ("labkit.grading.scaffold", "add an exercise of the course's own: its "
                     "declaration and its notebook cells"),
    "grade": ("labkit.grading.autograde", "grade student notebooks against the bundle"),
    "report": ("labkit.grading.autograde.report", "rebuild the class report of a results "
               "folder"),
    "gradebook": ("labkit.grading.autograde.gradebook", "one row per student for the LMS "
                  "(Canvas, Moodle, CSV)"),
    "feedback": ("labkit.grading.autograde.handout", "each student's feedback page, one file "
                 "per student id"),
}


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``labkit <command> ...``; returns the exit status."""
    args = list(sys.argv[1:] if argv is None else argv)
    parser = argparse.ArgumentParser(
        prog="labkit", description="labkit: an interactive computer-graphics course.",
        epilog="Run 'labkit <command> --help' for a command's options.")
    parser.add_argument("command", choices=sorted(_COMMANDS), metavar="command",
                        help="; ".join(f"{name}: {text}" for name, (_, text) in
                                       _COMMANDS.items()))
    if not args or args[0] in ("-h", "--help"):
        parser.print_help()
        return 0 if args else 2
    parsed = parser.parse_args(args[:1])
    module = importlib.import_module(_COMMANDS[parsed.command][0])
    return int(module.main(args[1:]) or 0)


if __name__ == "__main__":
    raise SystemExit(main())
