"""Running a study on Dask distributed: a ``LocalCluster`` on this machine's cores by default,
or any existing cluster through its ``Client`` (``--scheduler tcp://HOST:PORT``).

Runs are grouped in batches (one Dask task each, to keep the scheduler's per-task overhead,
~1 ms, small next to the ~20 ms runs); each finished batch is written at once. A worker
that dies mid-task loses nothing: the scheduler reschedules its unfinished tasks on other
workers, and the client keeps exactly one result per task (its future's).
"""

from __future__ import annotations

import logging
import os
import signal
import threading
import time
import uuid
from pathlib import Path
from typing import Callable, Optional, Union

import pyarrow as pa

from .interrupt import deferred_interrupt
from .results import ResultStore, rows_to_table
from .run import run_index
from .spec import Study, load_spec

__all__ = ["sweep", "run_batch", "local_client", "close_local_client", "batches", "each_completed", "scatter_study"]


def run_batch(study: Study, indices: list[int], override: Optional[dict] = None) -> list[dict]:
    """The rows of the runs ``indices`` (a Dask task)."""
    return [row for i in indices for row in run_index(study, i, override)]


def batches(indices: list[int], size: int) -> list[list[int]]:
    return [indices[k:k + size] for k in range(0, len(indices), size)]


def _batch_size(study: Study, todo: int, workers: int) -> int:
    if study.batch:
        return study.batch
    # >= 8 tasks per worker (balance, and little lost when a worker dies), <= 25 runs (~0.5 s)
    return max(1, min(25, todo // (8 * max(workers, 1))))


def local_client(workers: Optional[int] = None, threads: bool = False):
    """A Client on a new LocalCluster: ``workers`` processes (default: the cores) with one
    thread each, or one process with ``workers`` threads (the C++ runs release the GIL)."""
    from dask.distributed import Client, LocalCluster

    n = workers or os.cpu_count() or 1
    # A terminal's Ctrl-C goes to the whole process group: the worker processes start with
    # SIGINT ignored (inherited), so that only this process stops, cancels and keeps results.
    main = threading.current_thread() is threading.main_thread()
    old = signal.signal(signal.SIGINT, signal.SIG_IGN) if main and not threads else None
    try:
        if threads:
            cluster = LocalCluster(n_workers=1, threads_per_worker=n, processes=False, dashboard_address=":0")
        else:
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0")
    finally:
        if old is not None:
            signal.signal(signal.SIGINT, old)
    return Client(cluster)


def _quiet_distributed_logs() -> None:
    logging.getLogger("distributed").setLevel(logging.CRITICAL)


def close_local_client(client) -> None:
    """Close a client of ``local_client`` and its cluster. Every process is told to log
    nothing of Dask's first: a worker whose heartbeat finds the scheduler already closing logs
    an ERROR with a traceback (seen after a Ctrl-C on a loaded machine), which is not news."""
    try:
        client.run(_quiet_distributed_logs)
    except Exception:  # (a worker already gone: closing is all that is left to do)
        pass
    logger = logging.getLogger("distributed")
    level = logger.level
    logger.setLevel(logging.CRITICAL)  # this process's scheduler and nannies
    try:
        client.close()
        client.cluster.close()
    finally:
        logger.setLevel(level)


def _workers(client) -> int:
    return max(1, sum(client.nthreads().values()))


def sweep(spec: Union[Study, str, Path], client=None, *, out=None, resume: bool = False,
          workers: Optional[int] = None, progress: bool = False,
          on_batch: Optional[Callable[[list[dict]], None]] = None) -> pa.Table:
    """Run every run of ``spec`` and return the table (one row per run and controller).

    Parameters
    ----------
    spec : Study or path of a spec TOML
    client : dask.distributed.Client, optional
        Where to run; default: a LocalCluster of ``workers`` processes (default: the cores),
        closed afterwards.
    out : path, optional
        Folder for the results (parts as they arrive, then results.parquet / results.csv);
        default: kept in memory only.
    resume : bool
        Skip the runs ``out`` holds already (the spec must be the same).
    on_batch : callable, optional
        Called with the rows of each finished batch (after they are written).

    On Ctrl-C (SIGINT, taken between batches: see ``interrupt.py``) the pending tasks are
    cancelled, the results so far are merged into ``out``, and KeyboardInterrupt propagates.
    """
    study = spec if isinstance(spec, Study) else load_spec(spec)
    store = ResultStore(out, study.text, resume) if out is not None else None
    done = store.done_runs() if store is not None and resume else set()
    todo = [i for i in range(study.total_runs) if i not in done]
    memory: list[dict] = []
    own = client is None
    if own:
        client = local_client(workers)
    bar = _progress(progress, study.total_runs, len(done))
    with deferred_interrupt():  # a Ctrl-C during the clean-up waits for it, too
        try:
            if todo:
                _run(client, study, todo, store, memory, bar, on_batch)
        finally:
            if bar is not None:
                bar.close()
            if own:
                close_local_client(client)
            if store is not None:
                table = store.finalize(study.controllers)
    if store is not None:
        return table
    return _memory_table(memory, study.controllers)


def _run(client, study, todo, store, memory, bar, on_batch) -> None:
    token = uuid.uuid4().hex[:8]
    chunks = batches(todo, _batch_size(study, len(todo), _workers(client)))
    [shared] = scatter_study(client, study)
    futures = client.map(run_batch, [shared] * len(chunks), chunks,
                         key=[f"sweep-{token}-{c[0]}" for c in chunks])
    each_completed(client, futures, lambda rows: _collect(rows, store, memory, bar, on_batch))


def scatter_study(client, study: Study):
    """``study`` on every worker, under a key of its own.

    Not the default content-hash key: the same study sent again right after its previous
    copy was released (a resumed sweep, or another study or tuning on the same client) would
    share that key, and the scheduler can take the late release for the new copy, cancelling
    every task that needs it ("lost dependencies"; seen when tuning re-sent its study for each
    trial)."""
    return client.scatter([study], broadcast=True, hash=False)


def each_completed(client, futures, handle: Callable) -> None:
    """``handle(result)`` for each of ``futures`` as it finishes (then released).

    A Ctrl-C is raised here, between two results, never inside a Dask call (see
    ``interrupt.py``); on it, or on any error (``handle``'s too), the futures not yet read
    are cancelled."""
    from dask.distributed import as_completed

    with deferred_interrupt() as interrupt:
        pending = as_completed(futures)
        try:
            while not pending.is_empty():
                ready = pending.next_batch(block=False)
                if not ready:
                    interrupt.check()
                    time.sleep(_POLL_S)  # as_completed's own wait would not wake on a signal
                for fut in ready:
                    interrupt.check()
                    handle(fut.result())
                    fut.release()
        except BaseException:
            client.cancel(futures)
            raise


_POLL_S = 0.02  # a Ctrl-C is honoured within this; a batch takes ~0.5 s


def _collect(rows, store, memory, bar, on_batch) -> None:
    if store is not None:
        store.write_part(rows, f"runs-{rows[0]['run']:09d}")
    else:
        memory.extend(rows)
    if bar is not None:
        bar.update(len({r["run"] for r in rows}))
    if on_batch is not None:
        on_batch(rows)


def _memory_table(rows: list[dict], controllers: list[str]) -> pa.Table:
    order = {c: i for i, c in enumerate(controllers)}
    rows = sorted(rows, key=lambda r: (r["run"], order[r["controller"]]))
    return rows_to_table(rows)


def _progress(enabled: bool, total: int, initial: int):
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, unit="run", smoothing=0.1,
                bar_format="{l_bar}{bar}| {n_fmt}/{total_fmt} runs [{elapsed}<{remaining}, {rate_fmt}]")
