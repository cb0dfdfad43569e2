"""softgrip sweep / tune (docs/sweep.md): spec validation, draws, the same table on any
number of workers, a killed worker, resume, replay, the GIL release of the closed-loop
binding, and tuned gains the rig's config parser accepts."""

import asyncio
import contextlib
import itertools
import os
import re
import select
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
from hypothesis import given, settings, strategies as st

import softgrip
from softgrip import _core
from softgrip.finger import control, references
from softgrip.cli import main
from softgrip.study import SpecError, controller_from_gains, load_gains, parse_spec, sweep
from softgrip.study import distributions as D
from softgrip.study.run import draw_inputs, run_index
from softgrip.study.interrupt import deferred_interrupt
from softgrip.study.runner import local_client
from softgrip.study.uncertainty import scaled_estimate

from rig_harness import EXAMPLE_CONFIG, require_apps

SMALL = """
[study]
runs = {runs}
seed = 7
duration = 1.0
transient = 0.5
controllers = ["adaptive", "pid"]
batch = {batch}

[finger]
stiffness = {{ uniform = [0.04, 0.10] }}
masses = {{ uniform = [0.010, 0.030] }}

[rig]
time_constant = {{ uniform = [0.02, 0.08] }}
p_max = 3.0

[estimate]
scale = {{ choice = [0.7, 1.3] }}

[controller.adaptive]
p_max = 3.0
Kv = {{ loguniform = [0.001, 0.004] }}

[controller.pid]
p_max = 3.0
"""


def small(runs=12, batch=2):
    return parse_spec(SMALL.format(runs=runs, batch=batch), "small.toml")


def refusal(text: str, edit: tuple, source: str) -> tuple[str, str]:
    """The spec ``text`` with ``edit`` (old, new) made, and the SpecError its parse gives."""
    edited = text.replace(*edit)
    assert edited != text, edit
    with pytest.raises(SpecError) as exc:
        parse_spec(edited, source)
    return edited, str(exc.value)


def serial_rows(study):
    return [r for i in range(study.total_runs) for r in run_index(study, i)]


def comparable(rows):
    # everything but the wall time of each run; a table cell None is a column absent from the row
    return [{k: v for k, v in r.items() if k != "run_time_s" and v is not None} for r in rows]


# ---- the spec ---------------------------------------------------------------------------------

@pytest.mark.parametrize("edit, line, key", [
    (("stiffness = {", "stifness = {"), 11, "finger.stifness"),
    (("{ uniform = [0.02, 0.08] }", "{ triangular = [0.02, 0.08] }"), 15, "rig.time_constant"),
    (("p_max = 3.0\n\n[estimate]", "p_maxx = 3.0\n\n[estimate]"), 16, "rig.p_maxx"),
    (("Kv = {", "Kw = {"), 23, "controller.adaptive.Kw"),
    (("scale = {", "sale = {"), 19, "estimate.sale"),
    (("duration = 1.0", "durations = 1.0"), 5, "durations"),
    (("{ loguniform = [0.001, 0.004] }", "{ loguniform = [0.0, 0.004] }"), 23, "controller.adaptive.Kv"),
    (('controllers = ["adaptive", "pid"]', 'controllers = ["adaptive", "lqr"]'), 7, "study.controllers"),
])
def test_unknown_keys_and_distributions_are_refused_with_their_line(edit, line, key):
    text, msg = refusal(SMALL.format(runs=4, batch=1), edit, "s.toml")
    if key == "durations":  # a key of [study]: reported with its table
        key = "study.durations"
    assert msg.startswith(f"s.toml:{line}: {key}:"), msg
    assert text.splitlines()[line - 1].lstrip().startswith(key.split(".")[-1] if "controllers" not in key
                                                           else "controllers")


def test_the_example_study_parses():
    s = parse_spec(Path(EXAMPLE_CONFIG).with_name("sweep_fidelity.toml").read_text(), "x")
    assert s.total_runs == 1000 and s.controllers == ["adaptive", "pid"] and s.tune["controller"] == "adaptive"


# ---- draws -----------------------------------------------------------------------------------

