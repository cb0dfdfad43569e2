"""softgrip reproduce chapter 5: the report, and the claims docs/control.md makes about it.

The runs are deterministic (seeded virtual rig, single-threaded simulation), so the documented
table is reproduced to rounding; the bounds below are the documented numbers with a few per
cent for other compilers/libm, far tighter than what a broken controller gives (no parameter
adaptation, no force estimate, no derivative term: scripts/mutation_check.py shows each fails
here). Every RMSE is recomputed from the raw trajectories, not taken from the report.
The seed is the chapter's (5, the documented table); tests/python/test_closed_loop.py checks
the ranking on other seeds.
"""

import csv
import math

import numpy as np
import pytest

from softgrip.experiments import chapter5, load_chapter

#: docs/control.md, chapter-5 table (seed 5, 20 s, RMSE over t >= 5 s) [rad], (seg1, seg2).
DOCUMENTED = {
    ("adaptive_sliding", "free", "adaptive"): (0.0189, 0.0325),
    ("pid", "free", "adaptive"): (0.0346, 0.0311),
    ("adaptive_sliding", "free", "pid"): (0.0344, 0.0397),
    ("pid", "free", "pid"): (0.0538, 0.0473),
    ("adaptive_sliding", "constrained", "adaptive"): (0.0299, 0.0227),
    ("pid", "constrained", "adaptive"): (0.0376, 0.0239),
    ("adaptive_sliding", "constrained", "pid"): (0.0500, 0.0294),
    ("pid", "constrained", "pid"): (0.0713, 0.0460),
}
#: Relative tolerance on the documented RMSEs. The table is printed to 3 significant digits
#: (<= 0.3 % rounding) and the rig's noise hardly matters: seeds 1..8 give RMSEs within 0.5 %
#: of each other, so another platform's random numbers stay inside 1 %. Losing the parameter
#: adaptation or the force estimate moves them by 50-400 %, the adaptive controller's Kv = 0
#: by up to 9 %, PID's kd = 0 by up to 4 % (scripts/mutation_check.py).
REL_TOL = 0.01


def rmse_after(res, t0, t1=math.inf):
    """RMSE per segment of the true angle against the reference for t0 <= t < t1."""
    keep = (res.t >= t0) & (res.t < t1)
    e = res.q[keep] - res.qd[keep]
    return np.sqrt(np.mean(e ** 2, axis=0))


@pytest.fixture(scope="module")
def runs():
    return {key: chapter5.run_one(*key).result for key in DOCUMENTED}


@pytest.fixture(scope="module")
def rmse(runs):
    return {key: rmse_after(res, chapter5.TRANSIENT) for key, res in runs.items()}


@pytest.mark.parametrize("key", list(DOCUMENTED), ids=["-".join(k) for k in DOCUMENTED])
def test_each_rmse_is_the_documented_one(rmse, key):
    np.testing.assert_allclose(rmse[key], DOCUMENTED[key], rtol=REL_TOL)


@pytest.mark.parametrize("mode", ["free", "constrained"])
@pytest.mark.parametrize("protocol", ["adaptive", "pid"])
def test_adaptive_has_the_lower_summed_rmse_in_every_comparison(rmse, mode, protocol):
    """docs/control.md: 'adaptive-sliding has the lower summed RMSE in all four comparisons'
    (the margin on the slow adaptive reference is 15-20 %, on the PID reference 30 %)."""
    a = rmse["adaptive_sliding", mode, protocol].sum()
    b = rmse["pid", mode, protocol].sum()
    assert a < b, (a, b)


def test_adaptive_improves_as_it_adapts_while_pid_stays(runs):
    """docs/control.md: on the constrained adaptive reference the adaptive controller's summed
    RMSE over 5-s windows is 0.072, 0.047, 0.032 rad while PID stays at 0.061."""
    windows = [(5.0, 10.0), (10.0, 15.0), (15.0, 20.0)]
    a = [rmse_after(runs["adaptive_sliding", "constrained", "adaptive"], *w).sum() for w in windows]
    b = [rmse_after(runs["pid", "constrained", "adaptive"], *w).sum() for w in windows]
    np.testing.assert_allclose(a, [0.072, 0.047, 0.032], rtol=0.05)
    np.testing.assert_allclose(b, 0.061, rtol=0.05)
    assert a[0] > b[0] and a[2] < b[2]  # a 12 s run would rank them the other way


def test_agreement_with_thesis_table_4_3_is_as_documented(rmse):
    """docs/control.md: adaptive constrained within 10 % of Table 4.3 on both segments, PID
    constrained within 5 % on segment 1; adaptive free better than the rig on segment 1."""
    thesis = chapter5.THESIS_RMSE
    a = rmse["adaptive_sliding", "constrained", "adaptive"]
    assert np.all(np.abs(a / thesis["adaptive_sliding", "constrained"] - 1) < 0.10), a
    p = rmse["pid", "constrained", "pid"]
    assert abs(p[0] / thesis["pid", "constrained"][0] - 1) < 0.05, p
    assert rmse["adaptive_sliding", "free", "adaptive"][0] < thesis["adaptive_sliding", "free"][0]


def test_no_faults_and_commands_within_zero_and_p_max(runs):
    for key, res in runs.items():
        assert np.all(res.fault == 0), key
        assert np.all(np.isfinite(res.p_cmd)), key
        assert res.p_cmd.min() >= 0.0 and res.p_cmd.max() <= 2.0, key
        assert res.p_cmd.max() > 1.0, key  # the commands really use the range


# Last: the report (figures included) is the slow part; the claims above fail first.
def test_chapter5_writes_the_table_of_these_runs_and_figures(tmp_path, rmse):
    assert load_chapter(5) is chapter5
    calls = []
    report = chapter5.run(tmp_path, quick=True, progress=lambda d, t, s: calls.append((d, t)))
    assert report.chapter == 5
    assert calls[-1][0] == calls[-1][1] == 8
    with report.tables["rmse"].open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 8
    for r in rows:
        key = (r["controller"], r["mode"], r["reference"])
        # the table holds the RMSE of exactly these runs (written with 6 significant digits)
        np.testing.assert_allclose([float(r["rmse_seg1"]), float(r["rmse_seg2"])], rmse[key],
                                   rtol=1e-5)
        thesis_protocol = (key[0] == "adaptive_sliding") == (key[2] == "adaptive")
        assert (r["thesis_protocol"] == "True") == thesis_protocol
        if thesis_protocol:
            assert (float(r["thesis_seg1"]), float(r["thesis_seg2"])) == \
                chapter5.THESIS_RMSE[key[0], key[1]]
    assert len(report.figures) == 4 + 4 + 1
    assert all(p.exists() and p.stat().st_size > 0 for p in report.figures)
    # the report's verdicts agree with the independently recomputed numbers
    for m in ("free", "constrained"):
        for p in ("adaptive", "pid"):
            wins = rmse["adaptive_sliding", m, p].sum() < rmse["pid", m, p].sum()
            assert report.checks[f"adaptive beats PID, {m}, {p} reference"] == wins
