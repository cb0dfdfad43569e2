"""A study's table as a pandas DataFrame (docs/views.md, docs/sweep.md "Results"), laid out as
``softgrip.read_log``'s frames where a table of runs can be: one row per run and controller,
indexed by its row number (``row``: the ROW of ``softgrip sweep --replay DIR ROW``), every
column of ``results.parquet`` in its order, and ``attrs["units"]`` by column (``row``
included). The units come from where each input is defined: the finger's parameters, the
virtual rig's and the gripper's settings tables (``softgrip.settings``), the metrics below.
"1" is a number without unit; "" a text column or a controller gain (its unit is the
controller keyword's, docs/control.md).
"""

from __future__ import annotations

import re
from pathlib import Path

__all__ = ["results_frame", "column_unit", "METRIC_UNITS"]

#: The result columns of finger and grasp studies (softgrip.study.run, .grasp_run).
METRIC_UNITS = {
    "run": "1", "controller": "", "cell": "1", "rmse": "rad", "rmse_1": "rad", "rmse_2": "rad",
    "max_error": "rad", "max_p_cmd": "bar", "max_p_chamber": "bar", "fault_samples": "1", "failed": "1",
    "run_time_s": "s", "rmse_locked_x": "m", "rmse_locked_y": "m", "rmse_shaped_x": "m", "rmse_shaped_y": "m",
    "rmse_object_x": "m", "rmse_object_y": "m", "rmse_object_angle": "rad", "dropped": "1", "drop_time": "s",
    "max_slip": "m", "error": "",
}
FINGER_UNITS = {"lengths": "m", "masses": "kg", "stiffness": "N m/rad", "damping": "N m s/rad", "alpha": "N m/bar"}
_PER_FINGER = re.compile(r"^f\d+\.")     # a hand's finger k > 1: f<k>.<column>
_PER_SEGMENT = re.compile(r"^(.*)_\d+$")  # a per-segment input: <column>_<i>


def _setting_unit(table, key: str):
    try:
        unit = table[key].unit
    except KeyError:
        return None
    return unit or "1"


def column_unit(column: str) -> str:
    """The unit of a result column (an input or a metric); "" when not tabulated."""
    from ..settings import gripper_settings, rig_settings

    if column in METRIC_UNITS:
        return METRIC_UNITS[column]
    if re.fullmatch(r"rmse_f\d+", column):
        return "rad"
    group, _, key = _PER_FINGER.sub("", column).partition(".")
    base = m.group(1) if (m := _PER_SEGMENT.match(key)) else key
    if group in ("finger", "finger1", "finger2"):
        return FINGER_UNITS.get(base, "")
    if group == "estimate":
        return "1"  # factors on the true finger's parameters
    if group in ("rig", "rig1", "rig2"):
        return _setting_unit(rig_settings(), key) or _setting_unit(rig_settings(), base) or ""
    if group in ("object", "contact"):
        return _setting_unit(gripper_settings(), f"{group}.{key}") or ""
    return "bar" if key == "p_max" else ""


def results_frame(study_or_table):
    """A study folder's ``results.parquet`` (or a table ``softgrip.study.sweep`` returned) as a
    DataFrame: index ``row``, units in ``attrs["units"]``, the folder in ``attrs["source"]``."""
    import pyarrow as pa

    from .results import ResultStore

    source = None
    if isinstance(study_or_table, pa.Table):
        table = study_or_table
    else:
        source = str(study_or_table)
        table = ResultStore.read(Path(study_or_table))
    df = table.to_pandas()
    df.index.name = "row"
    df.attrs.update({"units": {"row": "1", **{c: column_unit(c) for c in df.columns}}, "source": source})
    return df
