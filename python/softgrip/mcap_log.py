"""A run's record as MCAP (https://mcap.dev), the log format Foxglove opens (docs/views.md).

:func:`write_mcap` writes every column of a :class:`softgrip.record.Record` as JSON messages on
JSON-Schema channels (the map of :mod:`softgrip.record_channels`: ``/run``, ``/finger<k>``,
``/finger<k>/camera_tip``, ``/reference``, ``/rig_timing``, ``/object``, ``/controller``), one
message per channel and period, logged at the period's time; the run's events
(:mod:`softgrip.record_events`) on ``/events`` as ``foxglove.Log``; the record's header block
(layout, units, settings, outcome) as the metadata ``softgrip.record`` and the settings, one
entry per key, as the metadata ``settings``.

:func:`read_mcap` reads such a file back to the same record: the header through the record's
own parser, every value from its field (JSON numbers are written with Python's shortest
round-trip repr, so each double comes back bit for bit). Needs the ``mcap`` package
(``pip install softgrip[views]``).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Union

import numpy as np

from .record import Record, RecordError, _parse, atomic_file, check_time
from .record_channels import Field, channel_fields, channel_schema, topics
from .record_events import events

__all__ = ["write_mcap", "read_mcap", "is_mcap", "MAGIC", "EVENTS_TOPIC", "LOG_SCHEMA"]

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


def is_mcap(path: PathLike) -> bool:
    with open(path, "rb") as fh:
        return fh.read(len(MAGIC)) == MAGIC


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


def _read_raw(path: str):
    """The record metadata and every message's JSON by topic, in sequence order."""
    _, make_reader = _mcap()
    meta, by_topic = None, {}
    try:
        with open(path, "rb") as fh:
            reader = make_reader(fh)
            for m in reader.iter_metadata():
                if m.name == RECORD_METADATA:
                    meta = dict(m.metadata)
            for _schema, channel, message in reader.iter_messages(log_time_order=False):
                if channel.topic != EVENTS_TOPIC:
                    by_topic.setdefault(channel.topic, []).append((message.sequence, message.data))
    except OSError as exc:
        raise RecordError(path, f"cannot read: {exc.strerror or exc}") from None
    except Exception as exc:  # the mcap package's own errors: a truncated or foreign file
        raise RecordError(path, f"not a readable MCAP file ({type(exc).__name__}: {exc})") from None
    if meta is None or "header" not in meta:
        raise RecordError(path, f"an MCAP file without the '{RECORD_METADATA}' metadata: not a softgrip record "
                                "(written by softgrip convert / softgrip.mcap_log.write_mcap)")
    return meta, by_topic


def read_mcap(path: PathLike) -> Record:
    """A record from an MCAP file :func:`write_mcap` wrote. @raise RecordError naming the file
    and what is wrong (no record metadata, a channel missing or short, a field missing)."""
    path = str(path)
    meta, by_topic = _read_raw(path)
    rec = _parse(path, meta["header"])  # the header block, checked as a CSV's is
    rows = int(meta.get("rows", "0"))
    fields = channel_fields(rec)
    values = {f.column: np.empty(rows) for f in fields}
    for topic, fs in topics(fields).items():
        msgs = sorted(by_topic.get(topic, []), key=lambda m: m[0])
        if [s for s, _ in msgs] != list(range(rows)):
            raise RecordError(path, f"channel {topic}: {len(msgs)} messages with sequences not 0..{rows - 1} "
                                    f"(the record has {rows} periods)")
        for r, (_, data) in enumerate(msgs):
            msg = json.loads(data)
            for f in fs:
                try:
                    values[f.column][r] = msg[f.field] if f.index is None else msg[f.field][f.index]
                except (KeyError, IndexError, TypeError):
                    raise RecordError(path, f"channel {topic} message {r}: no field '{f.field}'"
                                            + ("" if f.index is None else f"[{f.index}]"), name=f.column) from None
    rec.columns = {nm: values[nm] for nm in rec.units}
    data = np.column_stack(list(rec.columns.values())) if rows else np.empty((0, len(rec.units)))
    check_time(path, data, list(rec.columns), first_line=1)
    return rec
