"""The figure of ``softgrip view`` (docs/views.md): a run's record drawn as four panels - the
bending angles against their references, the chamber pressures against their commands, the
fingertip path, and the loop's timing - with the run's events (:mod:`softgrip.rig.events`:
faults, vents, camera dropouts, overruns) as vertical markers on the time axes.

:class:`RunView` draws any :class:`softgrip.rig.record.Record` - the rows a
:class:`softgrip.rig.live_feed.FeedReceiver` has so far, or a log read from disk - with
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
from .events import ERROR, WARNING, events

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
        self.figure = figure if figure is not None else Figure(figsize=(11.0, 7.5))
        # a fixed layout: a layout engine would measure every tick label on every frame
        self.figure.subplots_adjust(left=0.07, right=0.985, bottom=0.07, top=0.91, hspace=0.32, wspace=0.2)
        grid = self.figure.subplots(2, 2)
        self.ax_q, self.ax_p, self.ax_tip, self.ax_timing = grid[0, 0], grid[0, 1], grid[1, 0], grid[1, 1]
        self.lines: dict = {}
        self.markers: list = []
        self._sources: dict = {}  # line name -> where its data comes from (for the next frame)
        self._layout = None
        self._marker_artists: list = []

    def show(self, rec: Record, window: Optional[float] = None, title: Optional[str] = None) -> None:
        """Draw ``rec`` (its last ``window`` seconds when given). The first record of a layout
        builds the panels; the next ones of the same layout only move the lines' data."""
        w = _window(rec, window)
        t = rec.t[w]
        layout = (tuple(rec.columns), rec.fingers, rec.segments)
        if layout != self._layout:
            self._build(rec, w, t)
            self._layout = layout
        else:
            self._update(rec, w, t)
        for artist in self._marker_artists:
            artist.remove()
        self._marker_artists, self.markers = [], []
        self._events(rec, t)
        ctrl = rec.settings.get("controller", "")
        self.figure.suptitle(title or f"{ctrl or 'run'}: {rec.fingers} x {rec.segments} {rec.space}, "
                                      f"{len(rec)} periods, t = {rec.t[-1] if len(rec) else 0:.2f} s")

    def _build(self, rec: Record, w: slice, t: np.ndarray) -> None:
        for ax in (self.ax_q, self.ax_p, self.ax_tip, self.ax_timing):
            ax.clear()
        self.lines, self._sources = {}, {}
        self._angles(rec, w, t)
        self._pressures(rec, w, t)
        self._tip_path(rec, w)
        self._timing(rec, w, t)

    def _update(self, rec: Record, w: slice, t: np.ndarray) -> None:
        for name, src in self._sources.items():
            line = self.lines[name]
            if src[0] == "column":
                line.set_data(t, rec.columns[src[1]][w])
            elif src[0] == "xy":
                line.set_data(rec.columns[src[1]][w], rec.columns[src[2]][w])
            elif src[0] == "tip":
                x, y, _ = self._tip_xy(rec, src[1], w)
                line.set_data(x, y)
                self.lines[f"tip_end_f{src[1]}"].set_data(x[-1:], y[-1:])
        for ax in (self.ax_q, self.ax_p, self.ax_tip, self.ax_timing):
            ax.relim()
            ax.autoscale_view()

    def _plot(self, ax, name: str, x, y, source: tuple, **style):
        self.lines[name] = ax.plot(x, y, **style)[0]
        if source:
            self._sources[name] = source
        return self.lines[name]

    def _segments(self, rec: Record):
        for k in range(1, rec.fingers + 1):
            for i in range(1, rec.segments + 1):
                yield k, i, (f"{i}" if rec.fingers == 1 else f"f{k} s{i}")

    def _angles(self, rec: Record, w: slice, t: np.ndarray) -> None:
        ax = self.ax_q
        for n, (k, i, label) in enumerate(self._segments(rec)):
            colour = f"C{n % 10}"
            q = rec.segment_column("q", k, i)
            self._plot(ax, q, t, rec.columns[q][w], ("column", q), color=colour, lw=1.2, label=f"q {label}")
            qd = rec.segment_column("qd", k, i)
            if qd in rec.columns:
                self._plot(ax, qd, t, rec.columns[qd][w], ("column", qd), color=colour, lw=1.0, ls="--",
                           label=f"q_d {label}")
        ax.set_ylabel("bending angle [rad]")
        ax.set_title("angles (solid) and references (dashed)", fontsize=9)
        ax.legend(fontsize=7, ncol=2, loc="upper right")

    def _pressures(self, rec: Record, w: slice, t: np.ndarray) -> None:
        ax = self.ax_p
        for n, (k, i, label) in enumerate(self._segments(rec)):
            colour = f"C{n % 10}"
            p, pc = rec.segment_column("p", k, i), rec.segment_column("p_cmd", k, i)
            self._plot(ax, p, t, rec.columns[p][w], ("column", p), color=colour, lw=1.2, label=f"p {label}")
            self._plot(ax, pc, t, rec.columns[pc][w], ("column", pc), color=colour, lw=1.0, ls=":",
                       label=f"p_cmd {label}")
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
        from ..finger.model import Finger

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
            self._plot(ax, f"tip_f{k}", x, y, ("tip", k), color=f"C{k - 1}", lw=1.2,
                       label=f"finger {k}: {what}" if rec.fingers > 1 else what)
            self._plot(ax, f"tip_end_f{k}", x[-1:], y[-1:], (), marker="o", ls="none", color=f"C{k - 1}")
        if "xd_x" in rec.columns:
            self._plot(ax, "xd", rec.columns["xd_x"][w], rec.columns["xd_y"][w], ("xy", "xd_x", "xd_y"), color="k",
                       ls="--", lw=1.0, label="reference")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m] (down)")
        ax.invert_yaxis()  # the fingers hang down: y is down in the base frame
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title("fingertip path (finger base frame)", fontsize=9)
        ax.legend(fontsize=7, loc="upper right")

    def _timing(self, rec: Record, w: slice, t: np.ndarray) -> None:
        ax = self.ax_timing
        if "latency_us" in rec.columns:
            for name, label in (("latency_us", "wake-up latency"), ("exec_us", "wake-up to command")):
                self._plot(ax, name, t, rec.columns[name][w], ("column", name), lw=0.8, label=label)
            ax.set_ylabel("[us]")
            ax.set_title("loop timing", fontsize=9)
            ax.legend(fontsize=7, loc="upper right")
        else:
            self._plot(ax, "fault", t, rec.columns["fault"][w], ("column", "fault"), drawstyle="steps-post",
                       label="fault code")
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
                self._marker_artists.append(self.ax_timing.axvline(e.t, color=colour, lw=0.5, alpha=0.4))
                overruns += 1
                continue
            for ax in (self.ax_q, self.ax_p, self.ax_timing):
                self._marker_artists.append(ax.axvline(e.t, color=colour, lw=0.8, alpha=0.7))
            self._marker_artists.append(self.ax_q.annotate(e.name, (e.t, 1.0), xycoords=("data", "axes fraction"),
                                                           fontsize=7, color=colour, rotation=90, va="top", ha="right"))
        if "latency_us" in rec.columns:
            self.ax_timing.set_title("loop timing" + (f" ({overruns} overruns marked)" if overruns else ""), fontsize=9)
        self.ax_q.set_xlabel("t [s]")
        self.ax_p.set_xlabel("t [s]")
