"""Where a simulated run's time goes, in instructions: each kind of run (finger closed loop,
grasp, Cartesian, the plant alone, identification's simulator, and two runs from Python) under
valgrind's callgrind, its instructions per period split into plant integration, sensing,
control, the reference and the rest (logging, allocation, copies, the loop's own work; for a
Python run also the Python around the C++ run). And item 3's cost against segments: the
instructions of one forward dynamics, one ROS2 step and one virtual-rig period of an
n-segment finger, n = 1..16, with the log-log slope.

Callgrind counts instructions, not time (no cache misses, no branch mispredictions, no
other process): the counts are exact and repeatable on a shared machine, the wall times beside
them are medians of 3 and a rough guide only.

Run (after `ninja -C build profile_runs`, softgrip installed in the interpreter for --python):
    python bench/profile_runs.py [--build build] [--seconds 2] [--python] [--segments]
"""

from __future__ import annotations

import argparse
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import textwrap
import time
from collections import defaultdict
from pathlib import Path

# --- reading a callgrind output file ---------------------------------------------------------


class Profile:
    """One callgrind output file: self cost per function, and the inclusive cost of every
    call edge (caller, callee) as callgrind records it (its `calls=` lines)."""

    def __init__(self, path: Path):
        self.self_cost: dict[str, int] = defaultdict(int)
        self.edges: dict[tuple[str, str], int] = defaultdict(int)
        self.object_of: dict[str, str] = {}
        self.total = 0
        names: dict[str, dict[str, str]] = {"fn": {}, "ob": {}}
        fn = ob = callee = None
        after_calls = False
        with open(path) as f:
            for line in f:
                line = line.rstrip("\n")
                if not line:
                    continue
                head = line[0]
                if head.isdigit() or head in "+-*":
                    cost = int(line.split()[1]) if len(line.split()) > 1 else 0
                    if after_calls:
                        self.edges[(fn, callee)] += cost
                        after_calls = False
                    else:
                        self.self_cost[fn] += cost
                    continue
                key, _, value = line.partition("=")
                if key in ("fn", "cfn", "ob", "cob"):
                    space = "fn" if key in ("fn", "cfn") else "ob"
                    name = self._name(names[space], value)
                    if key == "fn":
                        fn = name
                        self.object_of.setdefault(fn, ob or "")
                    elif key == "cfn":
                        callee = name
                    elif key == "ob":
                        ob = name
                elif key == "calls":
                    after_calls = True
                elif line.startswith(("summary:", "totals:")):
                    self.total = max(self.total, int(line.split()[1]))

    @staticmethod
    def _name(table: dict, value: str) -> str:
        m = re.match(r"\((\d+)\)(?: (.*))?$", value)
        if not m:
            return value
        if m.group(2) is not None:
            table[m.group(1)] = m.group(2)
        return table[m.group(1)]

    def functions(self, pattern: str) -> set[str]:
        rx = re.compile(pattern)
        return {f for f in set(self.self_cost) | {c for _, c in self.edges} if rx.search(f)}

    def inclusive(self, pattern: str, callers: str | None = None) -> int:
        """Instructions in every call into a function matching `pattern` from a function that
        does not match it (so nested matches count once); with `callers`, only the calls made
        by functions matching that."""
        inside = self.functions(pattern)
        by = self.functions(callers) if callers else None
        return sum(c for (caller, callee), c in self.edges.items()
                   if callee in inside and caller not in inside and (by is None or caller in by))

    def inclusive_object(self, name: str) -> int:
        """Instructions in every call into a function of the object file whose path contains
        `name` from a function of another object (e.g. Python -> softgrip's _core)."""
        inside = lambda f: name in self.object_of.get(f, "")  # noqa: E731
        return sum(c for (caller, callee), c in self.edges.items() if inside(callee) and not inside(caller))

    def calls_into(self, pattern: str) -> dict[str, int]:
        """Who calls the matching functions (caller -> instructions), for checking a split."""
        inside = self.functions(pattern)
        out: dict[str, int] = defaultdict(int)
        for (caller, callee), c in self.edges.items():
            if callee in inside and caller not in inside:
                out[caller] += c
        return dict(out)

    def callees_outside(self, root: str, skip: str, expand: str) -> dict[str, int]:
        """The inclusive cost of what `root` calls, descending into functions matching `expand`
        (the loop's own templates) and leaving out those matching `skip` (the categories)."""
        skip_rx, expand_rx = re.compile(skip), re.compile(expand)
        out: dict[str, int] = defaultdict(int)
        stack, seen = list(self.functions(root)), set()
        for r in stack:
            out[f"{r} (self)"] += self.self_cost.get(r, 0)
        while stack:
            f = stack.pop()
            if f in seen:
                continue
            seen.add(f)
            for (caller, callee), c in self.edges.items():
                if caller != f or callee == f or skip_rx.search(callee):
                    continue
                if expand_rx.search(callee):
                    out[f"{callee} (self)"] += self.self_cost.get(callee, 0) if callee not in seen else 0
                    stack.append(callee)
                else:
                    out[callee] += c
        return dict(out)


