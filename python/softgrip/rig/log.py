"""Rig logs by column name: the record of docs/conventions.md section 5 (read through
:mod:`softgrip.rig.record`) and the plain tables identification works on, read strictly and
written atomically.

A record (a file starting ``# softgrip record``) is read by :func:`softgrip.rig.record.read` and
seen here by its columns: ``t`` [s], ``q_i``, ``p_i``, ``p_cmd_i`` per segment (a gripper's
``q_f<k>_s<i>`` too: :attr:`RigLog.q` is (k, K * n), finger-major), the reference, the
controller's ``ctrl_<signal>``. A plain table (a bare header row: the format softgrip-rig wrote
before the record, or an identification log from :func:`RigLog.from_arrays`) is read as its
columns: ``t``, then per segment i = 1..n ``p_cmd_i``, ``p_i``, ``q_i``, optionally ``qd_i`` and
anything else. Only ``t``, ``p_i`` and ``q_i`` are needed to identify.

Bad files are refused with :class:`RigLogError` (:class:`softgrip.rig.record.RecordError`), whose
message names the file, the line (1-based) and the column (1-based, and its name): missing
columns, non-numeric or empty cells, NaN values, a row with the wrong number of fields (a
truncated last line says so), time that does not increase.
"""

from __future__ import annotations

import csv
import io
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional, Sequence, Union

import numpy as np

from . import record as _record
from .record import Record, RecordError
from .views import RecordViews

__all__ = ["RigLog", "RigLogError"]

_SEGMENT_COLUMN = re.compile(r"^(?P<kind>[A-Za-z_]+?)_(?P<index>[1-9][0-9]*)$")
# Per-segment kinds the format knows (others with an _i suffix are kept as plain columns).
SEGMENT_KINDS = ("p_cmd", "p", "q", "qd")


#: The errors of a log that cannot be used (the record's: path, line, column, name).
RigLogError = RecordError


@dataclass
class RigLog(RecordViews):
    """Columns of a rig log by name, in file order, each an array of shape (k,).

    Examples
    --------
    >>> import numpy as np
    >>> log = RigLog.from_arrays(t=np.arange(3) * 1e-3, p=np.ones((3, 2)), q=np.zeros((3, 2)))
    >>> log.n, log.p.shape, list(log.columns)
    (2, (3, 2), ['t', 'p_1', 'q_1', 'p_2', 'q_2'])
    """

    columns: dict[str, np.ndarray]
    source: Optional[str] = None
    meta: dict = field(default_factory=dict)
    #: the record the columns are of (None for a plain table)
    record: Optional[Record] = None

    @classmethod
    def from_record(cls, rec: Record) -> "RigLog":
        """A record's columns as a rig log (the same arrays)."""
        return cls(rec.columns, rec.source, {"settings": rec.settings}, rec)

    # ---- construction -------------------------------------------------------------------
    @classmethod
    def from_arrays(cls, t, p=None, q=None, p_cmd=None, qd=None, source=None,
                    **extra) -> "RigLog":
        """Build a log from arrays: per-segment ones of shape (k, n), extras (k,) or (k, m)
        (a 2-D extra ``name`` becomes ``name_1..name_m``)."""
        t = np.asarray(t, dtype=float).reshape(-1)
        k = t.size
        per = {"p_cmd": p_cmd, "p": p, "q": q, "qd": qd}
        n = None
        for kind, arr in per.items():
            if arr is None:
                continue
            a = np.asarray(arr, dtype=float)
            a = a.reshape(k, -1) if a.ndim == 1 and k else a
            if a.ndim != 2 or a.shape[0] != k:
                raise ValueError(f"{kind}: expected shape ({k}, n), got {np.shape(arr)}")
            if n is not None and a.shape[1] != n:
                raise ValueError(f"{kind}: has {a.shape[1]} segments, others have {n}")
            n = a.shape[1]
            per[kind] = a
        cols: dict[str, np.ndarray] = {"t": t}
        for i in range(n or 0):
            for kind in SEGMENT_KINDS:
                if per[kind] is not None:
                    cols[f"{kind}_{i + 1}"] = per[kind][:, i].copy()
        for name, arr in extra.items():
            a = np.asarray(arr, dtype=float)
            if a.shape[0] != k:
                raise ValueError(f"{name}: expected {k} rows, got {a.shape}")
            if a.ndim == 1:
                cols[name] = a.copy()
            else:
                for j in range(a.shape[1]):
                    cols[f"{name}_{j + 1}"] = a[:, j].copy()
        return cls(cols, source)

    # ---- access --------------------------------------------------------------------------
    def __len__(self) -> int:
        return int(self.columns["t"].size) if "t" in self.columns else 0

    @property
    def n(self) -> int:
        """Number of segments (K * n of a record): the largest i of any ``q_i``/``p_i``/``p_cmd_i``
        column."""
        if self.record is not None:
            return self.record.fingers * self.record.segments
        return _plain_segments(self.columns)

    @property
    def t(self) -> np.ndarray:
        return self.columns["t"]

    def segments(self, kind: str) -> Optional[np.ndarray]:
        """Per-segment columns ``kind_1..kind_n`` as (k, n) (a record's of every finger, finger-major),
        or None when any is absent."""
        names = (self.record.segment_columns(kind) if self.record is not None
                 else [f"{kind}_{i + 1}" for i in range(self.n)])
        if not names or any(nm not in self.columns for nm in names):
            return None
        return np.column_stack([self.columns[nm] for nm in names])

    @property
    def p(self) -> np.ndarray:
        """Measured chamber pressures (k, n) [bar]."""
        return self._need("p")

    @property
    def q(self) -> np.ndarray:
        """Measured bending angles (k, n) [rad]."""
        return self._need("q")

    @property
    def p_cmd(self) -> Optional[np.ndarray]:
        return self.segments("p_cmd")

    @property
    def qd(self) -> Optional[np.ndarray]:
        return self.segments("qd")

    def _need(self, kind: str) -> np.ndarray:
        a = self.segments(kind)
        if a is None:
            raise KeyError(f"{self.source or 'log'}: has no {kind}_1..{kind}_{self.n} columns")
        return a

    @property
    def dt(self) -> float:
        """Median sample period [s]."""
        return float(np.median(np.diff(self.t))) if len(self) > 1 else float("nan")

    def slice(self, start: int, stop: Optional[int] = None) -> "RigLog":
        cols = {k: v[start:stop].copy() for k, v in self.columns.items()}
        rec = None
        if self.record is not None:
            r = self.record
            rec = Record(cols, dict(r.units), r.fingers, r.segments, r.space, r.groups, dict(r.settings),
                         dict(r.outcome), r.source, r.version)
        return RigLog(cols, self.source, dict(self.meta), rec)

    # ---- files -----------------------------------------------------------------------------
    def write_csv(self, path: Union[str, os.PathLike]) -> Path:
        """Write the log (a record's as the record, a plain table as a bare header row and its
        rows); the file appears complete or not at all (temp file + rename)."""
        path = Path(path)
        if self.record is not None:
            return self.record.write(path)
        names = list(self.columns)
        data = np.column_stack([self.columns[nm] for nm in names]) if names else np.empty((0, 0))
        buf = io.StringIO()
        buf.write(",".join(names) + "\n")
        np.savetxt(buf, data, delimiter=",", fmt="%.10g")
        _atomic_write(path, buf.getvalue())
        return path

    @classmethod
    def read_csv(cls, path: Union[str, os.PathLike],
                 require: Sequence[str] = ("t", "p", "q")) -> "RigLog":
        """Read a rig log strictly.

        Parameters
        ----------
        path : path of the CSV file.
        require : column names or per-segment kinds (``"p"`` means ``p_1..p_n``) that must
            be present; n is the number of ``q_i``/``p_i``/``p_cmd_i`` columns in the header.

        Raises
        ------
        RigLogError
            naming file, line and column of the first problem found.
        """
        text = _record._read_text(path)
        if _record.is_record(text):
            log = RigLog.from_record(_record._parse(str(path), text))
            if len(log) == 0:
                raise RigLogError(str(path), "no data rows after the header")
            _check_header(str(path), list(log.columns), require, n=log.n, record=log.record)
            return log
        return _parse(str(path), text, require)


