"""The sweep's promise, every run exactly once (docs/sweep.md "Fault tolerance"), over run
counts, batch sizes and worker counts: the batches cover the runs to do with no loss and no
duplicate, and end to end on real LocalClusters the table, the rows handed to ``on_batch`` and
the rows written to disk hold each (run, controller) once, also across interrupted and resumed
sweeps, and tuning's batches give one RMSE per run. The counts are checked against
``range(total_runs)`` and the runs done so far, never against what the batcher produced."""

from __future__ import annotations

import contextlib
import csv
import dataclasses
import math
import os
import signal
import tempfile
from collections import Counter
from pathlib import Path

import pyarrow.parquet as pq
import pytest
from hypothesis import HealthCheck, example, given, settings, strategies as st

from softgrip.study import parse_spec, sweep
from softgrip.study.run import draw_inputs, run_index
from softgrip.study.runner import _batch_size, batches, scatter_study
from softgrip.study.tune import _rmse

# Runs of 20 ms (20 control periods): the promise is about bookkeeping, not physics.
TINY = """
[study]
runs = {runs}
seed = 3
duration = 0.02
transient = 0.0
controllers = ["adaptive", "pid"]
batch = {batch}

[finger]
stiffness = {{ uniform = [0.04, 0.10] }}
"""
CONTROLLERS = ("adaptive", "pid")


def tiny(runs: int, batch: int = 0):
    return parse_spec(TINY.format(runs=runs, batch=batch), "tiny.toml")


# 0: automatic; 1; and explicit sizes that divide the count or not, up to beyond it
BATCH = st.one_of(st.just(0), st.just(1), st.integers(2, 250))


# ---- the batcher alone ---------------------------------------------------------------------

def _todo(data, n: int) -> list[int]:
    """The runs still to do out of ``n``: all of them, or what a resumed sweep has left."""
    if n == 0 or n > 1000 or not data.draw(st.booleans(), label="resumed"):
        return list(range(n))
    done = data.draw(st.sets(st.integers(0, n - 1)), label="done")
    return [i for i in range(n) if i not in done]


@settings(max_examples=400, deadline=None)
@given(n=st.integers(0, 200), batch=BATCH, workers=st.integers(1, 4), data=st.data())
@example(n=3, batch=2, workers=1, data=None)            # one full batch and a partial one
@example(n=201, batch=0, workers=1, data=None)          # automatic: 25 per batch, 1 left over
@example(n=10 ** 5 + 7, batch=0, workers=4, data=None)  # large: automatic size capped at 25
@example(n=10 ** 5 + 7, batch=13, workers=3, data=None)
@example(n=10 ** 6, batch=999_999, workers=2, data=None)
def test_batches_cover_every_run_to_do_exactly_once(n, batch, workers, data):
    todo = _todo(data, n) if data is not None else list(range(n))
    study = dataclasses.replace(tiny(1), batch=batch)
    size = _batch_size(study, len(todo), workers)
    assert size == batch if batch else 1 <= size <= 25
    chunks = batches(todo, size)
    assert Counter(i for c in chunks for i in c) == Counter(todo)  # no loss, no duplicate
    assert all(1 <= len(c) <= size for c in chunks)
    # the task keys and the part files are named by a batch's first run: they must differ
    assert len({c[0] for c in chunks}) == len(chunks)
    if not batch and len(todo) >= 8 * workers:  # the documented automatic rule
        assert len(chunks) >= 8 * workers
    assert len(chunks) == math.ceil(len(todo) / size)  # no batch beyond the runs to do


# ---- end to end, on real clusters ----------------------------------------------------------

@pytest.fixture(scope="module")
def cluster_client():
    """A Client of a LocalCluster of ``workers`` worker threads (in this process: the runs
    release the GIL, and starting one takes ~0.3 s), made once per worker count."""
    from dask.distributed import Client, LocalCluster

    made: dict[int, Client] = {}

    def get(workers: int) -> Client:
        if workers not in made:
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=False,
                                   dashboard_address=":0")
            made[workers] = Client(cluster)
        return made[workers]

    yield get
    for client in made.values():
        client.close()
        client.cluster.close()


def _pairs(rows) -> Counter:
    return Counter((r["run"], r["controller"]) for r in rows)


def _every_run_once(runs) -> Counter:
    return Counter((i, c) for i in runs for c in CONTROLLERS)


E2E = settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


