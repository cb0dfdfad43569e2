"""Logs of schema v0 (softgrip-rig's CSV before the record: a bare header row, per segment
``p_cmd_i, p_i, q_i``; ``qd_i`` or the tip's ``tip_t .. xd_2`` or the gripper's ``xL_ref ..``;
the timing columns; ``ctrl_<name>``; the simulators' ``to_riglog`` extras ``x_tip, y_tip, fx,
fy, q_true_i, fault, V``) converted to a :class:`softgrip.rig.record.Record`.

What v0 never had (the reference's rates, the tip's seq, a fault column) is filled with 0 and
listed in the record's settings as ``v0_missing``, so a converted record says what it lacks.
"""

from __future__ import annotations

import csv
import re

import numpy as np

from .record import PathLike, Record, RecordError, _read_text, check_time, columns, parse_rows

_SEGMENT = re.compile(r"^(?P<kind>p_cmd|p|q|qd|q_true)_(?P<i>[1-9][0-9]*)$")
_TIMING = ("latency_us", "exec_us", "frame_age_us", "overrun", "board_time_us", "seq")


def _layout(names: list[str]) -> tuple[int, int, str, list[str]]:
    n_total = max([int(m["i"]) for m in map(_SEGMENT.match, names) if m and m["kind"] in ("p_cmd", "p", "q")],
                  default=0)
    gripper = "xL_ref" in names
    fingers = 2 if gripper else 1
    segments = n_total // 2 if gripper else n_total
    space = "gripper" if gripper else "tip" if ("tip_valid" in names or "xd_1" in names) else \
        "joint" if "qd_1" in names else "none"
    groups = []
    if "tip_valid" in names:
        groups.append("tip_sample")
    if "latency_us" in names:
        groups.append("rig_timing")
    if any(nm.startswith("q_true_") for nm in names) or "x_tip" in names:
        groups.append("truth")
    if "fx" in names:
        groups.append("tip_force")
    if "V" in names:
        groups.append("analysis")
    return fingers, segments, space, groups


def _v0_name(new: str, fingers: int, segments: int) -> str:
    """The v0 column a record column came from (the same name when it did not change)."""
    m = re.match(r"^(?P<kind>[a-z_]+?)_f(?P<k>\d+)_s(?P<i>\d+)$", new)
    if m:  # a gripper's segments were numbered 1..4 in v0
        return f"{m['kind']}_{(int(m['k']) - 1) * segments + int(m['i'])}"
    return {"xd_x": "xd_1", "xd_y": "xd_2", "lyapunov": "V"}.get(new, new)


def from_v0(path: str, text: str) -> Record:
    lines = text.splitlines()
    if not lines or not lines[0].strip():
        raise RecordError(path, "empty file: expected a header row", line=1)
    if lines[0].startswith("#"):
        raise RecordError(path, "not a v0 log: it starts with a '#' header block (read it with softgrip.rig.record.read)",
                          line=1)
    names = [h.strip() for h in next(csv.reader([lines[0]]))]
    for j, nm in enumerate(names):
        if not nm:
            raise RecordError(path, "empty column name in the header", line=1, column=j + 1)
    if "t" not in names:
        raise RecordError(path, "a v0 log without a 't' column", line=1)
    fingers, segments, space, groups = _layout(names)
    if segments < 1:
        raise RecordError(path, "a v0 log without q_i/p_i/p_cmd_i columns", line=1)
    data = parse_rows(path, lines[1:], names, first_line=2, ended_with_newline=text.endswith(("\n", "\r")))
    check_time(path, data, names, first_line=2)
    old = {nm: data[:, j] for j, nm in enumerate(names)}
    signals = [nm for nm in names if nm.startswith("ctrl_")]
    fixed = columns(fingers, segments, space, groups)
    used, missing = set(signals), []
    cols, units = {}, {}
    for nm, unit in fixed:
        src = _v0_name(nm, fingers, segments)
        if src in old:
            cols[nm] = old[src].copy()
            used.add(src)
        else:
            cols[nm] = np.zeros(len(data))
            missing.append(nm)
        units[nm] = unit
    for nm in signals:
        cols[nm], units[nm] = old[nm].copy(), "1"
    for j, nm in enumerate(names):
        if nm not in used:
            raise RecordError(path, f"column '{nm}' has no place in the record (schema 1, {fingers} x {segments}, "
                                    f"{space}): remove it or keep the file as a plain table", line=1, column=j + 1)
    settings = {"converted_from": "v0"}
    if missing:
        settings["v0_missing"] = missing
    return Record(cols, units, fingers, segments, space, tuple(groups), settings, {}, path)


def convert(old: PathLike, new: PathLike) -> Record:
    """Convert a v0 log (softgrip-rig's CSV before the record) to a record and write it."""
    rec = from_v0(str(old), _read_text(old))
    rec.write(new)
    return rec
