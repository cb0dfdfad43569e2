"""``softgrip sweep``: a robustness study on Dask (docs/sweep.md); ``softgrip sweep --replay
DIR ROW``: one of its runs again, with its rig log and plots; ``softgrip tune``: gains that
minimise a quantile of the RMSE over the study's uncertainty."""
from __future__ import annotations

import sys
import time


def _user_error(msg: str) -> ValueError:
    # cli.main prints a ValueError as one line, as it does a commands.UserError
    return ValueError(msg)


def _client(args):
    """The Client of --scheduler, a LocalCluster of --workers processes, or None (default)."""
    if args.scheduler:
        from dask.distributed import Client

        try:
            return Client(args.scheduler, timeout="10s")
        except OSError as exc:
            raise _user_error(f"--scheduler {args.scheduler}: {exc}") from None
    from ..study import local_client

    return local_client(args.workers)


def _close(client, args) -> None:
    """Close the client, and the LocalCluster it started (never an existing scheduler)."""
    if client.cluster is not None and not args.scheduler:
        from ..study.runner import close_local_client

        close_local_client(client)
    else:
        client.close()


def _grasp_replayed(folder, row: dict, scores: dict) -> int:
    import math

    def same(a, b):
        return a == b or (isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b))

    differ = [k for k, v in scores.items() if not same(v, row.get(k))]
    what = f"dropped at {scores['drop_time']:.3f} s" if scores["dropped"] else "held"
    print(f"{folder}: log.csv, run.png; run {row['run']} {row['controller']}: {what}, locked RMSE x/y "
          f"{1e3 * scores['rmse_locked_x']:.4f}/{1e3 * scores['rmse_locked_y']:.4f} mm; "
          + (f"differs from the table in {differ}" if differ else "every score as in the table"))
    return 1 if differ else 0


def _sweep(args) -> int:
    from ..study import load_spec, sweep
    from ..study.interrupt import deferred_interrupt
    from ..study.report import replay, write_report

    if args.replay:
        if not args.replay[1].isdigit():
            raise _user_error(f"--replay: ROW must be a row number, not {args.replay[1]!r}")
        folder, row, rmse = replay(args.replay[0], int(args.replay[1]), mcap=args.mcap)
        if isinstance(rmse, dict):  # a grasp study's row: every score replayed
            return _grasp_replayed(folder, row, rmse)
        print(f"{folder}: log.csv{', log.mcap' if args.mcap else ''}, run.png; run {row['run']} {row['controller']}: RMSE {rmse:.6f} rad "
              f"(table: {row['rmse']:.6f})")
        return 0 if rmse == row["rmse"] else 1
    if not args.spec:
        raise _user_error("give SPEC.toml (or --replay DIR ROW)")
    if args.mcap:
        raise _user_error("--mcap is for --replay DIR ROW; a sweep writes its worst runs' MCAP logs with "
                          "--worst-logs N (or [study] worst_logs)")
    study = load_spec(args.spec)
    worst = study.worst_logs if args.worst_logs is None else args.worst_logs
    out = args.out or "sweep-out"
    client = _client(args)
    t0 = time.perf_counter()
    interrupted = False
    with deferred_interrupt():  # the sweep raises Ctrl-C between batches; closing waits for it
        try:
            table = sweep(study, client, out=out, resume=args.resume, progress=not args.no_progress)
        except KeyboardInterrupt:
            interrupted = True
            from ..study.results import ResultStore

            table = ResultStore.read(out)
        finally:
            _close(client, args)
    report = write_report(out, study, table)
    runs = len(set(table.column("run").to_pylist())) if table.num_rows else 0
    print(f"{out}: {runs} of {study.total_runs} runs ({table.num_rows} rows) in "
          f"{time.perf_counter() - t0:.1f} s; results.parquet, results.csv, {report.name}")
    if interrupted:
        print("interrupted: the results so far are kept; --resume runs the rest", file=sys.stderr)
        return 130
    return _worst_logs(out, study, table, worst)


def _worst_logs(out, study, table, n: int) -> int:
    """The n worst runs per controller replayed with their logs (log.csv, log.mcap); exit 1 when
    a replay does not give its row's score."""
    if n == 0 or table.num_rows == 0:
        return 0
    from ..study.worst_logs import write_worst_logs

    try:
        logs = write_worst_logs(out, study, table, n)
    except RuntimeError as exc:  # the mcap package missing
        raise _user_error(f"--worst-logs: {exc}") from None
    differ = [w.row for w in logs if not w.reproduced]
    print(f"worst runs ({n} per controller): " + ", ".join(f"{w.folder}/log.mcap" for w in logs))
    if differ:
        print(f"replayed rows {differ} differ from the table", file=sys.stderr)
    return 1 if differ else 0


def _tune(args) -> int:
    from ..study import load_spec
    from ..study.interrupt import deferred_interrupt
    from ..study.tune import tune

    study = load_spec(args.spec)
    client = _client(args)
    with deferred_interrupt():  # tune raises Ctrl-C between trials; closing the client waits for it
        try:
            res = tune(study, client, out=args.out, progress=not args.no_progress)
        finally:
            _close(client, args)
    q = f"p{100 * res.quantile:g}"
    print(f"best {res.controller} gains {res.gains}: {q} RMSE {res.objective:.5f} rad (tuning runs), "
          f"{res.holdout:.5f} rad held out (the spec's gains: {res.baseline_holdout:.5f}); held-out runs "
          f"above fail_rmse: {res.failed} (the spec's gains: {res.baseline_failed})")
    print(f"gains: {res.path}")
    return 0


def _count(text: str) -> int:
    import argparse

    if not text.isdigit():
        raise argparse.ArgumentTypeError(f"expected a number of runs >= 0, not {text!r}")
    return int(text)


def _cluster_options(p) -> None:
    g = p.add_mutually_exclusive_group()
    g.add_argument("--workers", type=int, metavar="N",
                   help="LocalCluster of N worker processes (default: this machine's cores)")
    g.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="run on this existing Dask scheduler")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def register(sub) -> None:
    p = sub.add_parser("sweep", help="robustness study: many closed-loop runs on Dask (docs/sweep.md)",
                       description="Runs every run of a study spec (local cores or a Dask cluster), "
                                   "writes results.parquet, results.csv and summary.md to --out.")
    p.add_argument("spec", nargs="?", metavar="SPEC.toml")
    p.add_argument("--out", help="results folder (default sweep-out)")
    p.add_argument("--resume", action="store_true", help="skip the runs --out holds already")
    p.add_argument("--replay", nargs=2, metavar=("DIR", "ROW"),
                   help="re-run row ROW of a study's table: DIR/replay-ROW/log.csv and run.png")
    p.add_argument("--mcap", action="store_true",
                   help="with --replay: also DIR/replay-ROW/log.mcap, the record for Foxglove (docs/views.md)")
    p.add_argument("--worst-logs", type=_count, metavar="N",
                   help="after the sweep, replay the N worst runs per controller into DIR/replay-ROW/ with "
                        "log.csv and log.mcap (default: the spec's [study] worst_logs, else 0)")
    _cluster_options(p)
    p.set_defaults(func=_sweep)

    p = sub.add_parser("tune", help="tune controller gains for a robust RMSE quantile (optuna on Dask)",
                       description="Searches the [tune] gains of a study spec; writes gains.toml "
                                   "(softgrip-rig's [controller] tables) and trials.csv to --out.")
    p.add_argument("spec", metavar="SPEC.toml")
    p.add_argument("--out", default="tune-out", help="output folder (default tune-out)")
    _cluster_options(p)
    p.set_defaults(func=_tune)