@E2E
@given(runs=st.integers(1, 120), batch=BATCH, workers=st.integers(1, 4))
@example(runs=7, batch=3, workers=2)   # a trailing partial batch of one run
@example(runs=5, batch=50, workers=4)  # one batch, larger than the study
def test_the_table_has_every_run_exactly_once(cluster_client, runs, batch, workers):
    study = tiny(runs, batch)
    handed = []
    table = sweep(study, cluster_client(workers), on_batch=handed.extend).to_pylist()
    assert _pairs(table) == _every_run_once(range(runs))
    assert _pairs(handed) == _every_run_once(range(runs))
    for row in table[::max(1, len(table) // 5)]:  # a row is the run it names (its own draw)
        assert row["rig.seed"] == draw_inputs(study, row["run"])["rig.seed"]


def _stopping_after(k: int, handed: list, how: str):
    """An ``on_batch`` that stops the sweep after its k-th batch: by raising KeyboardInterrupt,
    or by a real SIGINT, which the sweep records and raises before the next batch."""
    def on_batch(rows):
        handed.append(rows)
        if len(handed) == k:
            if how == "raise":
                raise KeyboardInterrupt
            os.kill(os.getpid(), signal.SIGINT)
    return on_batch


@contextlib.contextmanager
def python_sigint_handler():
    """Python's default SIGINT handler for the block: a process started in the background by
    a non-interactive shell (a CI script's `cmd &`) inherits SIGINT ignored, and the sweep
    then rightly leaves it ignored (test_sweep.py)."""
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)


def _kept(out: Path) -> list[dict]:
    """The rows on disk, read twice: results.parquet (pyarrow) and results.csv (csv module)."""
    rows = pq.read_table(out / "results.parquet").to_pylist()
    with open(out / "results.csv", newline="") as f:
        from_csv = [{"run": int(r["run"]), "controller": r["controller"]} for r in csv.DictReader(f)]
    assert _pairs(from_csv) == _pairs(rows)
    return rows


@E2E
@given(runs=st.integers(1, 80), batch=BATCH, workers=st.integers(1, 4),
       stops=st.lists(st.integers(1, 6), min_size=1, max_size=2), how=st.sampled_from(["raise", "sigint"]))
@example(runs=7, batch=3, workers=1, stops=[1], how="raise")      # the partial batch left for the resume
@example(runs=30, batch=4, workers=3, stops=[2, 1], how="sigint")  # interrupted twice, by Ctrl-C
def test_interrupted_and_resumed_sweeps_run_every_run_exactly_once(cluster_client, runs, batch, workers, stops, how):
    """Each session is interrupted after its ``stop``-th batch (or finishes first); the last
    one resumes without interruption. A run is handed over in one session only, and what is
    on disk after each session is exactly the runs handed over so far."""
    study, client = tiny(runs, batch), cluster_client(workers)
    with tempfile.TemporaryDirectory() as tmp, python_sigint_handler():
        out = Path(tmp) / "out"
        sessions: list[list[dict]] = []
        for i, stop in enumerate([*stops, None]):
            handed: list = []
            on_batch = handed.append if stop is None else _stopping_after(stop, handed, how)
            interrupted = False
            try:
                sweep(study, client, out=out, resume=i > 0, on_batch=on_batch)
            except KeyboardInterrupt:
                interrupted = True
            if stop is not None:  # stopped right after batch `stop`: no batch handled after it
                assert len(handed) == stop if interrupted else len(handed) <= stop
            sessions.append([r for rows in handed for r in rows])
            so_far = sum((_pairs(s) for s in sessions), Counter())
            assert set(so_far.values()) <= {1}, f"session {i} ran a run again"
            assert _pairs(_kept(out)) == so_far
            if not interrupted:
                assert so_far == _every_run_once(range(runs))
        assert so_far == _every_run_once(range(runs))
        parts = [r for p in (out / "parts").glob("*.parquet") for r in pq.read_table(p).to_pylist()]
        assert _pairs(parts) == so_far  # no part overwritten by a later one, none left over


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(first=st.integers(0, 40), count=st.integers(1, 40), workers=st.integers(1, 4))
@example(first=0, count=7, workers=2)  # tuning's size: 7 // 4 = 1 per batch
@example(first=3, count=9, workers=1)  # 9 // 2 = 4: a trailing batch of one
def test_tuning_gets_one_rmse_per_run(cluster_client, first, count, workers):
    study = dataclasses.replace(tiny(first + count), controllers=["pid"])
    client = cluster_client(workers)
    [shared] = scatter_study(client, study)
    try:
        got = _rmse(client, shared, list(range(first, first + count)), {})
    finally:
        client.cancel([shared])
    serial = [run_index(study, i)[0]["rmse"] for i in range(first, first + count)]
    assert sorted(got.tolist()) == sorted(serial)  # the same runs, once each, in any order
