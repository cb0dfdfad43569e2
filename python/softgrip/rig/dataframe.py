"""A run's record as a pandas DataFrame (docs/views.md): :func:`read_log` for a record on disk,
CSV or MCAP alike, :func:`to_dataframe` for a :class:`softgrip.rig.record.Record` or any result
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

from .frame import record_frame, series_frame
from .mcap_log import MAGIC, read_mcap
from .record import Record, _check_layout, read

__all__ = ["read_log", "to_dataframe", "from_dataframe", "read_record", "series_frame"]

PathLike = Union[str, os.PathLike]


def read_record(path: PathLike) -> Record:
    """The record of a CSV or MCAP file (told apart by the file's first bytes)."""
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
    return record_frame(_as_record(obj))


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
