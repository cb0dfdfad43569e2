"""The figure of ``softgrip view`` (docs/views.md): a run's record drawn as four panels - the
bending angles against their references, the chamber pressures against their commands, the
fingertip path, and the loop's timing - with the run's events (:mod:`softgrip.record_events`:
faults, vents, camera dropouts, overruns) as vertical markers on the time axes.

:class:`RunView` draws any :class:`softgrip.record.Record` - the rows a
:class:`softgrip.live_feed.FeedReceiver` has so far, or a log read from disk - with
matplotlib's object API (no pyplot state), so it works headless (Agg) and in a window.
The fingertip path is, in this order of preference: the simulator's true tip (``x_tip``,
``y_tip``), the camera tip the controller saw (valid samples), or the tip of the thesis
finger's kinematics at the measured angles (labelled so: the rig's own lengths may differ).
"""

from __future__ import annotations

from typing import Optional

import numpy as np
from matplotlib.figure import Figure

from .record import Record
from .record_events import ERROR, WARNING, events

__all__ = ["RunView"]

_LEVEL_COLOUR = {ERROR: "tab:red", WARNING: "tab:orange"}


def _window(rec: Record, seconds: Optional[float]) -> slice:
    if seconds is None or len(rec) == 0:
        return slice(None)
    return slice(int(np.searchsorted(rec.t, rec.t[-1] - seconds)), None)


