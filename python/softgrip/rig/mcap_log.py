"""A run's record as MCAP (https://mcap.dev), the log format Foxglove opens (docs/views.md).

:func:`write_mcap` writes every column of a :class:`softgrip.rig.record.Record` as JSON messages on
JSON-Schema channels (the map of :mod:`softgrip.rig.channels`: ``/run``, ``/finger<k>``,
``/finger<k>/camera_tip``, ``/reference``, ``/rig_timing``, ``/object``, ``/controller``), one
message per channel and period, logged at the period's time; the run's events
(:mod:`softgrip.rig.events`) on ``/events`` as ``foxglove.Log``; the record's header block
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
from typing import Union

import numpy as np

from .channels import channel_fields, topics
from .mcap_write import EVENTS_TOPIC, LOG_SCHEMA, MAGIC, RECORD_METADATA, _mcap, write_mcap
from .record import Record, RecordError, _parse, check_time

__all__ = ["write_mcap", "read_mcap", "is_mcap", "MAGIC", "EVENTS_TOPIC", "LOG_SCHEMA"]

PathLike = Union[str, os.PathLike]


def is_mcap(path: PathLike) -> bool:
    with open(path, "rb") as fh:
        return fh.read(len(MAGIC)) == MAGIC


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
                                "(written by softgrip convert / softgrip.rig.mcap_log.write_mcap)")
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