@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), index=st.integers(0, 11))
def test_draws_are_in_range_and_depend_on_seed_and_index_only(seed, index):
    s = parse_spec(SMALL.format(runs=12, batch=1).replace("seed = 7", f"seed = {seed}"), "s")
    v = draw_inputs(s, index)
    for a, b in itertools.permutations(range(3), 2):  # whatever was drawn before
        draw_inputs(s, (index + a + b) % 12)
    assert draw_inputs(s, index) == v
    assert all(0.04 <= x <= 0.10 for x in v["finger.stiffness"]) and len(v["finger.stiffness"]) == 2
    assert all(0.02 <= x <= 0.08 for x in v["rig.time_constant"])
    assert 0.001 <= v["adaptive.Kv"] <= 0.004 and v["estimate.scale"] in (0.7, 1.3)
    assert v["rig.p_max"] == 3.0
    # a neighbour's draws differ (independent streams, not one shared one)
    assert draw_inputs(s, (index + 1) % 12)["finger.stiffness"] != v["finger.stiffness"]


def test_grids_enumerate_every_combination():
    text = SMALL.format(runs=3, batch=1).replace("scale = { choice = [0.7, 1.3] }", "scale = { grid = [0.7, 1.0, 1.3] }")
    text = text.replace("p_max = 3.0\n\n[estimate]", "p_max = { grid = [2.0, 3.0] }\n\n[estimate]")
    s = parse_spec(text, "g")
    assert s.total_runs == 3 * 6
    cells = [(draw_inputs(s, i)["rig.p_max"], draw_inputs(s, i)["estimate.scale"]) for i in range(s.total_runs)]
    assert sorted(set(cells)) == sorted(itertools.product([2.0, 3.0], [0.7, 1.0, 1.3]))
    assert all(cells.count(c) == 3 for c in set(cells))


def test_loguniform_is_uniform_in_the_log():
    # Kolmogorov-Smirnov against the log-uniform CDF (scipy), 4000 draws: p > 1e-3
    from scipy import stats

    x = D.LogUniform(low=1e-3, high=1e-1).draw(np.random.default_rng(3), 4000)
    assert stats.kstest(np.log(x), stats.uniform(np.log(1e-3), np.log(1e-1) - np.log(1e-3)).cdf).pvalue > 1e-3


# ---- a row is the run it describes ------------------------------------------------------------

def test_a_row_matches_a_run_built_by_hand_from_its_inputs():
    s = small()
    row = run_index(s, 5)[0]  # adaptive
    f = softgrip.Finger.thesis().replace(stiffness=[row["finger.stiffness_1"], row["finger.stiffness_2"]],
                                         masses=[row["finger.masses_1"], row["finger.masses_2"]])
    cfg = dict(softgrip.default_rig_config(), seed=row["rig.seed"], p_max=3.0,
               time_constant=[row["rig.time_constant_1"], row["rig.time_constant_2"]])
    est = f.replace(masses=list(np.multiply(f.masses, row["estimate.scale"])),
                    stiffness=list(np.multiply(f.stiffness, row["estimate.scale"])),
                    damping=list(np.multiply(f.damping, row["estimate.scale"])))
    c = control.AdaptiveSlidingController(est, p_max=3.0, Kv=row["adaptive.Kv"])
    res = control.simulate_closed_loop(_core.VirtualRig(f, cfg), c, references.thesis_adaptive_free(), 1.0)
    e = res.q[res.t >= 0.5] - res.qd[res.t >= 0.5]
    assert row["rmse"] == pytest.approx(np.sqrt(np.mean(e ** 2)), rel=1e-12)
    assert row["rmse_2"] == pytest.approx(np.sqrt(np.mean(e[:, 1] ** 2)), rel=1e-12)
    assert row["max_p_cmd"] == pytest.approx(res.p_cmd.max(), rel=1e-12)
    assert "pid.p_max" not in row and "adaptive.Kv" in row


# ---- the same table wherever it runs; a killed worker; resume --------------------------------

def test_same_table_from_a_serial_loop_one_worker_and_two_workers():
    s = small(runs=10)
    expected = comparable(serial_rows(s))
    for workers in (1, 2):
        with local_client(workers) as client:
            got = sweep(s, client).to_pylist()
        assert comparable(got) == expected, workers
    with local_client(2, threads=True) as client:  # threads: the GIL is released
        assert comparable(sweep(s, client).to_pylist()) == expected


