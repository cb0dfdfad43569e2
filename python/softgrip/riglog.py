"""Rig logs: the CSV of docs/conventions.md section 5, read strictly and written atomically.

A log has one row per control period and a header row. Columns: ``t`` [s], then per segment
i = 1..n ``p_cmd_i`` (commanded bar), ``p_i`` (measured bar), ``q_i`` (measured rad);
optionally ``qd_i`` (reference rad), ``x_tip``, ``y_tip`` [m], ``fx``, ``fy`` [N] and anything
else a controller logs (kept as is; softgrip-rig names them ``ctrl_<signal>``). Only ``t``,
``p_i`` and ``q_i`` are needed to identify.

Bad files are refused with :class:`RigLogError`, whose message names the file, the line
(1-based, the header is line 1) and the column (1-based, and its name): missing columns,
non-numeric or empty cells, NaN values, a row with the wrong number of fields (a truncated
last line says so), time that does not increase.
"""

from __future__ import annotations

import csv
import io
import math
import os
import re
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Mapping, Optional, Sequence, Union

import numpy as np

__all__ = ["RigLog", "RigLogError"]

_SEGMENT_COLUMN = re.compile(r"^(?P<kind>[A-Za-z_]+?)_(?P<index>[1-9][0-9]*)$")
# Per-segment kinds the format knows (others with an _i suffix are kept as plain columns).
SEGMENT_KINDS = ("p_cmd", "p", "q", "qd")


class RigLogError(ValueError):
    """A rig log that cannot be used; ``path``, ``line`` and ``column`` say where."""

    def __init__(self, path: str, message: str, line: Optional[int] = None,
                 column: Optional[int] = None, name: Optional[str] = None):
        where = str(path)
        if line is not None:
            where += f":{line}"
            if column is not None:
                where += f":{column}"
        col = f" (column '{name}')" if name is not None else ""
        super().__init__(f"{where}: {message}{col}")
        self.path, self.line, self.column, self.name = str(path), line, column, name


@dataclass
class RigLog:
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
        """Number of segments: the largest i of any ``q_i``/``p_i``/``p_cmd_i`` column."""
        best = 0
        for name in self.columns:
            m = _SEGMENT_COLUMN.match(name)
            if m and m["kind"] in ("q", "p", "p_cmd"):
                best = max(best, int(m["index"]))
        return best

    @property
    def t(self) -> np.ndarray:
        return self.columns["t"]

    def segments(self, kind: str) -> Optional[np.ndarray]:
        """Per-segment columns ``kind_1..kind_n`` as (k, n), or None when any is absent."""
        names = [f"{kind}_{i + 1}" for i in range(self.n)]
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
        return RigLog({k: v[start:stop].copy() for k, v in self.columns.items()}, self.source,
                      dict(self.meta))

    # ---- files -----------------------------------------------------------------------------
    def write_csv(self, path: Union[str, os.PathLike]) -> Path:
        """Write the log; the file appears complete or not at all (temp file + rename)."""
        path = Path(path)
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
        path = Path(path)
        try:
            raw = path.read_bytes()
        except OSError as exc:
            raise RigLogError(str(path), f"cannot read: {exc.strerror or exc}") from None
        try:
            text = raw.decode("utf-8-sig")
        except UnicodeDecodeError as exc:
            raise RigLogError(str(path), f"not UTF-8 text (byte {exc.start})") from None
        return _parse(str(path), text, require)


# ---- parsing -----------------------------------------------------------------------------


def _parse(path: str, text: str, require: Sequence[str]) -> RigLog:
    lines = text.splitlines()
    if not lines or not lines[0].strip():
        raise RigLogError(path, "empty file: expected a header row", line=1)
    header = next(csv.reader([lines[0]]))
    names = [h.strip() for h in header]
    _check_header(path, names, require)
    width = len(names)
    body = lines[1:]
    ended_with_newline = text.endswith("\n") or text.endswith("\r")
    data = _fast_parse(body, width)
    if data is None:  # something is off: find it row by row for a precise message
        data = _slow_parse(path, body, names, ended_with_newline)
    _check_values(path, data, names)
    cols = {nm: np.ascontiguousarray(data[:, j]) for j, nm in enumerate(names)}
    return RigLog(cols, source=path)


