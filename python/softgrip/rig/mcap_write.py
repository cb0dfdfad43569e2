"""Writing a run's record as MCAP (https://mcap.dev; the reader and the format's description:
:mod:`softgrip.rig.mcap_log`): every column as JSON messages on the channels of
:mod:`softgrip.rig.channels`, the run's events on ``/events``, the header block as metadata.
Needs the ``mcap`` package (``pip install softgrip[views]``).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import TYPE_CHECKING, Union

from .atomic import atomic_file
from .channels import Field, channel_fields, channel_schema, topics
from .events import events
from .record_error import RecordError

if TYPE_CHECKING:
    from .record import Record

__all__ = ["write_mcap", "MAGIC", "EVENTS_TOPIC", "LOG_SCHEMA", "RECORD_METADATA"]

MAGIC = b"\x89MCAP0\r\n"
EVENTS_TOPIC = "/events"
RECORD_METADATA = "softgrip.record"

#: Foxglove's log message (foxglove.Log, JSON-Schema flavour): its Log panel lists these.
LOG_SCHEMA = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "foxglove.Log", "description": "A log message", "type": "object",
    "properties": {
        "timestamp": {"type": "object", "title": "time",
                      "properties": {"sec": {"type": "integer", "minimum": 0},
                                     "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999}},
                      "required": ["sec", "nsec"]},
        "level": {"type": "integer", "enum": [0, 1, 2, 3, 4, 5],
                  "description": "foxglove.LogLevel: 1 DEBUG, 2 INFO, 3 WARNING, 4 ERROR, 5 FATAL"},
        "message": {"type": "string"}, "name": {"type": "string"},
        "file": {"type": "string"}, "line": {"type": "integer", "minimum": 0},
    },
    "required": ["timestamp", "level", "message", "name", "file", "line"],
}
PathLike = Union[str, os.PathLike]


def _mcap():
    try:
        from mcap.reader import make_reader
        from mcap.writer import Writer
    except ImportError:
        raise RuntimeError("MCAP needs the mcap package: pip install mcap (or softgrip[views])") from None
    return Writer, make_reader


def _log_times(rec: Record) -> list[int]:
    t = rec.t
    if t.size and t[0] < 0:
        raise RecordError(rec.source or "record", f"time {t[0]:.9g} s < 0: MCAP log times start at 0",
                          line=None, name="t")
    return [int(round(x * 1e9)) for x in t.tolist()]


def _messages(rec: Record, fields: list[Field]) -> list[dict]:
    """One message per period for a channel's fields (arrays filled by segment index)."""
    cols = [rec.columns[f.column].tolist() for f in fields]
    t = rec.t.tolist()
    sizes: dict = {}
    for f in fields:
        if f.index is not None:
            sizes[f.field] = max(sizes.get(f.field, 0), f.index + 1)
    out = []
    for r in range(len(t)):
        msg: dict = {"t": t[r]}
        for name, n in sizes.items():
            msg[name] = [0.0] * n
        for f, c in zip(fields, cols):
            if f.index is None:
                msg[f.field] = c[r]
            else:
                msg[f.field][f.index] = c[r]
        out.append(msg)
    return out


def _metadata(rec: Record) -> dict:
    return {"header": rec.header(), "schema_version": str(rec.version), "rows": str(len(rec))}


def write_mcap(rec: Record, path: PathLike) -> Path:
    """Write ``rec`` as MCAP (the file appears complete or not at all: temp file + rename)."""
    Writer, _ = _mcap()
    path = Path(path)
    by_topic = topics(channel_fields(rec))
    stamps = _log_times(rec)
    with atomic_file(path, "wb") as fh:
        w = Writer(fh)
        w.start(profile="", library="softgrip")
        channels = {}
        for topic, fields in by_topic.items():
            schema = channel_schema(topic, fields)
            sid = w.register_schema(schema["title"], "jsonschema", json.dumps(schema).encode())
            units = json.dumps({f.column: f.unit for f in fields})
            channels[topic] = (w.register_channel(topic, "json", sid, {"record_units": units}),
                               _messages(rec, fields))
        log_sid = w.register_schema("foxglove.Log", "jsonschema", json.dumps(LOG_SCHEMA).encode())
        log_ch = w.register_channel(EVENTS_TOPIC, "json", log_sid)
        by_row: dict = {}
        for e in events(rec):
            by_row.setdefault(e.row, []).append(e)
        seq = 0
        for r, ns in enumerate(stamps):
            for ch, msgs in channels.values():
                w.add_message(ch, log_time=ns, publish_time=ns, sequence=r, data=json.dumps(msgs[r]).encode())
            for e in by_row.get(r, ()):
                msg = {"timestamp": {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000},
                       "level": e.level, "message": e.message, "name": e.name, "file": "", "line": 0}
                w.add_message(log_ch, log_time=ns, publish_time=ns, sequence=seq, data=json.dumps(msg).encode())
                seq += 1
        w.add_metadata(RECORD_METADATA, _metadata(rec))
        w.add_metadata("settings", {k: v if isinstance(v, str) else json.dumps(v) for k, v in rec.settings.items()})
        w.finish()
    return path