def test_a_worker_killed_mid_study_loses_no_run_and_duplicates_none(tmp_path):
    s = small(runs=40, batch=2)  # 20 tasks of ~0.1 s on 2 workers
    killed = []
    with local_client(2) as client:
        def kill_one(rows):
            if not killed:
                pids = client.run(os.getpid)  # worker address -> pid
                victim = sorted(pids)[0]
                os.kill(pids[victim], signal.SIGKILL)
                killed.append(victim)
        t = sweep(s, client, out=tmp_path / "out", on_batch=kill_one)
    assert killed
    runs = t.column("run").to_pylist()
    assert sorted(runs) == sorted(list(range(40)) * 2)  # every run, each controller once
    parts = [r for p in (tmp_path / "out" / "parts").glob("*.parquet") for r in pq.read_table(p).column("run").to_pylist()]
    assert sorted(parts) == sorted(runs)
    assert comparable(t.to_pylist()) == comparable(serial_rows(s))


def test_interrupt_keeps_the_results_and_resume_runs_only_the_rest(tmp_path):
    s = small(runs=12, batch=2)
    seen = []

    def interrupt(rows):
        seen.append(rows)
        if len(seen) == 2:
            raise KeyboardInterrupt
    with local_client(1, threads=True) as client:
        with pytest.raises(KeyboardInterrupt):
            sweep(s, client, out=tmp_path, on_batch=interrupt)
        kept = pq.read_table(tmp_path / "results.parquet")
        assert kept.num_rows == 2 * 2 * 2  # two batches of two runs, two controllers
        resumed = []
        t = sweep(s, client, out=tmp_path, resume=True, on_batch=resumed.append)
    first = {r["run"] for rows in seen for r in rows}
    assert not first & {r["run"] for rows in resumed for r in rows}  # nothing run twice
    assert comparable(t.to_pylist()) == comparable(serial_rows(s))
    with pytest.raises(ValueError, match="holds results already"):
        sweep(s, "unused", out=tmp_path)


@contextlib.contextmanager
def python_sigint_handler():
    """Python's default SIGINT handler for the block, as an interactive Python has it. A
    process started in the background by a non-interactive shell (a CI script's `cmd &`)
    inherits SIGINT ignored, and Python then leaves it ignored; the sweep, rightly, too."""
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)


def test_ctrl_c_inside_a_blocking_dask_call_is_raised_between_batches(tmp_path):
    # SIGINT while the main thread waits in a Dask client call: raised there, distributed's
    # sync() clean-up can fail and print a traceback (CI, distributed 2026.11); the sweep must
    # let the call finish and raise KeyboardInterrupt before the next batch
    s = small(runs=12, batch=2)
    seen, finished = [], []

    async def sigint_then_wait():  # runs on the client's event-loop thread
        os.kill(os.getpid(), signal.SIGINT)  # the main thread is inside client.sync: it waits for this
        await asyncio.sleep(0.1)

    def interrupt_in_a_client_call(rows):
        seen.append(rows)
        if len(seen) == 2:
            client.sync(sigint_then_wait)  # SIGINT lands while the main thread waits in distributed.utils.sync
            finished.append(True)
    with python_sigint_handler(), local_client(1, threads=True) as client:
        with pytest.raises(KeyboardInterrupt):
            sweep(s, client, out=tmp_path, on_batch=interrupt_in_a_client_call)
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # handler restored
    assert finished == [True] and len(seen) == 2
    assert pq.read_table(tmp_path / "results.parquet").num_rows == 2 * 2 * 2


def test_an_ignored_sigint_stays_ignored_during_a_sweep():
    # under nohup (SIGINT ignored) a sweep must not make itself interruptible
    old = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        with deferred_interrupt() as outer:
            assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
            assert not outer.requested
    finally:
        signal.signal(signal.SIGINT, old)
    with python_sigint_handler(), deferred_interrupt() as outer, deferred_interrupt() as inner:
        assert inner is outer  # nested blocks share one record
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.01)
        with pytest.raises(KeyboardInterrupt):
            inner.check()


# ---- the GIL ----------------------------------------------------------------------------------

def _long_run(out, controller=None):
    f = softgrip.Finger.thesis()
    c = controller or control.PidController(f)
    out.append(control.simulate_closed_loop(_core.VirtualRig(f, {"seed": 3}), c, references.thesis_pid(), 3.0))


