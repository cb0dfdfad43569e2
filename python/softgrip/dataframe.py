"""A run's record as a pandas DataFrame (docs/views.md): :func:`read_log` for a record on disk,
CSV or MCAP alike, :func:`to_dataframe` for a :class:`softgrip.record.Record` or any result
that carries one (``ClosedLoopResult``, ``TipRunResult``, ``GraspResult``, ``RigLog``...).

The frame is a view of the record, not a copy of its layout rules: one column per record
column in the record's order, indexed by ``t`` [s]; ``attrs`` carries the units by column
(``attrs["units"]``, ``t`` included), the layout (``fingers``, ``segments``, ``space``,
``groups``), the run's ``settings`` and ``outcome``. :func:`from_dataframe` turns such a frame
back into the record (checked against the schema as a file is). Needs pandas.

A result whose time series is not a run's record (an open-loop :class:`softgrip.Trajectory`, a
:class:`softgrip.ValidationResult`, a ``tip_reach.ProjectedReference``) gets the same layout
from :func:`series_frame`: index ``t`` [s], ``attrs["units"]`` by column, ``t`` included.
"""

from __future__ import annotations

import os
from typing import Union

import numpy as np

from .record import Record, _check_layout, read

__all__ = ["read_log", "to_dataframe", "from_dataframe", "read_record", "series_frame"]

PathLike = Union[str, os.PathLike]


def _pandas():
    try:
        import pandas as pd
    except ImportError:
        raise RuntimeError("DataFrames need pandas: pip install pandas (or softgrip[views])") from None
    return pd


def read_record(path: PathLike) -> Record:
    """The record of a CSV or MCAP file (told apart by the file's first bytes)."""
    from .mcap_log import MAGIC, read_mcap

    try:
        with open(path, "rb") as fh:
            head = fh.read(len(MAGIC))
    except OSError:
        head = b""  # let read() report the path
    return read_mcap(path) if head == MAGIC else read(path)


def _as_record(obj) -> Record:
    if isinstance(obj, Record):
        return obj
    rec = obj.to_record() if hasattr(obj, "to_record") else getattr(obj, "record", None)
    if not isinstance(rec, Record):
        raise TypeError(f"{type(obj).__name__} carries no record (a Record, or a result with .to_record() / .record)")
    return rec


def to_dataframe(obj):
    """``obj``'s record as a DataFrame: time index ``t``, one column per other record column."""
    pd = _pandas()
    rec = _as_record(obj)
    names = [nm for nm in rec.columns if nm != "t"]
    df = pd.DataFrame({nm: rec.columns[nm] for nm in names}, index=pd.Index(rec.t, name="t"), columns=names)
    df.attrs.update({"units": dict(rec.units), "fingers": rec.fingers, "segments": rec.segments,
                     "space": rec.space, "groups": list(rec.groups), "settings": dict(rec.settings),
                     "outcome": dict(rec.outcome), "source": rec.source, "schema_version": rec.version})
    return df


def read_log(path: PathLike):
    """A record on disk (CSV or MCAP) as a DataFrame (:func:`to_dataframe`)."""
    return to_dataframe(read_record(path))


def from_dataframe(df) -> Record:
    """The record of a frame :func:`to_dataframe` made (its attrs say the layout and units).
    @raise KeyError for attrs it lacks, RecordError for columns that are not the schema's."""
    a = df.attrs
    for key in ("units", "fingers", "segments", "space"):
        if key not in a:
            raise KeyError(f"DataFrame.attrs has no '{key}': not a frame of a softgrip record")
    cols = {"t": np.ascontiguousarray(df.index.to_numpy(dtype=float))}
    cols.update({str(nm): np.ascontiguousarray(df[nm].to_numpy(dtype=float)) for nm in df.columns})
    rec = Record(cols, {nm: a["units"].get(nm) for nm in cols}, int(a["fingers"]), int(a["segments"]), str(a["space"]),
                 tuple(a.get("groups", ())), dict(a.get("settings", {})), dict(a.get("outcome", {})), a.get("source"),
                 int(a.get("schema_version", 1)))
    _check_layout(rec)
    return rec


def series_frame(t, columns: dict, units: dict, **attrs):
    """A time series that is not a run's record as a DataFrame laid out as :func:`read_log`'s:
    index ``t`` [s], one column per entry of ``columns`` (name -> (T,) array) in their order,
    ``attrs["units"]`` for every column and ``t``, then ``attrs``.
    @raise ValueError naming a column whose length is not t's or whose unit is not given."""
    pd = _pandas()
    t = np.asarray(t, dtype=float)
    for nm, col in columns.items():
        if len(col) != len(t):
            raise ValueError(f"column {nm}: {len(col)} values for {len(t)} times")
        if nm not in units:
            raise ValueError(f"column {nm}: no unit given")
    df = pd.DataFrame({nm: np.asarray(col) for nm, col in columns.items()}, index=pd.Index(t, name="t"),
                      columns=list(columns))
    df.attrs.update({"units": {"t": "s", **{nm: units[nm] for nm in columns}}, **attrs})
    return df