# --- the categories ----------------------------------------------------------------------------

PLANT = r"(VirtualRigT<[^>]*>|GripperRig)::advance\(\)$"
ROS2 = r"Ros2T<[^>]*>::step"  # the plant of identification's simulator (no rig)
SENSING = r"VirtualRigT<[^>]*>::(sample|endPeriod)\(\)$|GripperRig::updateMeasurement\(\)$"
CONTROL = r"Controller\w*(<[^>]*>)?::step\("
REFERENCE = r"Reference\w*(<[^>]*>)?::(evaluate|at)\("
LOOP = r"simulateClosedLoop|simulateGrasp|runPeriods|simulateSampled|simulateOpenLoop"

CASES = {  # case -> (the run's function, its plant, what the run is)
    "finger-adaptive": (r"profile::runFingerAdaptive\(", PLANT, "thesis finger, adaptive sliding (normalised), virtual rig"),
    "finger-pid": (r"profile::runFingerPid\(", PLANT, "thesis finger, PID (thesis PID reference), virtual rig"),
    "grasp": (r"profile::runGrasp\(", PLANT, "grasp: shaped-locked (virtual_rig preset), GripperRig, cameras"),
    "cartesian": (r"profile::runCartesian\(", PLANT, "Cartesian adaptive (default gains), virtual rig + camera"),
    "plant": (r"profile::runPlantAlone\(", PLANT, "the virtual rig alone, open loop, the adaptive run's commands"),
    "ident": (r"profile::runIdentSimulation\(", ROS2, "identification's simulator (simulateSampled, ROS2 1/sample)"),
}


def split(prof: Profile, total: int, periods: int, plant_pattern: str = PLANT) -> dict:
    """Instructions per period by category; sensing is part of the plant's advance and is
    taken out of it."""
    plant, sensing = prof.inclusive(plant_pattern), prof.inclusive(SENSING, callers=plant_pattern)
    control, reference = prof.inclusive(CONTROL), prof.inclusive(REFERENCE)
    rest = total - plant - control - reference
    per = lambda x: x / periods  # noqa: E731
    return dict(total=per(total), plant=per(plant - sensing), sensing=per(sensing), control=per(control),
                reference=per(reference), rest=per(rest))


def callgrind(cmd: list[str], out: Path, collect: str | None = None) -> Profile:
    """The profile of `cmd`; with `collect` (a function name, * wildcards) only what runs
    inside that function is counted (the setup, and a run made only to get commands, not)."""
    toggle = [f"--toggle-collect={collect}", "--collect-atstart=no"] if collect else []
    subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", "--compress-pos=no", *toggle,
                    *cmd], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return Profile(out)


def wall_ms(cmd: list[str]) -> float:
    """The driver's own median of 3 wall times [ms] of the run (setup excluded)."""
    out = subprocess.run([*cmd, "--repeat", "3"], check=True, capture_output=True, text=True).stdout
    m = re.search(r"median wall time of 3: ([0-9.]+) ms", out)
    return float(m.group(1)) if m else float("nan")


# --- the C++ runs ------------------------------------------------------------------------------


