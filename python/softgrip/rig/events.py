"""The moments of a run worth a marker, found in its record: a controller fault starting or
clearing, every chamber commanded to 0 bar (a vent), the camera tip lost or back, a period
that overran, the end of the run. The MCAP writer puts them on a ``foxglove.Log`` channel and
``softgrip view`` draws them as vertical markers; both take them from here.

Derived, not stored: a record has no event column, so these are read off the columns the
record has (``fault``, ``p_cmd_*``, ``tip_valid``, ``overrun``), row by row.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .record import Record

__all__ = ["Event", "events", "FAULT_NAMES", "INFO", "WARNING", "ERROR"]

# foxglove.LogLevel values
INFO, WARNING, ERROR = 2, 3, 4

#: No new camera tip (tip_seq unchanged) for this long [s] is a "camera silent" event: the rig's
#: default tip.max_age_ms (docs/rig.md), past which a fingertip run vents or holds.
CAMERA_SILENCE_S = 0.1

#: ControllerFault (cpp/include/softgrip/core/controller_types.hpp) by code.
FAULT_NAMES = {1: "non-finite measurement", 2: "non-finite reference", 3: "invalid time step"}


@dataclass(frozen=True)
class Event:
    """Something that happened in period ``row`` (time ``t`` [s])."""

    row: int
    t: float
    level: int
    name: str
    message: str


def _onsets(flag: np.ndarray) -> np.ndarray:
    """Rows where a 0/1 flag goes from 0 to 1 (row 0 counts when it starts at 1)."""
    f = np.asarray(flag) != 0
    return np.flatnonzero(f & ~np.concatenate([[False], f[:-1]]))


def _fault_events(rec: Record) -> list[Event]:
    code = rec.fault
    prev = np.concatenate([[0], code[:-1]])
    out = []
    for r in np.flatnonzero(code != prev):
        c, t = int(code[r]), float(rec.t[r])
        if c == 0:
            out.append(Event(int(r), t, INFO, "fault", f"controller fault {int(prev[r])} cleared"))
        else:
            out.append(Event(int(r), t, ERROR, "fault",
                             f"controller fault {c} ({FAULT_NAMES.get(c, 'unknown')}): zero pressure commanded"))
    return out


def _vent_events(rec: Record) -> list[Event]:
    p_cmd = rec.flat("p_cmd")
    vented = np.all(p_cmd == 0.0, axis=1)
    was_on = np.concatenate([[False], np.any(p_cmd[:-1] > 0.0, axis=1)])
    return [Event(int(r), float(rec.t[r]), WARNING, "vent", "every chamber commanded to 0 bar")
            for r in np.flatnonzero(vented & was_on)]


def _tip_events(rec: Record) -> list[Event]:
    out = []
    for k in range(1, rec.fingers + 1):
        col = rec.finger_column("tip_valid", k)
        if col not in rec.columns:
            continue
        valid = rec.columns[col] != 0
        for r in np.flatnonzero(valid[:-1] & ~valid[1:]) + 1:
            out.append(Event(int(r), float(rec.t[r]), WARNING, "camera", f"finger {k}: camera tip lost"))
        for r in np.flatnonzero(~valid[:-1] & valid[1:]) + 1:
            out.append(Event(int(r), float(rec.t[r]), INFO, "camera", f"finger {k}: camera tip valid"))
        out += _silences(rec, k)
    return out


def _silences(rec: Record, k: int) -> list[Event]:
    """Stretches with no new camera tip (its seq unchanged) longer than CAMERA_SILENCE_S, from
    the first sample: marked where the silence passes that length and where a tip comes again."""
    seq, t = rec.columns[rec.finger_column("tip_seq", k)], rec.t
    if t.size == 0 or not np.any(rec.columns[rec.finger_column("tip_valid", k)] != 0):
        return []
    new = np.flatnonzero(np.diff(seq) != 0) + 1  # rows with a new sample
    if new.size == 0:
        return []
    out = []
    for a, b in zip(new, np.append(new[1:], t.size)):
        late = a + int(np.searchsorted(t[a:b], t[a] + CAMERA_SILENCE_S))
        if late < b:
            out.append(Event(int(late), float(t[late]), WARNING, "camera",
                             f"finger {k}: no new camera tip for {1e3 * CAMERA_SILENCE_S:.0f} ms"))
            if b < t.size:
                out.append(Event(int(b), float(t[b]), INFO, "camera",
                                 f"finger {k}: camera tip again after {1e3 * (t[b] - t[a]):.0f} ms"))
    return out


def _overrun_events(rec: Record) -> list[Event]:
    if "overrun" not in rec.columns:
        return []
    return [Event(int(r), float(rec.t[r]), WARNING, "overrun", "the period finished after the next deadline")
            for r in _onsets(rec.columns["overrun"])]


def events(rec: Record) -> list[Event]:
    """The run's events in row order (faults first within a row), ending with the run's end."""
    out = _fault_events(rec) + _vent_events(rec) + _tip_events(rec) + _overrun_events(rec)
    if len(rec):
        runner = str(rec.settings.get("runner", ""))
        end = "run ends" + ("; softgrip-rig vents every chamber on every exit" if runner.startswith("softgrip-rig")
                            else "")
        out.append(Event(len(rec) - 1, float(rec.t[-1]), INFO, "end", end))
    order = {"fault": 0, "vent": 1, "camera": 2, "overrun": 3, "end": 4}
    return sorted(out, key=lambda e: (e.row, order[e.name]))