# ---- parsing -----------------------------------------------------------------------------


def _parse(path: str, text: str, require: Sequence[str]) -> RigLog:
    lines = text.splitlines()
    if not lines or not lines[0].strip():
        raise RigLogError(path, "empty file: expected a header row", line=1)
    if lines[0].startswith("#"):
        raise RigLogError(path, f"a '#' line where the header row should be; a record starts with "
                                f"'{_record.MAGIC}<version>'", line=1)
    header = next(csv.reader([lines[0]]))
    names = [h.strip() for h in header]
    _check_header(path, names, require)
    data = _record.parse_rows(path, lines[1:], names, first_line=2,
                              ended_with_newline=text.endswith("\n") or text.endswith("\r"))
    if data.shape[0] == 0:
        raise RigLogError(path, "no data rows after the header", line=2)
    _record.check_time(path, data, names, first_line=2)
    cols = {nm: np.ascontiguousarray(data[:, j]) for j, nm in enumerate(names)}
    return RigLog(cols, source=path)


def _plain_segments(names) -> int:
    """A plain table's segment count: the largest i of any ``q_i``/``p_i``/``p_cmd_i`` column."""
    n = 0
    for nm in names:
        m = _SEGMENT_COLUMN.match(nm)
        if m and m["kind"] in ("q", "p", "p_cmd"):
            n = max(n, int(m["index"]))
    return n


def _check_header(path: str, names: list[str], require: Sequence[str], n: Optional[int] = None,
                  record: Optional[Record] = None) -> None:
    seen: dict[str, int] = {}
    for j, nm in enumerate(names):
        if not nm:
            raise RigLogError(path, "empty column name in the header", line=1, column=j + 1)
        if nm in seen:
            raise RigLogError(path, f"duplicate column name (also column {seen[nm] + 1})",
                              line=1, column=j + 1, name=nm)
        seen[nm] = j
    if n is None:
        n = _plain_segments(names)
    for req in require:
        if req in SEGMENT_KINDS and record is not None:
            wanted = record.segment_columns(req)
        elif req == "t" or _SEGMENT_COLUMN.match(req) or req not in SEGMENT_KINDS:
            wanted = [req]
        else:
            wanted = [f"{req}_{i + 1}" for i in range(max(n, 1))]
        for w in wanted:
            if w not in seen:
                raise RigLogError(path, f"missing column '{w}'; the header has {names}", line=1)


_atomic_write = _record.atomic_write


def atomic_write_text(path: Union[str, os.PathLike], text: str) -> Path:
    """Write text to path atomically (used for parameter files and reports)."""
    _atomic_write(Path(path), text)
    return Path(path)