def profile_cases(driver: Path, seconds: float, work: Path, verbose: bool) -> list[dict]:
    periods = int(round(seconds * 1000))
    rows = []
    for case, (run, plant, what) in CASES.items():
        # the run's function as callgrind names it: profile::runX(...)
        collect = run.replace("\\(", "(*").replace("\\", "")
        prof = callgrind([str(driver), case, str(seconds)], work / f"{case}.out", collect)
        total = prof.total
        row = dict(case=case, what=what, **split(prof, total, periods, plant))
        row["wall_ms"] = wall_ms([str(driver), case, str(seconds)])
        row["rest_parts"] = sorted(
            prof.callees_outside(run, plant + "|" + CONTROL + "|" + REFERENCE, LOOP).items(), key=lambda kv: -kv[1])
        rows.append(row)
        if verbose:
            for name, pat in (("plant", plant), ("sensing", SENSING), ("control", CONTROL), ("reference", REFERENCE)):
                for caller, c in prof.calls_into(pat).items():
                    print(f"  [{case}] {name} called from {caller}: {c / periods:.0f} Ir/period")
    return rows


# --- the Python runs ---------------------------------------------------------------------------

PY_SETUP = {  # case -> the setup, ending in `run`, one run (SECONDS: the run's length)
    "python closed loop": """
        import softgrip
        from softgrip import _core
        from softgrip.finger import control, references
        from softgrip.experiments import chapter5
        finger = softgrip.Finger.thesis()
        rig = _core.VirtualRig(finger)
        c = control.AdaptiveSlidingController(chapter5.controller_estimate(finger), preset="normalised")
        ref = references.thesis_adaptive_free()
        run = lambda: control.simulate_closed_loop(rig, c, ref, SECONDS)
    """,
    "python sweep run": """
        import itertools
        from pathlib import Path
        from softgrip.study import parse_spec
        from softgrip.study.run import run_index
        text = Path(SPEC).read_text().replace("runs = 1000 ", "runs = 10 ", 1)
        text = text.replace("duration = 20.0", f"duration = {SECONDS}").replace("transient = 10.0", "transient = 1.0")
        text = text.replace('controllers = ["adaptive", "pid"]', 'controllers = ["adaptive"]')
        head, tail = text.split("[controller.pid]")
        text = head + tail.split("\\n", 2)[2]  # the PID's table (its header comment and one line) out
        study = parse_spec(text, "profile")
        index = itertools.count()
        # one run of the study as a sweep's worker runs it: draw, build, simulate, score
        run = lambda: run_index(study, next(index))
    """,
    "python ident simulation": """
        import numpy as np
        import softgrip
        from softgrip import _core
        from softgrip.finger import identification
        finger = softgrip.Finger.thesis()
        t = np.arange(int(round(SECONDS * 1000))) * 1e-3
        P = np.column_stack([0.8 + 0.4 * np.sin(3 * t), 0.8 + 0.4 * np.sin(3 * t + 1.57)])
        chain = identification.sensor_candidates("rc", 1)[0]
        q0, dq0 = np.zeros(2), np.zeros(2)
        # identification's simulation: the finger under the log's pressures, then the sensor chain
        run = lambda: chain.apply(_core.simulate_sampled(finger, q0, dq0, P, 1e-3, 1), 1e-3, q0, dq0)
    """,
}
SPEC = Path(__file__).resolve().parents[1] / "examples" / "sweep_fidelity.toml"
# case -> the plant's function in the installed _core (a Release build: the bindings' own
# functions have no symbols and identification's ROS2 steps are inlined, so that run's _core
# call is not split). Everything in calls from outside _core into _core is _core's (the C++
# run and the conversion of its log to numpy arrays); the rest of the run is Python's.
PY_PLANT = {"python closed loop": PLANT, "python sweep run": PLANT, "python ident simulation": None}
PY_WHAT = {"python closed loop": "from Python: simulate_closed_loop, the finger-adaptive case",
           "python sweep run": "from Python: one sweep run (examples/sweep_fidelity.toml, adaptive)",
           "python ident simulation": "from Python: simulate_sampled + the sensor chain"}


def setup_code(setup: str, seconds: float) -> str:
    return textwrap.dedent(setup).replace("SECONDS", repr(seconds)).replace("SPEC", repr(str(SPEC)))


def python_script(setup: str, runs: int, seconds: float) -> str:
    body = setup_code(setup, seconds)
    return body + "\nrun()\n" * 1 + f"for _ in range({runs - 1}):\n    run()\n"


