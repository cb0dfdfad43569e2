"""``softgrip view``: a run's record drawn by softgrip.rig.live_view (docs/views.md).

- ``softgrip view --listen 127.0.0.1:47300``: live, the rows ``softgrip-rig --publish
  127.0.0.1:47300`` sends while it runs (in a window; with ``--png`` the last frame is saved);
- ``softgrip view LOG`` (``.csv`` or ``.mcap``): a finished run, the same panels.
"""

from __future__ import annotations

import time


def _live(args) -> int:
    from ..rig.live_feed import FeedReceiver
    from ..rig.live_view import RunView

    interactive, plt = _pyplot()
    fig = plt.figure(figsize=(11.0, 7.5)) if interactive else None
    view = RunView(fig)
    window = args.window or 10.0
    with FeedReceiver(args.listen) as rx:
        host = args.listen.rpartition(":")[0]
        print(f"softgrip view: listening on udp {host}:{rx.port}", flush=True)
        if interactive:
            rx.start()  # receiving in its own thread: a slow frame never overflows the socket
        drawn = -1
        try:
            while True:
                if interactive:
                    time.sleep(1.0 / args.fps)
                else:  # headless: nothing is drawn until the end, this thread receives
                    rx.poll(1.0 / args.fps)
                if interactive and rx.datagrams != drawn:  # (headless: only the last frame, below)
                    drawn = rx.datagrams
                    rec = rx.to_record(last_seconds=window)
                    if rec is not None and len(rec):
                        view.show(rec, window=window)
                        fig.canvas.draw_idle()
                if interactive:
                    plt.pause(0.001)
                    if not plt.fignum_exists(fig.number):
                        break
                if args.idle_exit and rx.last_datagram is not None and \
                        time.monotonic() - rx.last_datagram > args.idle_exit:
                    break
        except KeyboardInterrupt:
            pass
        _finish(args, view, rx, window)
    return 0


def _finish(args, view, rx, window) -> None:
    from ..plot.figure import save_figure

    rx.stop()
    rx.poll(0.0)
    rec = rx.to_record()
    n = 0 if rec is None else len(rec)
    gaps = 0 if n == 0 else int(rx.indices()[-1] - rx.indices()[0] + 1 - n)
    print(f"softgrip view: {n} rows received in {rx.datagrams} datagrams ({gaps} missing in between, "
          f"{rx.malformed} datagrams not the feed's)")
    if args.png and rec is not None and n:
        view.show(rec, window=window)  # every row received, the last window of them
        print(f"figure: {save_figure(view.figure, args.png)}")
    if args.save and rec is not None:
        print(f"received rows: {rec.write(args.save)}")


#: matplotlib backends that draw to files only: softgrip view then saves a PNG, opens no window.
FILE_BACKENDS = ("agg", "pdf", "svg", "ps", "pgf", "cairo", "template")


def interactive_backend(name: str) -> bool:
    """Whether matplotlib backend ``name`` draws in a window (anything but the file backends)."""
    return name.lower() not in FILE_BACKENDS


def _pyplot():
    import matplotlib

    interactive = interactive_backend(matplotlib.get_backend())
    import matplotlib.pyplot as plt

    return interactive, plt


def _static(args) -> int:
    from ..rig.dataframe import read_record
    from ..rig.live_view import RunView
    from ..plot.figure import save_figure

    rec = read_record(args.log)
    interactive, plt = _pyplot()
    if args.png or not interactive:
        view = RunView()
        view.show(rec, window=args.window)
        path = save_figure(view.figure, args.png or str(args.log) + ".png")
        print(f"figure: {path}")
        return 0
    fig = plt.figure(figsize=(11.0, 7.5))
    RunView(fig).show(rec, window=args.window)
    plt.show()
    return 0


def _view(args) -> int:
    from . import UserError

    if (args.log is None) == (args.listen is None):
        raise UserError("give a LOG to draw, or --listen HOST:PORT for a running softgrip-rig --publish")
    return _static(args) if args.log is not None else _live(args)


def register(sub) -> None:
    from . import positive

    p = sub.add_parser("view", help="draw a run live (softgrip-rig --publish) or from its log",
                       description="Angles against references, pressures and commands, the fingertip path and "
                                   "the loop's timing, with fault and vent markers (docs/views.md).")
    p.add_argument("log", nargs="?", metavar="LOG", help="a finished run's record (.csv or .mcap)")
    p.add_argument("--listen", metavar="HOST:PORT", help="receive softgrip-rig --publish HOST:PORT live")
    p.add_argument("--window", type=positive("--window"), default=None, metavar="S",
                   help="show the last S seconds (live default 10)")
    p.add_argument("--fps", type=positive("--fps"), default=10.0, help="live redraws per second (default 10)")
    p.add_argument("--png", metavar="OUT.png", help="save the (last) frame as a PNG")
    p.add_argument("--save", metavar="OUT.csv", help="live: write the rows received as a record")
    p.add_argument("--idle-exit", type=positive("--idle-exit"), default=None, metavar="S",
                   help="live: stop S seconds after the last datagram (headless use)")
    p.set_defaults(func=_view)
