"""The record's columns as message channels (docs/views.md): which field of which channel each
column of a :class:`softgrip.rig.record.Record` is, and each channel's JSON Schema.

This is a view of the one record (docs/conventions.md section 5), not another log shape: the
map is made from the record's own layout (``Record.segment_column``, ``finger_column``,
``group``, ``reference_names``), every column lands in exactly one field, and a record comes
back from the channels column for column. The MCAP writer and reader (:mod:`softgrip.rig.mcap_log`)
use it; Foxglove plots ``/finger1.q[0]`` against ``/finger1.qd[0]``.

Channels, per period:

- ``/run``: ``t``, ``fault`` (and ``lyapunov`` with the analysis group);
- ``/finger<k>``: the per-segment arrays ``q, p, p_cmd`` (joint space also ``qd, dqd, ddqd``;
  the truth ``q_true, dq_true, p_chamber``) and the per-finger ``x_tip, y_tip, fx, fy``;
- ``/finger<k>/camera_tip``: the camera tip the controller saw (``t_capture, x, y, valid, seq``);
- ``/reference``: a fingertip's or the gripper's reference (joint references are per finger);
- ``/rig_timing``, ``/object``: those groups' columns under their own names;
- ``/controller``: the controller's signals (the ``ctrl_`` columns, named as in the record).

Every message also carries ``t`` (the period's time [s]) so a panel can plot against it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, TYPE_CHECKING

if TYPE_CHECKING:
    from .record import Record

__all__ = ["Field", "channel_fields", "channel_schema", "topics"]

#: Per-segment quantities (arrays of n per finger), in the record's order.
SEGMENT_BASES = ("q", "p", "p_cmd", "qd", "dqd", "ddqd", "q_true", "dq_true", "p_chamber")
#: Per-finger scalars of the finger channel.
FINGER_BASES = ("x_tip", "y_tip", "fx", "fy")
#: The camera tip group's columns and their field names on the camera channel.
TIP_FIELDS = (("tip_t", "t_capture"), ("tip_x", "x"), ("tip_y", "y"), ("tip_valid", "valid"), ("tip_seq", "seq"))
RUN = "/run"


@dataclass(frozen=True)
class Field:
    """Column ``column`` [``unit``] is ``field`` of channel ``topic`` (element ``index`` of an
    array field, or the field itself when ``index`` is None)."""

    column: str
    topic: str
    field: str
    index: Optional[int]
    unit: str


def finger_topic(k: int) -> str:
    return f"/finger{k}"


def _finger_fields(rec: Record) -> dict:
    out = {}
    for k in range(1, rec.fingers + 1):
        topic = finger_topic(k)
        for base in SEGMENT_BASES:
            for i in range(1, rec.segments + 1):
                out[rec.segment_column(base, k, i)] = (topic, base, i - 1)
        for base in FINGER_BASES:
            out[rec.finger_column(base, k)] = (topic, base, None)
        for base, name in TIP_FIELDS:
            out[rec.finger_column(base, k)] = (topic + "/camera_tip", name, None)
    return out


def channel_fields(rec: Record) -> list[Field]:
    """Every column of ``rec`` as a :class:`Field`, in the record's column order.
    @raise ValueError naming a column that has no place (a record this map does not know)."""
    per_finger = _finger_fields(rec)
    grouped = {nm: "/" + g for g in ("rig_timing", "object") for nm in rec.group(g)}
    reference = set(rec.reference_names)
    out = []
    for nm in rec.columns:
        unit = rec.units[nm]
        if nm in ("t", "fault", "lyapunov"):
            out.append(Field(nm, RUN, nm, None, unit))
        elif nm in per_finger:
            topic, field, index = per_finger[nm]
            out.append(Field(nm, topic, field, index, unit))
        elif nm in reference:
            out.append(Field(nm, "/reference", nm, None, unit))
        elif nm in grouped:
            out.append(Field(nm, grouped[nm], nm, None, unit))
        elif nm.startswith("ctrl_"):
            out.append(Field(nm, "/controller", nm, None, unit))  # (a signal may be named "t")
        else:
            raise ValueError(f"record column '{nm}' has no channel ({rec.fingers} x {rec.segments}, "
                             f"{rec.space}, groups {list(rec.groups)})")
    return out


def topics(fields: list[Field]) -> dict:
    """The fields by channel, channels in the order of their first column."""
    out: dict = {}
    for f in fields:
        out.setdefault(f.topic, []).append(f)
    return out


def _title(topic: str) -> str:
    """``/finger2/camera_tip`` -> ``softgrip.finger.model.camera_tip`` (one schema name per kind)."""
    return "softgrip." + ".".join(p.rstrip("0123456789") for p in topic.strip("/").split("/"))


def channel_schema(topic: str, fields: list[Field]) -> dict:
    """The JSON Schema (draft 2020-12) of one channel's messages: every field required, no other
    property; an array field has exactly as many numbers as the record has segments."""
    props: dict = {"t": {"type": "number", "description": "time of the period [s]"}}
    arrays: dict = {}
    for f in fields:
        if f.field == "t" and f.column != "t":
            raise ValueError(f"record column '{f.column}' would be field 't' of {topic}, the period's time")
        if f.index is None:
            props[f.field] = {"type": "number", "description": f"record column {f.column} [{f.unit}]"}
        else:
            arrays.setdefault(f.field, []).append(f)
    for name, fs in arrays.items():
        props[name] = {"type": "array", "items": {"type": "number"}, "minItems": len(fs), "maxItems": len(fs),
                       "description": f"per segment [{fs[0].unit}]: record columns {', '.join(f.column for f in fs)}"}
    return {"$schema": "https://json-schema.org/draft/2020-12/schema", "title": _title(topic),
            "type": "object", "properties": props, "required": list(props), "additionalProperties": False}