def profile_python(seconds: float, work: Path) -> list[dict]:
    """Each Python case twice, with 1 and with 3 runs after the same setup: the difference / 2
    is one run's instructions without the imports and the first call's warm-up."""
    periods = int(round(seconds * 1000))
    env = dict(os.environ, PYTHONHASHSEED="0", OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
    rows = []
    for case, setup in PY_SETUP.items():
        profs = {}
        for runs in (1, 3):
            script = work / f"{case.replace(' ', '_')}_{runs}.py"
            script.write_text(python_script(setup, runs, seconds))
            out = work / f"{script.stem}.out"
            subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", "--compress-pos=no",
                            sys.executable, str(script)], check=True, env=env,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            profs[runs] = Profile(out)
        one = lambda f: (f(profs[3]) - f(profs[1])) / 2  # noqa: E731
        total = one(lambda p: p.total)
        row = dict(case=case, what=PY_WHAT[case])
        row.update(split_python(one, total, periods, PY_PLANT[case]))
        row["wall_ms"] = python_wall_ms(setup, seconds)
        rows.append(row)
    return rows


def split_python(one, total, periods, plant_pattern) -> dict:
    core = one(lambda p: p.inclusive_object("softgrip/_core"))
    if plant_pattern is None:  # not split: all of _core's call as the plant's
        plant, sensing, control, reference = core, 0.0, 0.0, 0.0
    else:
        plant = one(lambda p: p.inclusive(plant_pattern))
        sensing = one(lambda p: p.inclusive(SENSING, callers=plant_pattern))
        control = one(lambda p: p.inclusive(CONTROL))
        reference = one(lambda p: p.inclusive(REFERENCE))
    per = lambda x: x / periods  # noqa: E731
    return dict(total=per(total), plant=per(plant - sensing), sensing=per(sensing), control=per(control),
                reference=per(reference), rest=per(core - plant - control - reference), python=per(total - core),
                rest_parts=[])


def python_wall_ms(setup: str, seconds: float) -> float:
    ns: dict = {}
    exec(setup_code(setup, seconds), ns)
    ns["run"]()
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        ns["run"]()
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times)


# --- cost against segments ---------------------------------------------------------------------

SEGMENT_FUNCTIONS = {"forward dynamics": r"profile::segmentsForwardDynamics\(",
                     "ROS2 step": r"profile::segmentsRos2Steps\(",
                     "rig period": r"profile::segmentsRigPeriods\("}


def profile_segments(driver: Path, work: Path, ns: range, calls: int) -> dict[int, dict[str, float]]:
    out = {}
    for n in ns:
        prof = callgrind([str(driver), "segments", str(n), str(calls)], work / f"segments_{n}.out")
        out[n] = {name: prof.inclusive(pat) / calls for name, pat in SEGMENT_FUNCTIONS.items()}
        said = subprocess.run([str(driver), "segments", str(n), "1"], check=True, capture_output=True, text=True)
        m = re.search(r"rig period of (\d+) sub-steps", said.stdout)
        out[n]["sub-steps"] = int(m.group(1)) if m else -1
    return out


def cubic_fit(ns, ys):
    """Non-negative least squares y = a + b n + c n^2 + d n^3 (an unconstrained fit of four
    terms to these counts trades large terms of opposite sign): (a, b, c, d) and each term's
    share at the largest n."""
    import numpy as np
    from scipy.optimize import nnls

    n = np.asarray(ns, float)
    coef = nnls(np.column_stack([n ** k for k in range(4)]), np.asarray(ys, float))[0]
    terms = coef * n[-1] ** np.arange(4)
    return coef, terms / terms.sum()


def slope(ns, ys) -> float:
    """Least-squares slope of log y against log n."""
    x = [math.log(n) for n in ns]
    y = [math.log(v) for v in ys]
    mx, my = statistics.fmean(x), statistics.fmean(y)
    return sum((a - mx) * (b - my) for a, b in zip(x, y)) / sum((a - mx) ** 2 for a in x)


# --- printing ----------------------------------------------------------------------------------


