"""``softgrip convert IN OUT``: a run's record from one file format to another (docs/views.md),
told by the extensions: ``.csv`` (the record, docs/conventions.md section 5) and ``.mcap``
(for Foxglove, softgrip.rig.mcap_log). Both ways carry every value bit for bit; a v0 log (before
the record) is refused with the command that converts it first (softgrip record convert)."""

from __future__ import annotations

from pathlib import Path

FORMATS = (".csv", ".mcap")


def _format(path: str, what: str) -> str:
    ext = Path(path).suffix.lower()
    if ext not in FORMATS:
        from . import UserError

        raise UserError(f"{what} {path}: unknown format '{ext or '(no extension)'}'; expected "
                        f"{' or '.join(FORMATS)}")
    return ext


def _convert(args) -> int:
    from ..rig.dataframe import read_record
    from ..rig.mcap_log import write_mcap

    _format(args.input, "input")
    out = _format(args.output, "output")
    if Path(args.input).resolve() == Path(args.output).resolve():
        from . import UserError

        raise UserError(f"input and output are the same file ({args.input})")
    try:
        rec = read_record(args.input)
        if out == ".mcap":
            write_mcap(rec, args.output)
        else:
            rec.write(args.output)
    except RuntimeError as exc:  # the mcap package missing
        from . import UserError

        raise UserError(str(exc)) from None
    print(f"{args.output}: {len(rec)} periods, {rec.fingers} x {rec.segments} {rec.space}, "
          f"{len(rec.columns)} columns")
    return 0


def register(sub) -> None:
    p = sub.add_parser("convert", help="convert a run's record between CSV and MCAP (Foxglove)",
                       description="Convert a run's record: run.csv -> run.mcap (JSON-Schema channels Foxglove "
                                   "opens) and back, every value bit for bit (docs/views.md).")
    p.add_argument("input", metavar="IN", help="a record: .csv or .mcap")
    p.add_argument("output", metavar="OUT", help=".mcap or .csv")
    p.set_defaults(func=_convert)
