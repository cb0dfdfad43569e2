"""``softgrip record``: the record of a run (docs/conventions.md section 5). ``convert OLD NEW``
turns a log of schema v0 (softgrip-rig's CSV before the record) into a record; ``show LOG``
prints a record's (CSV or MCAP) layout, settings and columns with their units."""

from __future__ import annotations


def _convert(args) -> int:
    from ..rig.record_v0 import convert

    rec = convert(args.old, args.new)
    missing = rec.settings.get("v0_missing", [])
    print(f"{args.new}: {len(rec)} periods, {rec.fingers} x {rec.segments} {rec.space}, groups "
          f"{','.join(rec.groups) or 'none'}" + (f"; filled with 0 (v0 had none): {', '.join(missing)}" if missing else ""))
    return 0


def _show(args) -> int:
    from ..rig.dataframe import read_record

    rec = read_record(args.log)  # a CSV or an MCAP file (softgrip convert)
    print(f"schema {rec.version}: {len(rec)} periods, {rec.fingers} fingers x {rec.segments} segments, "
          f"space {rec.space}, groups {','.join(rec.groups) or 'none'}")
    print(f"settings {rec.settings}")
    if rec.outcome:
        print(f"outcome {rec.outcome}")
    for name in rec.columns:
        print(f"  {name} [{rec.units[name]}]")
    return 0


def register(sub) -> None:
    p = sub.add_parser("record", help="convert or show a run's record (the rig log)",
                       description="The record of a run: one row per control period (docs/conventions.md "
                                   "section 5).")
    rsub = p.add_subparsers(dest="record_command", required=True)
    c = rsub.add_parser("convert", help="convert a v0 log (before the record) to a record")
    c.add_argument("old", metavar="OLD.csv")
    c.add_argument("new", metavar="NEW.csv")
    c.set_defaults(func=_convert)
    s = rsub.add_parser("show", help="print a record's layout, settings and columns")
    s.add_argument("log", metavar="LOG", help="a record: .csv, or .mcap (softgrip convert)")
    s.set_defaults(func=_show)
