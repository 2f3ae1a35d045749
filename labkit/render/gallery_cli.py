"""``labkit gallery OUTDIR``: render every lecture's key figures to PNG."""

from __future__ import annotations

import argparse
import time
from collections.abc import Sequence

__all__ = ["main"]


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``labkit gallery OUTDIR [--only NAME...] [--list]``; return the exit status."""
    parser = argparse.ArgumentParser(prog="labkit gallery",
                                     description="Render every lecture's key figures to PNG.")
    parser.add_argument("outdir", help="folder for the PNG files (created if missing)")
    parser.add_argument("--only", nargs="+", metavar="NAME",
                        help="figure file names or lecture numbers (e.g. 01) to render")
    parser.add_argument("--list", action="store_true", help="list the figures and stop")
    args = parser.parse_args(argv)

    from labkit._errors import RenderError
    from labkit.render.gallery import figures, render_gallery

    if args.list:
        for fig in figures().values():
            print(f"{fig.lecture}  {fig.filename:40s} {fig.description}")
        return 0
    start = time.perf_counter()
    print(f"labkit gallery → {args.outdir}")
    try:
        written = render_gallery(args.outdir, only=args.only)
    except (RenderError, ValueError) as exc:
        parser.exit(1, f"labkit gallery: {exc}\n")
    print(f"{len(written)} figures in {time.perf_counter() - start:.1f} s")
    return 0
