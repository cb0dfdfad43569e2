"""Slip of a held object, judged by the plant's truth, against what the controller's slip
detector did (docs/control.md, "Slip").

The truth is the plant's contact state: each pad's accumulated slide of its friction anchor on
the object (the record's ``slip_c1``, ``slip_c2``; GraspedObject's elasto-plastic pad law), whose
rate is how fast a pad slides. The controller never reads it; it logs its own view,
``ctrl_slip_tripped`` (its felt friction use at or above the trip share, held for the dwell) and
``ctrl_grip_force`` (the squeeze per pad it commands: the law's target or the detector's raised
one, whichever is higher). Here the two are set side by side:

- a **slip event** is a stretch of periods in which some pad slides faster than ``speed``
  (1 mm/s by default), gaps shorter than ``quiet`` merged, in which a pad slid at least
  ``min_slide`` (0.2 mm: the pad's own stick stretch); its onset is its first period, its stop the first period after which
  both pads stay below ``speed`` for ``quiet``;
- a **trigger** is a rising edge of ``slip_tripped``;
- an event is **detected** when a trigger comes in [onset - ``lead``, onset + ``window``]; it
  is also said whether the commanded squeeze rose between the period before the trigger and
  onset + ``window``; its latency is the trigger's time after the onset (0 when it
  tripped before the pad slid: the squeeze was already rising);
- a **false trigger** is one with no slip event in [trigger - ``window``, trigger + ``lead``].
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["SLIP_SPEED", "slip_speed", "slip_events", "triggers", "SlipReport", "judge"]

#: [m/s] a pad slides when its anchor moves faster than this on the object.
SLIP_SPEED = 1e-3
#: [m] the least slide of an event: the pad's own stick stretch mu N / k_t (0.5 x 0.5 N /
#: 1333 N/m = 0.19 mm) is as far as an elastic pad gives before it slides, so a slide shorter
#: than that is the chatter of the pad force, not an object leaving the grip.
MIN_SLIDE = 2e-4


def slip_speed(result) -> np.ndarray:
    """(T,) the faster pad's slide rate over each period [m/s] (the plant's truth); 0 at t_0."""
    s = np.asarray(result.slip, dtype=float)
    t = np.asarray(result.t, dtype=float)
    v = np.zeros(len(t))
    if len(t) > 1:
        v[1:] = np.max(np.diff(s, axis=0), axis=1) / np.diff(t)
    return v


def slip_events(result, speed: float = SLIP_SPEED, quiet: float = 0.02,
                min_slide: float = MIN_SLIDE) -> list[tuple[float, float]]:
    """(onset, stop) [s] of each slip event that slid at least ``min_slide`` [m]; stop is inf
    for a slip that never stopped."""
    t = np.asarray(result.t, dtype=float)
    slide = np.max(np.asarray(result.slip, dtype=float), axis=1)
    sliding = slip_speed(result) > speed
    events: list[tuple[float, float]] = []
    k = 0
    n = len(t)
    while k < n:
        if not sliding[k]:
            k += 1
            continue
        onset, last = k, k
        j = k + 1
        while j < n and t[j] - t[last] <= quiet:
            if sliding[j]:
                last = j
            j += 1
        stopped = j < n or t[-1] - t[last] > quiet
        if slide[min(last + 1, n - 1)] - slide[max(onset - 1, 0)] >= min_slide:
            events.append((float(t[onset]), float(t[last + 1]) if stopped and last + 1 < n else float("inf")))
        k = j
    return events


def triggers(result) -> np.ndarray:
    """Times [s] at which the controller's slip detector tripped (rising edges)."""
    tripped = np.asarray(result.signals["slip_tripped"]) > 0.5
    t = np.asarray(result.t, dtype=float)
    edges = np.flatnonzero(tripped[1:] & ~tripped[:-1]) + 1
    if len(tripped) and tripped[0]:
        edges = np.concatenate([[0], edges])
    return t[edges]


@dataclass
class SlipReport:
    """One run's slip events judged against the detector (times in s)."""
    onsets: list = field(default_factory=list)
    stops: list = field(default_factory=list)        #: stop - onset per event (inf: never stopped)
    latencies: list = field(default_factory=list)    #: per event: trigger - onset (>= 0), nan if missed
    rose: list = field(default_factory=list)         #: per event: the commanded squeeze rose within the window
    false_triggers: int = 0
    trigger_count: int = 0
    duration: float = 0.0

    @property
    def misses(self) -> int:
        return int(sum(np.isnan(self.latencies)))


def judge(result, window: float = 0.05, lead: float = 0.1, speed: float = SLIP_SPEED,
          quiet: float = 0.02, after: float = 0.0, min_slide: float = MIN_SLIDE) -> SlipReport:
    """The run's slip events (from ``after`` [s] on) against the detector's triggers."""
    t = np.asarray(result.t, dtype=float)
    target = np.asarray(result.signals["grip_force"], dtype=float)  # the commanded squeeze
    trig = triggers(result)
    rep = SlipReport(duration=float(t[-1] - t[0]) if len(t) else 0.0, trigger_count=int(np.sum(trig >= after)))
    events = [e for e in slip_events(result, speed, quiet, min_slide) if e[0] >= after]
    for onset, stop in events:
        rep.onsets.append(onset)
        rep.stops.append(stop - onset)
        near = trig[(trig >= onset - lead) & (trig <= onset + window + 1e-9)]
        if len(near) == 0:
            rep.latencies.append(float("nan"))
            rep.rose.append(False)
            continue
        k0 = int(np.searchsorted(t, near[0])) - 1
        k1 = int(np.searchsorted(t, onset + window + 1e-9))
        rep.latencies.append(max(0.0, float(near[0] - onset)))
        rep.rose.append(bool(k0 >= 0 and np.max(target[k0:k1]) > target[k0]))
    for tr in trig[trig >= after]:
        if not any(onset - lead <= tr <= onset + window + 1e-9 or (onset <= tr <= stop)
                   for onset, stop in events):
            rep.false_triggers += 1
    return rep