def print_runs(rows: list[dict], seconds: float) -> None:
    cols = ("plant", "sensing", "control", "reference", "rest")
    print(f"\nInstructions per period (callgrind Ir), {seconds:g} s runs at 1 kHz; share of the total in ()")
    head = f"| {'run':24s} | {'total':>8s} | " + " | ".join(f"{c:>13s}" for c in cols) + f" | {'python':>13s} | wall (med of 3) |"
    print(head)
    print("|" + "|".join("-" * (len(c)) for c in head.split("|")[1:-1]) + "|")
    for r in rows:
        cells = [f"{r[c]:6.0f} ({100 * r[c] / r['total']:3.0f}%)" for c in cols]
        py = f"{r['python']:6.0f} ({100 * r['python'] / r['total']:3.0f}%)" if "python" in r else f"{'-':>13s}"
        print(f"| {r['case']:24s} | {r['total']:8.0f} | " + " | ".join(cells) +
              f" | {py} | {r['wall_ms']:9.2f} ms    |")
    for r in rows:
        if r["rest_parts"]:
            parts = ", ".join(f"{short(n)} {v / (seconds * 1000):.0f}" for n, v in r["rest_parts"][:6] if v > 0)
            print(f"  {r['case']}: rest = {parts}")


def short(name: str) -> str:
    """A function's name without namespaces, template arguments, return type and parameters."""
    note = re.search(r" \((self[^)]*)\)$", name)
    name = name.replace("softgrip::", "").replace("profile::", "").replace("detail::", "")
    while re.search(r"<[^<>]*>", name):
        name = re.sub(r"<[^<>]*>", "", name)
    name = re.sub(r"\(.*$", "", name).split(" ")[-1]
    return name + (f" ({note.group(1)})" if note else "")


def print_segments(table: dict[int, dict[str, float]]) -> None:
    names = list(SEGMENT_FUNCTIONS)
    print("\nInstructions per call against segments n (dynamic-size finger)")
    print("| n  | " + " | ".join(f"{n:>16s}" for n in names) + " | rig sub-steps |")
    print("|----|" + "|".join("-" * 18 for _ in names) + "|---------------|")
    for n, row in table.items():
        print(f"| {n:2d} | " + " | ".join(f"{row[k]:16.0f}" for k in names) + f" | {row['sub-steps']:13d} |")
    ns = list(table)
    for lo in (1, 4, 8):
        sub = [n for n in ns if n >= lo]
        if len(sub) >= 3:
            print(f"log-log slope over n = {sub[0]}..{sub[-1]}: " +
                  ", ".join(f"{k} {slope(sub, [table[n][k] for n in sub]):.2f}" for k in names))
    if len(ns) >= 5:
        for k in names:
            coef, shares = cubic_fit(ns, [table[n][k] for n in ns])
            print(f"{k}: non-negative fit {coef[0]:.0f} + {coef[1]:.0f} n + {coef[2]:.1f} n^2 + {coef[3]:.2f} n^3; "
                  f"at n = {ns[-1]} the terms' shares " +
                  ", ".join(f"{t} {100 * v:.0f}%" for t, v in zip(("1", "n", "n^2", "n^3"), shares)))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build", help="the CMake build directory (default: build)")
    ap.add_argument("--seconds", type=float, default=2.0)
    ap.add_argument("--python", action="store_true", help="also profile the Python runs")
    ap.add_argument("--segments", action="store_true", help="also the cost against segments n = 1..16")
    ap.add_argument("--no-runs", action="store_true", help="skip the C++ runs")
    ap.add_argument("--calls", type=int, default=200, help="calls per function for --segments")
    ap.add_argument("--keep", help="keep the callgrind files in this directory")
    ap.add_argument("--verbose", action="store_true", help="print who calls each category's functions")
    args = ap.parse_args()
    if shutil.which("valgrind") is None:
        sys.exit("profile_runs: valgrind is not installed (apt-get install valgrind)")
    driver = Path(args.build) / "bench" / "profile_runs"
    if not driver.exists():
        sys.exit(f"profile_runs: no driver at {driver}; build it: ninja -C {args.build} profile_runs")
    work = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="profile_runs_"))
    work.mkdir(parents=True, exist_ok=True)
    try:
        rows = [] if args.no_runs else profile_cases(driver, args.seconds, work, args.verbose)
        if args.python:
            rows += profile_python(args.seconds, work)
        if rows:
            print_runs(rows, args.seconds)
        if args.segments:
            print_segments(profile_segments(driver, work, range(1, 17), args.calls))
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