def test_the_closed_loop_releases_the_gil_for_cpp_controllers():
    # With a switch interval of an hour the interpreter never takes the GIL from a thread that
    # holds it: this thread, woken by `entered` just before the other enters a 600 s C++ run
    # (~1 s of wall time), can run only once that thread releases the GIL. If the call releases
    # it, this thread runs while the call is under way and sees `done` unset; if it held the GIL
    # (the bug), this thread would run only after the call returned, and see `done` set.
    f = softgrip.Finger.thesis()
    rig, c, ref = _core.VirtualRig(f, {"seed": 3}), control.PidController(f), references.thesis_pid()
    entered, done = threading.Event(), threading.Event()

    def run():
        entered.set()
        _core.simulate_closed_loop(rig, c, ref, 600.0, None, False)
        done.set()

    old = sys.getswitchinterval()
    sys.setswitchinterval(3600.0)
    try:
        th = threading.Thread(target=run)
        th.start()
        entered.wait()
        ran_during_the_call = not done.is_set()
    finally:
        sys.setswitchinterval(old)
    th.join()
    assert ran_during_the_call, "this thread ran only after the C++ closed loop returned: it holds the GIL"


class _Pid:  # the Python controller of test_python_controller, enough to need the GIL
    def reset(self, t, q, p):
        self.i = np.zeros(2)

    def step(self, dt, t, q, p, qd, dqd, ddqd):
        e = qd - q
        self.i += e * dt
        return np.clip((0.03 * e + 1.2 * self.i) / np.array([0.076, 0.062]), 0.0, 2.0)


