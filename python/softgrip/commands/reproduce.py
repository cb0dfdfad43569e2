"""``softgrip reproduce``: the thesis experiments on the virtual rig, one Markdown report."""

from __future__ import annotations

from pathlib import Path


def run(args) -> int:
    from ..experiments.reproduce import reproduce

    chapters = [int(c) for c in args.chapters] if args.chapters else None
    report = reproduce(Path(args.out), chapters, quick=args.quick, progress=not args.no_progress)
    print(f"report: {report}")
    return 0


def register(sub) -> None:
    p = sub.add_parser("reproduce", help="run the thesis experiments on the virtual rig, write a report")
    p.add_argument("chapters", nargs="*", metavar="CHAPTER", help="chapter numbers (default: all)")
    p.add_argument("--out", default="reproduce-out", help="output folder (default reproduce-out)")
    p.add_argument("--quick", action="store_true", help="shorter runs (for smoke tests)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)
