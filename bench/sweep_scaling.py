"""How softgrip sweep scales (docs/benchmarks.md, "Sweep scaling"): memory against the number
of runs, and an external Dask scheduler against a LocalCluster.

    python bench/sweep_scaling.py memory [--counts 1000,10000,100000] [--duration 0.2]
    python bench/sweep_scaling.py scheduler [--runs 400] [--repeats 3]

memory: examples/sweep_fidelity.toml (adaptive only) with each run shortened to ``--duration``
s, so that the per-run bookkeeping, not the physics, dominates; each count is a fresh process
(a study on 2 LocalCluster workers writing its results to a folder, as ``softgrip sweep --out``
does). Printed: wall time, the client's resident set above its post-import baseline while the
batches arrive (VmRSS at each) and its peak with the final table (VmHWM), the table's size, each
worker's peak RSS, and the results folder's size. Bounded means the peaks stay flat as the
count grows 100x; only the final table (one row per run) is O(runs).

scheduler: the same study of ``--runs`` twenty-second runs on a LocalCluster of 2 worker
processes and on an external ``dask scheduler`` with two ``dask worker`` processes (one
thread each) started here, ``--repeats`` times each, which goes first alternating; runs/s of each and the ratio of
the medians.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from sweep_throughput import study_text  # (this folder is on sys.path when run as a script)


def status_kb(key: str = "VmHWM") -> int:
    """A field of /proc/self/status [kB]: VmHWM the peak resident set, VmRSS the current one."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith(key + ":"):
            return int(line.split()[1])
    raise RuntimeError(f"no {key} in /proc/self/status")


def peak_rss_kb() -> int:
    return status_kb("VmHWM")


def warm() -> None:
    """Import softgrip on a worker before the clock starts."""
    import softgrip  # noqa: F401


def one_count(runs: int, duration: float) -> dict:
    """One study of ``runs`` runs in this process (the child of ``memory``)."""
    from softgrip.study import parse_spec, sweep
    from softgrip.study.runner import close_local_client, local_client

    s = parse_spec(study_text(runs, duration), "bench")
    assert s.total_runs == runs and s.duration == duration
    baseline = peak_rss_kb()
    client = local_client(2)
    try:
        client.run(warm)
        running = [0]  # the largest resident set while batches arrive, before the final table

        def seen(rows) -> None:
            running[0] = max(running[0], status_kb("VmRSS"))

        with tempfile.TemporaryDirectory() as out:
            t0 = time.perf_counter()
            table = sweep(s, client, out=out, on_batch=seen)
            wall = time.perf_counter() - t0
            size = sum(f.stat().st_size for f in Path(out).rglob("*") if f.is_file())
        workers = sorted(client.run(peak_rss_kb).values())
    finally:
        close_local_client(client)
    assert table.num_rows == runs
    return {"runs": runs, "wall_s": wall, "client_peak_kb": peak_rss_kb() - baseline,
            "client_running_kb": running[0] - baseline, "table_bytes": table.nbytes,
            "worker_peak_kb": workers, "results_bytes": size}


def memory(a) -> None:
    print(f"runs of {a.duration} s on 2 LocalCluster workers, one fresh process per count", flush=True)
    print("| runs | wall [s] | runs/s | client RSS above baseline while running, peak with the final table [MB] "
          "| the final table [MB] | workers' peak RSS [MB] | results folder [MB] |")
    print("|---|---|---|---|---|---|---|")
    for runs in (int(c) for c in a.counts.split(",")):
        out = subprocess.run([sys.executable, __file__, "_one", str(runs), str(a.duration)],
                             capture_output=True, text=True, check=True)
        r = json.loads(out.stdout.strip().splitlines()[-1])
        print(f"| {runs} | {r['wall_s']:.1f} | {runs / r['wall_s']:.0f} | {r['client_running_kb'] / 1024:.1f}, "
              f"{r['client_peak_kb'] / 1024:.1f} | {r['table_bytes'] / 2**20:.1f} | "
              + ", ".join(f"{w / 1024:.0f}" for w in r["worker_peak_kb"])
              + f" | {r['results_bytes'] / 2**20:.1f} |", flush=True)


def external_cluster(workers: int = 2):
    """A ``dask scheduler`` and ``workers`` ``dask worker`` processes on this machine:
    (address, processes)."""
    scheduler_file = Path(tempfile.mkdtemp()) / "scheduler.json"
    env = dict(os.environ, DASK_DISTRIBUTED__LOGGING__DISTRIBUTED="error")
    procs = [subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--port", "0",
                               "--dashboard-address", ":0", "--scheduler-file", str(scheduler_file)],
                              env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    deadline = time.monotonic() + 60
    while not scheduler_file.exists():
        if time.monotonic() > deadline:
            raise RuntimeError("dask scheduler did not start within 60 s")
        time.sleep(0.1)
    while True:  # the file can exist before it is whole
        try:
            address = json.loads(scheduler_file.read_text())["address"]
            break
        except (json.JSONDecodeError, KeyError):
            if time.monotonic() > deadline:
                raise
            time.sleep(0.1)
    for _ in range(workers):
        procs.append(subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", address,
                                       "--nthreads", "1", "--nworkers", "1", "--dashboard-address", ":0"],
                                      env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    return address, procs


def scheduler(a) -> None:
    from dask.distributed import Client

    from softgrip.study import parse_spec, sweep
    from softgrip.study.runner import close_local_client, local_client

    s = parse_spec(study_text(a.runs, 20.0), "bench")

    def rate(client) -> float:
        t0 = time.perf_counter()
        table = sweep(s, client)
        assert table.num_rows == a.runs
        return a.runs / (time.perf_counter() - t0)

    address, procs = external_cluster(2)
    try:
        external = Client(address)
        external.wait_for_workers(2, timeout=60)
        external.run(warm)
        local = local_client(2)
        local.run(warm)
        rates = {"LocalCluster": [], "external": []}
        clients = {"LocalCluster": local, "external": external}
        for k in range(a.repeats):  # alternately first: neither gets the quieter moments
            for name in (("LocalCluster", "external") if k % 2 == 0 else ("external", "LocalCluster")):
                rates[name].append(rate(clients[name]))
        close_local_client(local)
        external.close()
    finally:
        for p in procs[::-1]:
            p.terminate()
        for p in procs:
            p.wait(timeout=30)
    med = {k: statistics.median(v) for k, v in rates.items()}
    for k, v in rates.items():
        print(f"{k:13s} 2 workers, {a.runs} runs of 20 s: runs/s " + ", ".join(f"{r:.1f}" for r in v)
              + f"; median {med[k]:.1f}")
    print(f"ratio external / LocalCluster (medians): {med['external'] / med['LocalCluster']:.3f}")


def main() -> int:
    if len(sys.argv) > 1 and sys.argv[1] == "_one":
        print(json.dumps(one_count(int(sys.argv[2]), float(sys.argv[3]))))
        return 0
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="what", required=True)
    m = sub.add_parser("memory")
    m.add_argument("--counts", default="1000,10000,100000")
    m.add_argument("--duration", type=float, default=0.2)
    sc = sub.add_parser("scheduler")
    sc.add_argument("--runs", type=int, default=400)
    sc.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    memory(a) if a.what == "memory" else scheduler(a)
    return 0


if __name__ == "__main__":
    sys.exit(main())