def test_python_and_cpp_controllers_in_threads_give_the_serial_results():
    serial = []
    _long_run(serial)
    _long_run(serial, control.PythonController(_Pid()))
    par = [[], [], [], []]
    threads = [threading.Thread(target=_long_run, args=(par[k], None if k % 2 == 0 else control.PythonController(_Pid())))
               for k in range(4)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    for k in range(4):
        np.testing.assert_array_equal(par[k][0].q, serial[k % 2].q)


# ---- CLI: report, replay, errors --------------------------------------------------------------

def test_cli_sweep_report_and_replay(tmp_path, capsys):
    spec = tmp_path / "s.toml"
    spec.write_text(SMALL.format(runs=6, batch=2))
    out = tmp_path / "out"
    from dask.distributed import LocalCluster

    # an existing cluster, reached by its scheduler's address as a remote one would be
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster:
        assert main(["sweep", str(spec), "--out", str(out), "--scheduler", cluster.scheduler_address,
                     "--no-progress"]) == 0
    assert comparable(pq.read_table(out / "results.parquet").to_pylist()) == comparable(
        serial_rows(parse_spec(spec.read_text(), str(spec))))
    csv_rows = (out / "results.csv").read_text().splitlines()
    assert len(csv_rows) == 1 + 12
    summary = (out / "summary.md").read_text()
    assert "| adaptive | 6 |" in summary and "| pid | 6 |" in summary and "row " in summary
    worst = int(re.search(r"- row (\d+): pid", summary).group(1))
    assert main(["sweep", "--replay", str(out), str(worst)]) == 0
    assert (out / f"replay-{worst}" / "log.csv").is_file() and (out / f"replay-{worst}" / "run.png").is_file()
    table = pq.read_table(out / "results.parquet").to_pylist()
    log = softgrip.RigLog.read_csv(out / f"replay-{worst}" / "log.csv")
    late = log.t >= 0.5
    e = log.columns["q_true_1"][late] - log.qd[late, 0], log.columns["q_true_2"][late] - log.qd[late, 1]
    assert np.sqrt(np.mean(np.square(e))) == pytest.approx(table[worst]["rmse"], rel=1e-6)
    spec.write_text(SMALL.format(runs=6, batch=2).replace("masses =", "mass ="))
    assert main(["sweep", str(spec), "--out", str(tmp_path / "o2")]) == 2
    assert f"{spec}:12: finger.mass: unknown key" in capsys.readouterr().err


def _cli_in_own_group(*argv):
    # its own process group, as a terminal's foreground job: killpg(SIGINT) is a Ctrl-C
    return subprocess.Popen([sys.executable, "-m", "softgrip.cli", *argv], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: (signal.signal(signal.SIGINT, signal.SIG_DFL), os.setpgrp()))


def test_ctrl_c_on_the_cli_keeps_the_results_so_far_and_exits_130(tmp_path):
    # a terminal's Ctrl-C: SIGINT to the whole process group (client and worker processes)
    spec = tmp_path / "s.toml"
    spec.write_text(SMALL.format(runs=400, batch=2))
    out = tmp_path / "out"
    p = _cli_in_own_group("sweep", str(spec), "--out", str(out), "--workers", "2", "--no-progress")
    deadline = time.monotonic() + 120
    while not list((out / "parts").glob("*.parquet")) and time.monotonic() < deadline:
        time.sleep(0.1)
    os.killpg(p.pid, signal.SIGINT)
    stdout, stderr = p.communicate(timeout=120)
    assert p.returncode == 130, stderr
    assert "interrupted: the results so far are kept" in stderr and "Traceback" not in stderr, stderr
    kept = pq.read_table(out / "results.parquet").column("run").to_pylist()
    assert 0 < len(set(kept)) < 400 and len(kept) == 2 * len(set(kept))
    assert f"{len(set(kept))} of 400 runs" in stdout


# ---- tune: gains the rig accepts ------------------------------------------------------------

TUNE = """
[tune]
controller = "adaptive"
trials = 4
runs = 3
seed = 2
gains = { Kv = { loguniform = [0.001, 0.004] }, Lambda = { uniform = [5.0, 15.0] } }
"""


def test_tune_writes_gains_that_python_and_the_rig_accept(tmp_path):
    text = SMALL.format(runs=6, batch=1).replace('Kv = { loguniform = [0.001, 0.004] }', 'preset = "normalised"') + TUNE
    spec = tmp_path / "t.toml"
    spec.write_text(text)
    assert main(["tune", str(spec), "--out", str(tmp_path), "--workers", "2", "--no-progress"]) == 0
    name, gains = load_gains(tmp_path / "gains.toml")
    assert name == "adaptive" and set(gains) == {"preset", "Kv", "Lambda"}
    trials = (tmp_path / "trials.csv").read_text().splitlines()
    assert len(trials) == 1 + 4
    best = min(float(line.split(",")[-1]) for line in trials[1:])
    assert f"{best:.5f} rad while tuning" in (tmp_path / "gains.toml").read_text()
    assert re.search(r"held-out runs with RMSE > 0.1 rad: \d of 3", (tmp_path / "gains.toml").read_text())
    f = softgrip.Finger.thesis()
    c = controller_from_gains(tmp_path / "gains.toml", f)
    direct = control.AdaptiveSlidingController(f, **gains)
    a, b = (control.simulate_closed_loop(control.IdealRig(f), x, references.thesis_adaptive_free(), 1.0) for x in (c, direct))
    np.testing.assert_array_equal(a.p_cmd, b.p_cmd)
    apps = require_apps()
    fragment = (tmp_path / "gains.toml").read_text()
    ok = _rig_offline(apps, tmp_path, fragment)
    assert ok.returncode == 0, ok.stderr
    # the mutant: a value the rig must refuse, in the same place, is refused by name
    bad = _rig_offline(apps, tmp_path, re.sub(r"(?m)^Kv = .*$", "Kv = -1.0", fragment))
    assert bad.returncode != 0 and "Kv" in bad.stderr


def test_ctrl_c_during_tune_exits_130_with_one_line_and_no_traceback(tmp_path):
    text = SMALL.format(runs=6, batch=1) + TUNE.replace("trials = 4", "trials = 500")
    spec = tmp_path / "t.toml"
    spec.write_text(text)
    p = _cli_in_own_group("tune", str(spec), "--out", str(tmp_path), "--workers", "2")
    ready, _, _ = select.select([p.stdout], [], [], 120)  # a hung child fails, not hangs, the test
    first = p.stdout.readline() if ready else ""  # "trial   0: ...": the cluster is up and tuning
    if not first.startswith("trial"):
        os.killpg(p.pid, signal.SIGKILL)
        pytest.fail(f"no first trial within 120 s: {first!r} {p.communicate()[1]}")
    os.killpg(p.pid, signal.SIGINT)
    stdout, stderr = p.communicate(timeout=120)
    assert p.returncode == 130, stderr
    assert stderr.strip().endswith("softgrip tune: interrupted") and "Traceback" not in stderr, stderr


def _rig_offline(apps, tmp_path, fragment):
    base = EXAMPLE_CONFIG.read_text()
    start, end = base.index("[controller]"), base.index("[reference]")
    cfg = tmp_path / "rig.toml"
    cfg.write_text(base[:start] + fragment + "\n" + base[end:])
    return subprocess.run([str(apps / "softgrip-rig"), "--config", str(cfg), "--offline", "--duration", "0.2",
                           "--log", str(tmp_path / "rig.csv")], capture_output=True, text=True, timeout=60)
