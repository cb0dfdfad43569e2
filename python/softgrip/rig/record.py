"""The record of a run (docs/conventions.md section 5): one row per control period, the same
columns whoever wrote it - softgrip-rig and its ``--offline`` twin, the closed-loop and grasp
simulators, the sweep. The columns of a run of K fingers of n segments come from one C++
function (``core/record_schema.hpp``, here ``_core.record_columns``); this module reads and
writes the CSV and returns one type, :class:`Record`, whose per-segment arrays are (T, K, n).

The file::

    # softgrip record 1
    # fingers = 1
    # segments = 2
    # space = joint
    # groups = rig_timing
    # settings = {"controller": "adaptive"}
    # units = s,rad,rad,...
    t,q_1,q_2,...
    0,0.1,...

A log of the format before the record (schema v0: a bare header row) is refused by
:func:`read` with a message saying how to convert it: ``softgrip record convert OLD NEW``
(:func:`softgrip.rig.record_v0.convert`). Bad files are refused with :class:`RecordError` naming file, line and column.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping, Optional, Sequence, Union

import numpy as np

from .. import _core
from .atomic import atomic_write
from .record_error import RecordError

__all__ = ["Record", "RecordError", "read", "write", "columns", "SCHEMA_VERSION", "MAGIC"]

SCHEMA_VERSION: int = _core.RECORD_SCHEMA_VERSION
MAGIC = "# softgrip record "
GROUPS: tuple = tuple(_core.RECORD_GROUPS)
SPACES = ("none", "joint", "tip", "gripper")
_HEADER_KEYS = ("fingers", "segments", "space", "groups", "settings", "units")
_OPTIONAL_KEYS = ("outcome",)
PathLike = Union[str, os.PathLike]


def columns(fingers: int, segments: int, space: str, groups: Sequence[str] = (),
            signals: Sequence[str] = ()) -> list[tuple[str, str]]:
    """The record's columns [(name, unit)] in file order (the C++ schema's, one definition)."""
    return [tuple(c) for c in _core.record_columns(int(fingers), int(segments), str(space),
                                                   list(groups), list(signals))]


@dataclass
class Record:
    """One run, period by period: every column by name (file order), with its unit, the layout
    (``fingers`` K, ``segments`` n per finger, reference ``space``, optional ``groups``), the
    run's ``settings`` and, for a simulated run, its ``outcome`` (e.g. a grasp's drop).

    Per-segment quantities are (T, K, n) (:attr:`q`, :attr:`p`, :attr:`p_cmd`,
    :meth:`per_segment`), per-finger ones (T, K) (:meth:`per_finger`); :meth:`flat` gives
    (T, K * n), finger-major, as a single-finger log's columns q_1..q_n.
    """

    columns: dict
    units: dict
    fingers: int
    segments: int
    space: str
    groups: tuple = ()
    settings: dict = field(default_factory=dict)
    outcome: dict = field(default_factory=dict)
    source: Optional[str] = None
    version: int = SCHEMA_VERSION

    # ---- layout ------------------------------------------------------------------------------
    def segment_column(self, base: str, finger: int, segment: int) -> str:
        return _core.record_segment_column(base, self.fingers, finger, segment)

    def segment_columns(self, base: str) -> list[str]:
        """The names of ``base`` for every finger and segment, finger-major (q_1, q_2 or q_f1_s1, ...)."""
        return [self.segment_column(base, k, i) for k in range(1, self.fingers + 1)
                for i in range(1, self.segments + 1)]

    def finger_column(self, base: str, finger: int) -> str:
        return _core.record_finger_column(base, self.fingers, finger)

    def schema_columns(self) -> list[tuple[str, str]]:
        """The fixed columns this layout has (without the controller's)."""
        return columns(self.fingers, self.segments, self.space, self.groups)

    def __len__(self) -> int:
        return int(self.columns["t"].size)

    # ---- access --------------------------------------------------------------------------------
    @property
    def t(self) -> np.ndarray:
        """Time [s], (T,)."""
        return self.columns["t"]

    def per_segment(self, base: str) -> Optional[np.ndarray]:
        """Columns ``base`` of every finger and segment as (T, K, n), or None when absent."""
        names = self.segment_columns(base)
        if any(nm not in self.columns for nm in names):
            return None
        return np.stack([self.columns[nm] for nm in names], axis=1).reshape(len(self), self.fingers, self.segments)

    def per_finger(self, base: str) -> Optional[np.ndarray]:
        """Columns ``base`` of every finger as (T, K), or None when absent."""
        names = [self.finger_column(base, k) for k in range(1, self.fingers + 1)]
        if any(nm not in self.columns for nm in names):
            return None
        return np.stack([self.columns[nm] for nm in names], axis=1)

    def per_finger_xy(self, x: str, y: str) -> Optional[np.ndarray]:
        """Per-finger columns ``x`` and ``y`` (a tip, a tip force) as (T, 2K): x1, y1, x2, y2, ...,
        or None when absent."""
        px, py = self.per_finger(x), self.per_finger(y)
        if px is None or py is None:
            return None
        return np.stack([px, py], axis=2).reshape(len(self), 2 * self.fingers)

    def stack(self, *names: str) -> np.ndarray:
        """Columns ``names`` side by side, (T, len(names)) (a reference's x and y, an object's pose)."""
        return np.column_stack([self.columns[nm] for nm in names])

    def flat(self, base: str) -> Optional[np.ndarray]:
        """:meth:`per_segment` as (T, K * n), finger-major."""
        a = self.per_segment(base)
        return None if a is None else a.reshape(len(self), self.fingers * self.segments)

    @property
    def q(self) -> np.ndarray:
        """Measured bending angles (T, K, n) [rad]."""
        return self.per_segment("q")

    @property
    def p(self) -> np.ndarray:
        """Measured chamber pressures (T, K, n) [bar]."""
        return self.per_segment("p")

    @property
    def p_cmd(self) -> np.ndarray:
        """Commanded pressures (T, K, n) [bar]."""
        return self.per_segment("p_cmd")

    @property
    def fault(self) -> np.ndarray:
        """The controller's fault code per period (T,), 0 = none."""
        return self.columns["fault"].astype(int)

    @property
    def reference_names(self) -> list[str]:
        """The reference's columns: the schema's between the commands and ``fault``."""
        mandatory = columns(self.fingers, self.segments, self.space)
        return [nm for nm, _ in mandatory[1 + 3 * self.fingers * self.segments:-1]]

    @property
    def reference(self) -> dict:
        """The reference's columns by name (qd_i, dqd_i, ddqd_i; xd_x ...; xL_ref ...)."""
        return {nm: self.columns[nm] for nm in self.reference_names}

    @property
    def signals(self) -> dict:
        """The controller's signals by name (the column without ``ctrl_``)."""
        return {nm[5:]: v for nm, v in self.columns.items() if nm.startswith("ctrl_")}

    def group(self, name: str) -> dict:
        """The columns of an optional group (GROUPS) by name; {} when the record has none."""
        if name not in GROUPS:
            raise KeyError(f"record group '{name}': expected one of {GROUPS}")
        if name not in self.groups:
            return {}
        base = {nm for nm, _ in columns(self.fingers, self.segments, self.space)}
        with_group = [nm for nm, _ in columns(self.fingers, self.segments, self.space, [name])]
        return {nm: self.columns[nm] for nm in with_group if nm not in base}

    # ---- construction --------------------------------------------------------------------------
    @classmethod
    def from_columns(cls, fingers: int, segments: int, space: str, groups: Sequence[str],
                     values: Mapping[str, np.ndarray], signals: Mapping[str, np.ndarray] = None,
                     settings: Optional[dict] = None, source: Optional[str] = None) -> "Record":
        """A record from arrays by column name (every column of the layout; signals by their
        name without ``ctrl_``), put in the schema's order. @raise KeyError naming a missing
        column, ValueError naming one that has no place in the layout or the wrong length."""
        signals = dict(signals or {})
        cols = columns(fingers, segments, space, groups, list(signals))
        vals = dict(values)
        vals.update({"ctrl_" + k: v for k, v in signals.items()})
        out, units = {}, {}
        T = None
        for nm, unit in cols:
            if nm not in vals:
                raise KeyError(f"record ({fingers} x {segments}, {space}, groups {list(groups)}): no values for '{nm}'")
            a = np.ascontiguousarray(np.asarray(vals.pop(nm), dtype=float).reshape(-1))
            if T is not None and a.size != T:
                raise ValueError(f"record column '{nm}': {a.size} values, the others have {T}")
            T = a.size
            out[nm], units[nm] = a, unit
        if vals:
            raise ValueError(f"record ({fingers} x {segments}, {space}): no column for {sorted(vals)}")
        return cls(out, units, fingers, segments, space, tuple(g for g in GROUPS if g in groups),
                   dict(settings or {}), {}, source)

    @classmethod
    def from_run(cls, d: Mapping, source: Optional[str] = None, settings: Optional[dict] = None) -> "Record":
        """A simulated run's record from the bindings' dict (columns, units, data (T, C))."""
        data = np.asarray(d["data"], dtype=float)
        names, units = list(d["columns"]), list(d["units"])
        cols = {nm: np.ascontiguousarray(data[:, j]) for j, nm in enumerate(names)}
        st = {"controller": d.get("controller", "")}
        st.update(settings or {})
        return cls(cols, dict(zip(names, units)), int(d["fingers"]), int(d["segments"]), str(d["space"]),
                   tuple(d["groups"]), st, dict(d.get("outcome", {})), source)

    # ---- views (docs/views.md) ------------------------------------------------------------------
    def to_dataframe(self):
        """The record as a pandas DataFrame indexed by time, units in ``attrs``
        (:func:`softgrip.rig.frame.record_frame`)."""
        from .frame import record_frame

        return record_frame(self)

    def write_mcap(self, path: PathLike) -> Path:
        """The record as MCAP for Foxglove (:func:`softgrip.rig.mcap_write.write_mcap`)."""
        from .mcap_write import write_mcap

        return write_mcap(self, path)

    # ---- files -------------------------------------------------------------------------------
    def header(self) -> str:
        """The header block and the column-name line."""
        names = list(self.columns)
        lines = [f"{MAGIC}{self.version}", f"# fingers = {self.fingers}", f"# segments = {self.segments}",
                 f"# space = {self.space}", f"# groups = {','.join(self.groups)}",
                 f"# settings = {json.dumps(self.settings)}"]
        if self.outcome:
            lines.append(f"# outcome = {json.dumps(self.outcome)}")
        lines.append("# units = " + ",".join(self.units[nm] for nm in names))
        lines.append(",".join(names))
        return "\n".join(lines) + "\n"

    def write(self, path: PathLike) -> Path:
        """Write the record; the file appears complete or not at all (temp file + rename).
        Values as %.17g: they read back bit for bit."""
        _check_layout(self)
        path = Path(path)
        names = list(self.columns)
        data = np.column_stack([self.columns[nm] for nm in names])
        buf = io.StringIO()
        buf.write(self.header())
        np.savetxt(buf, data, delimiter=",", fmt="%.17g")
        atomic_write(path, buf.getvalue())
        return path


def _check_layout(r: Record) -> None:
    """The columns are the schema's for the layout, in its order, then ctrl_ signals."""
    fixed = r.schema_columns()
    names = list(r.columns)
    src = r.source or "record"
    for j, (nm, unit) in enumerate(fixed):
        if j >= len(names) or names[j] != nm:
            got = names[j] if j < len(names) else "nothing"
            raise RecordError(src, f"column {j + 1} is '{got}', the schema has '{nm}' there "
                                   f"({r.fingers} x {r.segments}, {r.space}, groups {list(r.groups)})")
        if r.units.get(nm) != unit:
            raise RecordError(src, f"unit '{r.units.get(nm)}', the schema's is '{unit}'", column=j + 1, name=nm)
    for j in range(len(fixed), len(names)):
        if not names[j].startswith("ctrl_"):
            raise RecordError(src, "after the schema's columns only controller signals (ctrl_<name>)",
                              column=j + 1, name=names[j])


def __getattr__(name: str):
    # the one public name that left this module without an alias (it imports this module)
    if name == "convert":
        raise AttributeError("softgrip.record.convert moved: use softgrip.rig.record_v0.convert(old, new)")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


# ---- reading -----------------------------------------------------------------------------------


def read(path: PathLike) -> Record:
    """Read a record strictly (one with no rows is a run that ended before its first period).

    Raises
    ------
    RecordError
        naming file, line and column: a v0 log (with how to convert it), a newer schema, a
        malformed header block, columns or units that are not the schema's, non-numeric, empty,
        NaN or infinite cells, a short or truncated row, time that does not increase.
    """
    text = _read_text(path)
    return _parse(str(path), text)


def _read_text(path: PathLike) -> str:
    try:
        raw = Path(path).read_bytes()
    except OSError as exc:
        raise RecordError(str(path), f"cannot read: {exc.strerror or exc}") from None
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise RecordError(str(path), f"not UTF-8 text (byte {exc.start})") from None


def is_record(text: str) -> bool:
    return text.startswith(MAGIC)


def _parse(path: str, text: str) -> Record:
    lines = text.splitlines()
    if not lines or not lines[0].strip():
        raise RecordError(path, "empty file: expected the '# softgrip record' header", line=1)
    if not lines[0].startswith("#"):
        raise RecordError(path, "a v0 log (a bare header row, the format before the record): convert it "
                                f"with 'softgrip record convert {path} NEW.csv'", line=1)
    if not lines[0].startswith(MAGIC):
        raise RecordError(path, f"expected '{MAGIC}<version>' on the first line, got '{lines[0][:40]}'", line=1)
    version = _version(path, lines[0])
    meta, first_data = _header_block(path, lines)
    names = [h.strip() for h in next(csv.reader([lines[first_data - 1]]))] if first_data <= len(lines) else []
    if not names or names == [""]:
        raise RecordError(path, "no column-name line after the header block", line=first_data)
    rec = _layout(path, meta, names, first_data, version)
    body = lines[first_data:]
    data = parse_rows(path, body, names, first_line=first_data + 1,
                      ended_with_newline=text.endswith(("\n", "\r")))
    check_time(path, data, names, first_line=first_data + 1)
    rec.columns = {nm: np.ascontiguousarray(data[:, j]) for j, nm in enumerate(names)}
    return rec


def _version(path: str, line: str) -> int:
    v = line[len(MAGIC):].strip()
    if not v.isdigit():
        raise RecordError(path, f"schema version '{v}' is not a number", line=1)
    if int(v) > SCHEMA_VERSION:
        raise RecordError(path, f"schema version {v} is newer than this softgrip's ({SCHEMA_VERSION}): "
                                "read it with a newer softgrip", line=1)
    if int(v) < 1:
        raise RecordError(path, f"schema version {v}: records start at 1", line=1)
    return int(v)


def _header_block(path: str, lines: list[str]) -> tuple[dict, int]:
    """`# key = value` lines after the first; returns them (value, line) and the name line's number."""
    meta: dict = {}
    i = 1
    while i < len(lines) and lines[i].startswith("#"):
        line_no = i + 1
        body = lines[i][1:].strip()
        key, eq, value = body.partition("=")
        key, value = key.strip(), value.strip()
        if not eq or not key:
            raise RecordError(path, f"malformed header line '{lines[i][:60]}': expected '# key = value'", line=line_no)
        if key not in _HEADER_KEYS + _OPTIONAL_KEYS:
            raise RecordError(path, f"unknown header key '{key}' (expected {', '.join(_HEADER_KEYS + _OPTIONAL_KEYS)})",
                              line=line_no)
        if key in meta:
            raise RecordError(path, f"header key '{key}' given twice (also line {meta[key][1]})", line=line_no)
        meta[key] = (value, line_no)
        i += 1
    for key in _HEADER_KEYS:
        if key not in meta:
            raise RecordError(path, f"the header block has no '{key}' line", line=i + 1)
    return meta, i + 1


def _layout(path: str, meta: dict, names: list[str], name_line: int, version: int) -> Record:
    def integer(key):
        value, line = meta[key]
        if not value.isdigit() or int(value) < 1:
            raise RecordError(path, f"{key} = '{value}': expected a positive integer", line=line)
        return int(value)

    def json_object(key):
        value, line = meta[key]
        try:
            obj = json.loads(value)
        except json.JSONDecodeError as exc:
            raise RecordError(path, f"{key}: not JSON ({exc.msg} at character {exc.pos + 1})", line=line) from None
        if not isinstance(obj, dict):
            raise RecordError(path, f"{key}: expected a JSON object, got {type(obj).__name__}", line=line)
        return obj

    K, n = integer("fingers"), integer("segments")
    space, line = meta["space"]
    if space not in SPACES:
        raise RecordError(path, f"space = '{space}': expected one of {', '.join(SPACES)}", line=line)
    groups_text, line = meta["groups"]
    groups = tuple(g.strip() for g in groups_text.split(",") if g.strip())
    for g in groups:
        if g not in GROUPS:
            raise RecordError(path, f"groups: '{g}' is not one of {', '.join(GROUPS)}", line=line)
    try:
        fixed = columns(K, n, space, groups)
    except ValueError as exc:
        raise RecordError(path, str(exc), line=meta["fingers"][1]) from None
    units_text, units_line = meta["units"]
    units = [u.strip() for u in units_text.split(",")]
    if len(units) != len(names):
        raise RecordError(path, f"{len(units)} units for {len(names)} columns", line=units_line)
    seen: dict = {}
    for j, nm in enumerate(names):
        if nm in seen:
            raise RecordError(path, f"duplicate column name (also column {seen[nm] + 1})", line=name_line,
                              column=j + 1, name=nm)
        seen[nm] = j
    for j, (nm, unit) in enumerate(fixed):
        if j >= len(names) or names[j] != nm:
            got = f"'{names[j]}'" if j < len(names) else "the end of the line"
            raise RecordError(path, f"expected column '{nm}' here (schema {version}, {K} x {n}, {space}), got {got}",
                              line=name_line, column=j + 1)
        if units[j] != unit:
            raise RecordError(path, f"unit '{units[j]}', the schema's is '{unit}'", line=units_line, column=j + 1,
                              name=nm)
    for j in range(len(fixed), len(names)):
        if not names[j].startswith("ctrl_"):
            raise RecordError(path, "after the schema's columns only controller signals (ctrl_<name>)",
                              line=name_line, column=j + 1, name=names[j])
    outcome = json_object("outcome") if "outcome" in meta else {}
    return Record({}, dict(zip(names, units)), K, n, space, groups, json_object("settings"), outcome, path, version)


# ---- rows (shared with softgrip.rig.log) ---------------------------------------------------------


def parse_rows(path: str, body: list[str], names: list[str], first_line: int,
               ended_with_newline: bool) -> np.ndarray:
    """The data rows as a (T, C) array; numpy's parser when clean, else a row-by-row pass whose
    error names the line and column."""
    width = len(names)
    data = _fast_parse(body, width)
    if data is None:
        data = _slow_parse(path, body, names, first_line, ended_with_newline)
    return data


def _fast_parse(body: list[str], width: int) -> Optional[np.ndarray]:
    if not body:
        return np.empty((0, width))
    if any(not ln.strip() for ln in body):
        return None  # blank lines would shift line numbers: let the slow path report them
    try:
        data = np.loadtxt(body, delimiter=",", ndmin=2, dtype=float, comments=None)
    except ValueError:
        return None
    if data.shape != (len(body), width) or not np.isfinite(data).all():
        return None
    return data


def _slow_parse(path: str, body: list[str], names: list[str], first_line: int,
                ended_with_newline: bool) -> np.ndarray:
    width = len(names)
    rows = []
    for r, fields in enumerate(csv.reader(body)):
        line = r + first_line
        last = r == len(body) - 1
        if not fields or all(not f.strip() for f in fields):
            raise RecordError(path, "blank line inside the data", line=line)
        if len(fields) != width:
            if last and len(fields) < width:
                hint = "" if ended_with_newline else " and no final newline"
                raise RecordError(path, f"truncated last line: {len(fields)} of {width} fields"
                                        f"{hint} (was the log cut off?)", line=line)
            raise RecordError(path, f"{len(fields)} fields, expected {width} as in the header", line=line)
        row = []
        for j, cell in enumerate(fields):
            s = cell.strip()
            if not s:
                raise RecordError(path, "empty cell", line=line, column=j + 1, name=names[j])
            try:
                v = float(s)
            except ValueError:
                raise RecordError(path, f"'{s}' is not a number", line=line, column=j + 1, name=names[j]) from None
            if math.isnan(v):
                raise RecordError(path, "NaN value (a sensor dropout?); NaN rows are not used silently: "
                                        "remove or repair the row", line=line, column=j + 1, name=names[j])
            if math.isinf(v):
                raise RecordError(path, f"infinite value '{s}'", line=line, column=j + 1, name=names[j])
            row.append(v)
        rows.append(row)
    return np.array(rows, dtype=float).reshape(len(rows), width)


def check_time(path: str, data: np.ndarray, names: list[str], first_line: int) -> None:
    if "t" not in names:
        return
    j = names.index("t")
    t = data[:, j]
    bad = np.flatnonzero(~(np.diff(t) > 0))
    if bad.size:
        r = int(bad[0]) + 1
        raise RecordError(path, f"time does not increase: {t[r]:.9g} s after {t[r - 1]:.9g} s on line "
                                f"{r + first_line - 1}", line=r + first_line, column=j + 1, name="t")


def write(record: Record, path: PathLike) -> Path:
    """:meth:`Record.write`."""
    return record.write(path)