class RunView:
    """Four panels of a record; :meth:`show` redraws them. ``lines`` holds the drawn lines by
    record column (``q_1``, ``qd_1``, ``p_1``, ``p_cmd_1``, ``tip_f1`` for finger 1's path ...),
    ``markers`` the events drawn, so what is on screen can be checked against the record."""

    def __init__(self, figure: Optional[Figure] = None):
        self.figure = figure if figure is not None else Figure(figsize=(11.0, 7.5), layout="constrained")
        grid = self.figure.subplots(2, 2)
        self.ax_q, self.ax_p, self.ax_tip, self.ax_timing = grid[0, 0], grid[0, 1], grid[1, 0], grid[1, 1]
        self.lines: dict = {}
        self.markers: list = []

    def show(self, rec: Record, window: Optional[float] = None, title: Optional[str] = None) -> None:
        """Draw ``rec`` (its last ``window`` seconds when given)."""
        for ax in (self.ax_q, self.ax_p, self.ax_tip, self.ax_timing):
            ax.clear()
        self.lines, self.markers = {}, []
        w = _window(rec, window)
        t = rec.t[w]
        self._angles(rec, w, t)
        self._pressures(rec, w, t)
        self._tip_path(rec, w)
        self._timing(rec, w, t)
        self._events(rec, t)
        ctrl = rec.settings.get("controller", "")
        self.figure.suptitle(title or f"{ctrl or 'run'}: {rec.fingers} x {rec.segments} {rec.space}, "
                                      f"{len(rec)} periods, t = {rec.t[-1] if len(rec) else 0:.2f} s")

    def _segments(self, rec: Record):
        for k in range(1, rec.fingers + 1):
            for i in range(1, rec.segments + 1):
                yield k, i, (f"{i}" if rec.fingers == 1 else f"f{k} s{i}")

    def _angles(self, rec: Record, w: slice, t: np.ndarray) -> None:
        ax = self.ax_q
        for n, (k, i, label) in enumerate(self._segments(rec)):
            colour = f"C{n % 10}"
            q = rec.segment_column("q", k, i)
            self.lines[q] = ax.plot(t, rec.columns[q][w], color=colour, lw=1.2, label=f"q {label}")[0]
            qd = rec.segment_column("qd", k, i)
            if qd in rec.columns:
                self.lines[qd] = ax.plot(t, rec.columns[qd][w], color=colour, lw=1.0, ls="--",
                                         label=f"q_d {label}")[0]
        ax.set_ylabel("bending angle [rad]")
        ax.set_title("angles (solid) and references (dashed)", fontsize=9)
        ax.legend(fontsize=7, ncol=2, loc="upper right")

    def _pressures(self, rec: Record, w: slice, t: np.ndarray) -> None:
        ax = self.ax_p
        for n, (k, i, label) in enumerate(self._segments(rec)):
            colour = f"C{n % 10}"
            p, pc = rec.segment_column("p", k, i), rec.segment_column("p_cmd", k, i)
            self.lines[p] = ax.plot(t, rec.columns[p][w], color=colour, lw=1.2, label=f"p {label}")[0]
            self.lines[pc] = ax.plot(t, rec.columns[pc][w], color=colour, lw=1.0, ls=":",
                                     label=f"p_cmd {label}")[0]
        ax.set_ylabel("pressure [bar]")
        ax.set_title("chamber pressures (solid) and commands (dotted)", fontsize=9)
        ax.legend(fontsize=7, ncol=2, loc="upper right")

    def _tip_xy(self, rec: Record, k: int, w: slice):
        c = rec.columns
        x, y = rec.finger_column("x_tip", k), rec.finger_column("y_tip", k)
        if x in c:
            return c[x][w], c[y][w], "true tip"
        tx, ty, tv = (rec.finger_column(b, k) for b in ("tip_x", "tip_y", "tip_valid"))
        if tx in c:
            ok = c[tv][w] != 0
            return c[tx][w][ok], c[ty][w][ok], "camera tip"
        from .finger import Finger

        finger = Finger.thesis()
        if finger.n != rec.segments:
            return np.empty(0), np.empty(0), "no tip"
        q = rec.per_segment("q")[w, k - 1, :]
        tips = np.array([finger.tip(qi) for qi in q]).reshape(-1, 2)
        return tips[:, 0], tips[:, 1], "tip at q (thesis lengths)"

    def _tip_path(self, rec: Record, w: slice) -> None:
        ax = self.ax_tip
        for k in range(1, rec.fingers + 1):
            x, y, what = self._tip_xy(rec, k, w)
            self.lines[f"tip_f{k}"] = ax.plot(x, y, color=f"C{k - 1}", lw=1.2,
                                              label=f"finger {k}: {what}" if rec.fingers > 1 else what)[0]
            if x.size:
                ax.plot(x[-1:], y[-1:], "o", color=f"C{k - 1}")
        if "xd_x" in rec.columns:
            self.lines["xd"] = ax.plot(rec.columns["xd_x"][w], rec.columns["xd_y"][w], "k--", lw=1.0,
                                       label="reference")[0]
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m] (down)")
        ax.invert_yaxis()  # the fingers hang down: y is down in the base frame
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title("fingertip path (finger base frame)", fontsize=9)
        ax.legend(fontsize=7, loc="upper right")

    def _timing(self, rec: Record, w: slice, t: np.ndarray) -> None:
        ax = self.ax_timing
        if "latency_us" in rec.columns:
            self.lines["latency_us"] = ax.plot(t, rec.columns["latency_us"][w], lw=0.8, label="wake-up latency")[0]
            self.lines["exec_us"] = ax.plot(t, rec.columns["exec_us"][w], lw=0.8, label="wake-up to command")[0]
            ax.set_ylabel("[us]")
            ax.set_title("loop timing", fontsize=9)
            ax.legend(fontsize=7, loc="upper right")
        else:
            self.lines["fault"] = ax.step(t, rec.columns["fault"][w], where="post", label="fault code")[0]
            ax.set_ylabel("controller fault")
            ax.set_title("faults (no rig timing in this record)", fontsize=9)
        ax.set_xlabel("t [s]")

    def _events(self, rec: Record, t: np.ndarray) -> None:
        """Faults, vents and camera dropouts on every time axis (named on the angles'); the
        loop's overruns, which a loaded host makes many of, only on the timing panel."""
        if t.size == 0:
            return
        overruns = 0
        for e in events(rec):
            if e.name == "end" or e.t < t[0]:
                continue
            colour = _LEVEL_COLOUR.get(e.level, "tab:green")
            self.markers.append(e)
            if e.name == "overrun":
                self.ax_timing.axvline(e.t, color=colour, lw=0.5, alpha=0.4)
                overruns += 1
                continue
            for ax in (self.ax_q, self.ax_p, self.ax_timing):
                ax.axvline(e.t, color=colour, lw=0.8, alpha=0.7)
            self.ax_q.annotate(e.name, (e.t, 1.0), xycoords=("data", "axes fraction"), fontsize=7,
                               color=colour, rotation=90, va="top", ha="right")
        if overruns:
            self.ax_timing.set_title(f"loop timing ({overruns} overruns marked)", fontsize=9)
        self.ax_q.set_xlabel("t [s]")
        self.ax_p.set_xlabel("t [s]")