def _check_header(path: str, names: list[str], require: Sequence[str]) -> None:
    seen: dict[str, int] = {}
    for j, nm in enumerate(names):
        if not nm:
            raise RigLogError(path, "empty column name in the header", line=1, column=j + 1)
        if nm in seen:
            raise RigLogError(path, f"duplicate column name (also column {seen[nm] + 1})",
                              line=1, column=j + 1, name=nm)
        seen[nm] = j
    n = 0
    for nm in names:
        m = _SEGMENT_COLUMN.match(nm)
        if m and m["kind"] in ("q", "p", "p_cmd"):
            n = max(n, int(m["index"]))
    for req in require:
        wanted = [req] if req == "t" or _SEGMENT_COLUMN.match(req) or req not in SEGMENT_KINDS \
            else [f"{req}_{i + 1}" for i in range(max(n, 1))]
        for w in wanted:
            if w not in seen:
                raise RigLogError(path, f"missing column '{w}'; the header has {names}", line=1)


def _fast_parse(body: list[str], width: int) -> Optional[np.ndarray]:
    """numpy's C parser for the common, clean case; None when anything needs a closer look."""
    if not body:
        return np.empty((0, width))
    if any(not ln.strip() for ln in body):
        return None  # blank lines would shift line numbers: let the slow path report them
    try:
        data = np.loadtxt(body, delimiter=",", ndmin=2, dtype=float)
    except ValueError:
        return None
    if data.shape != (len(body), width) or not np.isfinite(data).all():
        return None
    return data


def _slow_parse(path: str, body: list[str], names: list[str], ended_with_newline: bool) -> np.ndarray:
    width = len(names)
    rows = []
    for r, fields in enumerate(csv.reader(body)):
        line = r + 2
        last = r == len(body) - 1
        if not fields or all(not f.strip() for f in fields):
            raise RigLogError(path, "blank line inside the data", line=line)
        if len(fields) != width:
            if last and len(fields) < width:
                hint = "" if ended_with_newline else " and no final newline"
                raise RigLogError(path, f"truncated last line: {len(fields)} of {width} fields"
                                        f"{hint} (was the log cut off?)", line=line)
            raise RigLogError(path, f"{len(fields)} fields, expected {width} as in the header",
                              line=line)
        row = []
        for j, cell in enumerate(fields):
            s = cell.strip()
            if not s:
                raise RigLogError(path, "empty cell", line=line, column=j + 1, name=names[j])
            try:
                v = float(s)
            except ValueError:
                raise RigLogError(path, f"'{s}' is not a number", line=line, column=j + 1,
                                  name=names[j]) from None
            if math.isnan(v):
                raise RigLogError(path, "NaN value (a sensor dropout?); NaN rows are not "
                                        "used silently: remove or repair the row",
                                  line=line, column=j + 1, name=names[j])
            if math.isinf(v):
                raise RigLogError(path, f"infinite value '{s}'", line=line, column=j + 1,
                                  name=names[j])
            row.append(v)
        rows.append(row)
    return np.array(rows, dtype=float).reshape(len(rows), width)


def _check_values(path: str, data: np.ndarray, names: list[str]) -> None:
    if data.shape[0] == 0:
        raise RigLogError(path, "no data rows after the header", line=2)
    if "t" in names:
        j = names.index("t")
        t = data[:, j]
        bad = np.flatnonzero(~(np.diff(t) > 0))
        if bad.size:
            r = int(bad[0]) + 1
            raise RigLogError(path, f"time does not increase: {t[r]:.9g} s after {t[r - 1]:.9g} s "
                                    f"on line {r + 1}", line=r + 2, column=j + 1, name="t")


def _atomic_write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", newline="") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def atomic_write_text(path: Union[str, os.PathLike], text: str) -> Path:
    """Write text to path atomically (used for parameter files and reports)."""
    _atomic_write(Path(path), text)
    return Path(path)
