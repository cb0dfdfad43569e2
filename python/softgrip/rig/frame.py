"""Time series as pandas DataFrames laid out one way (docs/views.md): index ``t`` [s], one
column per series, ``attrs["units"]`` by column (``t`` included). A run's record
(:func:`record_frame`) adds its layout, settings and outcome to ``attrs``; any other series
(:func:`series_frame`) the attrs its caller gives. Needs pandas.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .record import Record

__all__ = ["record_frame", "series_frame"]


def _pandas():
    try:
        import pandas as pd
    except ImportError:
        raise RuntimeError("DataFrames need pandas: pip install pandas (or softgrip[views])") from None
    return pd


def record_frame(rec: Record):
    """The record as a DataFrame: time index ``t``, one column per other record column, the
    units and layout in ``attrs`` (docs/views.md)."""
    pd = _pandas()
    names = [nm for nm in rec.columns if nm != "t"]
    df = pd.DataFrame({nm: rec.columns[nm] for nm in names}, index=pd.Index(rec.t, name="t"), columns=names)
    df.attrs.update({"units": dict(rec.units), "fingers": rec.fingers, "segments": rec.segments,
                     "space": rec.space, "groups": list(rec.groups), "settings": dict(rec.settings),
                     "outcome": dict(rec.outcome), "source": rec.source, "schema_version": rec.version})
    return df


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
