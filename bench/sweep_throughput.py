"""Throughput of softgrip sweep (docs/benchmarks.md, "Sweep throughput"): twenty-second
closed-loop runs of the adaptive controller on random fingers (examples/sweep_fidelity.toml,
adaptive only), on a LocalCluster of 1 and of 2 worker processes.

Run: python bench/sweep_throughput.py [--runs 2000] [--repeats 3] [--full 10000]
Prints the CPU and wall time of one run in-process, runs/s per repeat and their median for 1 and 2 workers, the ratio of the medians,
and with --full N the wall time of one study of N runs on 2 workers (cluster start-up
excluded, result merging included).
"""
import argparse
import statistics
import sys
import time
from pathlib import Path

import softgrip
from softgrip.study import local_client, parse_spec, sweep

SPEC = Path(__file__).resolve().parents[1] / "examples" / "sweep_fidelity.toml"


def study_text(runs: int, duration: float = 20.0) -> str:
    """The example study, adaptive only, of ``runs`` runs of ``duration`` s (RMSE over the second half)."""
    text = SPEC.read_text().replace("runs = 1000 ", f"runs = {runs} ", 1)
    text = text.replace("duration = 20.0 ", f"duration = {duration} ", 1)
    text = text.replace("transient = 10.0 ", f"transient = {duration / 2} ", 1)
    text = text.replace('controllers = ["adaptive", "pid"]', 'controllers = ["adaptive"]')
    return text.split("[controller.pid]")[0] + text.split("[controller.pid]")[1].split("\n", 2)[2]


def study(runs: int):
    s = parse_spec(study_text(runs), "bench")
    assert s.total_runs == runs and s.controllers == ["adaptive"] and s.duration == 20.0
    return s


def rate(client, runs: int) -> tuple[float, float]:
    s = study(runs)
    client.run(lambda: softgrip.Finger.thesis())  # workers have imported softgrip
    t0 = time.perf_counter()
    t = sweep(s, client)
    wall = time.perf_counter() - t0
    assert t.num_rows == runs
    return runs / wall, wall


def cpu_per_run(runs: int) -> tuple[float, float]:
    """(median CPU time, median wall time) [s] of one run in this process: the CPU time does
    not count the time other processes had the core, the wall time does."""
    from softgrip.study.run import run_index

    s = study(runs)
    cpu, wall = [], []
    for i in range(runs):
        c0, w0 = time.thread_time(), time.perf_counter()
        run_index(s, i)
        cpu.append(time.thread_time() - c0)
        wall.append(time.perf_counter() - w0)
    return statistics.median(cpu), statistics.median(wall)


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=3, help="0: only --full")
    ap.add_argument("--full", type=int, default=0, help="also one study of this many runs on 2 workers")
    a = ap.parse_args()
    cpu, wall = cpu_per_run(100)
    print(f"one run in-process (100 runs, medians): CPU {1e3 * cpu:.1f} ms, wall {1e3 * wall:.1f} ms "
          f"(wall/CPU {wall / cpu:.2f}: the share of the core others took)", flush=True)
    med = {}
    for workers in (1, 2) if a.repeats else ():
        with local_client(workers) as client:
            rates = [rate(client, a.runs)[0] for _ in range(a.repeats)]
        med[workers] = statistics.median(rates)
        print(f"{workers} worker(s): {a.runs} runs x {a.repeats}: runs/s " + ", ".join(f"{r:.1f}" for r in rates)
              + f"; median {med[workers]:.1f} ({1e3 * workers / med[workers]:.1f} ms per run per worker)", flush=True)
    if med:
        print(f"ratio 2 workers / 1 worker (medians): {med[2] / med[1]:.2f}")
    if a.full:
        with local_client(2) as client:
            r, wall = rate(client, a.full)
        print(f"full study: {a.full} runs on 2 workers in {wall:.1f} s ({r:.1f} runs/s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
