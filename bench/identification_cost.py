"""What identification costs (issue 26, item 4): time and memory of `identify` on a multisine
log of the default virtual rig (thesis finger, first-order 30 Hz chain, 1 kHz).

- time: median of ``--repeats`` runs of identify with the chain known (``estimate_sensor=
  False``, the rig's chain given) and with the chain estimated (``estimate_sensor=True``);
- memory: each case in a fresh Python process: the peak RSS (VmHWM of /proc/self/status;
  not getrusage's ru_maxrss, which Linux carries over from the parent across exec) after
  reading the CSV and identifying, minus the peak right after ``import softgrip``,
  per sample of the log; and the peak of numpy's allocations during identify alone
  (tracemalloc; Eigen's allocations in _core are not traced).

    python bench/identification_cost.py --duration 60 --repeats 3
    python bench/identification_cost.py --duration 60 --repeats 1 --profile known  # cProfile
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


def make_log(path: str, duration: float, seed: int = 1) -> int:
    import softgrip
    from softgrip import _core
    from softgrip.finger.excitation import multisine, run_on_rig

    log = run_on_rig(_core.VirtualRig(softgrip.Finger.thesis(), None, seed),
                     multisine(duration=duration))
    log.write_csv(path)
    return len(log)


def identify_case(path: str, case: str):
    from softgrip.finger.identification import identify
    from softgrip.rig.log import RigLog
    from softgrip.finger.sensor import SensorChain

    log = RigLog.read_csv(path)
    if case == "known":
        return identify(log, sensor=SensorChain(), estimate_sensor=False), len(log)
    return identify(log, estimate_sensor=True), len(log)


def peak_rss() -> int:
    """This process's peak resident set [B] (Linux)."""
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) * 1024
    raise RuntimeError("no VmHWM in /proc/self/status (Linux only)")


def memory_child(path: str, case: str) -> None:
    """Run in a fresh process: prints a JSON line of the memory figures."""
    import tracemalloc

    import softgrip  # noqa: F401  (the baseline is after the import)
    import softgrip.finger.identification  # noqa: F401

    base = peak_rss()
    tracemalloc.start()
    res, k = identify_case(path, case)
    _, traced = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    peak = peak_rss()
    print(json.dumps({"samples": k, "baseline": base, "peak": peak, "traced_peak": traced,
                      "values": list(res.values)}))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--profile", choices=["known", "estimated"], help="cProfile one case")
    ap.add_argument("--memory-child", nargs=2, metavar=("CSV", "CASE"), help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.memory_child:
        memory_child(*a.memory_child)
        return 0
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "ms.csv")
        k = make_log(path, a.duration)
        print(f"log: {k} samples ({a.duration:g} s multisine, default virtual rig); load average "
              f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")
        if a.profile:
            import cProfile
            import pstats

            pr = cProfile.Profile()
            pr.enable()
            identify_case(path, a.profile)
            pr.disable()
            pstats.Stats(pr).sort_stats("tottime").print_stats(25)
            return 0
        for case, target in (("known", 0.5), ("estimated", 2.0)):
            times = []
            for _ in range(a.repeats):
                t0 = time.perf_counter()
                res, _ = identify_case(path, case)
                times.append(time.perf_counter() - t0)
            sims = res.timings.get("output_error_simulations")
            print(f"identify, chain {case:9s}: median {statistics.median(times):.2f} s of "
                  f"{a.repeats} (min {min(times):.2f} s; target <= {target} s), {sims} simulations")
        for case in ("known", "estimated"):
            out = subprocess.run([sys.executable, __file__, "--memory-child", path, case],
                                 capture_output=True, text=True, check=True).stdout
            m = json.loads(out.strip().splitlines()[-1])
            above = m["peak"] - m["baseline"]
            print(f"memory, chain {case:9s}: peak RSS {above / 1e6:.1f} MB above the post-import "
                  f"baseline = {above / m['samples']:.0f} B per sample (target <= 100); numpy "
                  f"peak during identify {m['traced_peak'] / 1e6:.1f} MB = "
                  f"{m['traced_peak'] / m['samples']:.0f} B per sample")
    return 0


if __name__ == "__main__":
    sys.exit(main())
