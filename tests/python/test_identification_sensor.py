"""Identification on logs whose sensor chain it is not told (issue 11, part 1).

The logs come from ``independent_rig.py``: scipy's LSODA on the plain numpy finger model,
its own valve lag and excitation, and digital scipy Butterworth/Bessel filters of order 1-4
with corners 10-60 Hz and delays 0-5 ms; three fingers other than the thesis's. The
identification estimates the chain (corner and delay as output-error parameters, order and
family by comparing fits) and must give K and alpha within 2 %, D within 10 %, and the
truth within 3 reported standard errors in at least 95 % of the cases (z-scores printed).
The larger study is bench/identification_sensor_chain.py (docs/identification.md).
"""

import numpy as np
import pytest

import independent_rig as ir
import softgrip
from softgrip import _core
from softgrip.finger.identification import identify
from softgrip.finger.excitation import multisine, run_on_rig
from softgrip.rig.log import RigLog
from softgrip.finger.sensor import SensorChain

EXCITATION = ir.Multisine(duration=20.0)

# A representative grid (not the product): every order, both families, corners 10-60 Hz,
# delays 0-5 ms, each finger twice, one seed per case.
CASES = [
    ("thesis-like", ir.Chain("butter", 1, 30.0, 0.000), 1),
    ("long-light", ir.Chain("butter", 2, 20.0, 0.002), 2),
    ("short-heavy", ir.Chain("bessel", 3, 40.0, 0.005), 3),
    ("thesis-like", ir.Chain("bessel", 4, 10.0, 0.001), 4),
    ("long-light", ir.Chain("butter", 4, 60.0, 0.004), 5),
    ("short-heavy", ir.Chain("butter", 3, 15.0, 0.003), 6),
]
IDS = [f"{f}-{c.family}{c.order}-{c.cutoff:g}Hz-{1e3 * c.delay:g}ms-s{s}" for f, c, s in CASES]

_trajectories: dict = {}
_results: dict = {}


def trajectory(name):
    if name not in _trajectories:
        _trajectories[name] = ir.true_trajectory(ir.FINGERS[name], EXCITATION)
    return _trajectories[name]


def log_of(name, chain, seed):
    d = ir.generate(ir.FINGERS[name], chain, EXCITATION, seed=seed, trajectory=trajectory(name))
    return RigLog.from_arrays(t=d["t"], p=d["p"], q=d["q"])


def identified(case):
    if case not in _results:
        name, chain, seed = case
        res = identify(log_of(name, chain, seed), known=ir.FINGERS[name].known(),
                       estimate_sensor=True)
        _results[case] = res
    return _results[case]


def test_the_independent_finger_model_agrees_with_numpy_model():
    """The generator's float transcription of the dynamics equals numpy_model's."""
    import numpy_model

    rng = np.random.default_rng(0)
    for name, f in ir.FINGERS.items():
        for _ in range(5):
            q, dq, p = rng.uniform(0.1, 1.5, 2), rng.normal(0, 2, 2), rng.uniform(0, 2, 2)
            ref = numpy_model.forward_dynamics(ir._params(f), q, dq, p)
            np.testing.assert_allclose(ir.forward_dynamics(f, q, dq, p), ref, rtol=1e-9)


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_unknown_chain_is_estimated_and_K_alpha_within_2pc_D_within_10pc(case):
    name, chain, _ = case
    res = identified(case)
    truth = ir.FINGERS[name].truth
    e = res.values / truth - 1
    z = (res.values - truth) / res.std_errors
    print(f"\n{IDS[CASES.index(case)]}: chain {res.sensor.describe()} (group delay "
          f"{1e3 * res.sensor.group_delay(1e-3):.2f} ms), rel. error "
          f"{np.array2string(100 * e, precision=2)} %, z {np.array2string(z, precision=2)}")
    assert np.all(np.abs(e[[0, 1, 4, 5]]) < 0.02), e
    assert np.all(np.abs(e[[2, 3]]) < 0.10), e
    assert res.sensor_estimated and set(res.sensor_std_errors) == {"cutoff", "delay"}
    # The chain's low-frequency delay is what K, D, alpha depend on: it must come out right
    # (the digital design's own group delay from scipy, plus the pure delay).
    b, a = (signal_design(chain))
    from scipy import signal

    true_gd = chain.delay + signal.group_delay((b, a), w=[1e-4], fs=1000.0)[1][0] / 1000.0
    assert abs(res.sensor.group_delay(1e-3) - true_gd) < 0.5e-3, (res.sensor, true_gd)


def signal_design(chain):
    from scipy import signal

    design = signal.butter if chain.family == "butter" else signal.bessel
    return design(chain.order, chain.cutoff, fs=1000.0)


def test_truth_within_3_standard_errors_in_95pc_of_all_estimates():
    z = np.array([(identified(c).values - ir.FINGERS[c[0]].truth) / identified(c).std_errors
                  for c in CASES])
    print("\nz-scores (K1 K2 D1 D2 a1 a2) per case:\n" + "\n".join(
        f"{i:>45}: {np.array2string(r, precision=2)}" for i, r in zip(IDS, z)))
    assert np.mean(np.abs(z) <= 3) >= 0.95, z


# ---- the misspecification check -----------------------------------------------------------


def test_timing_check_fires_on_a_mismatched_chain_when_estimation_is_disabled():
    """The issue's failure: a chain that delays more than the assumed first-order 30 Hz
    filter. Not estimated, the fit looks fine but is biased; the check must fire, warn and
    widen the standard errors (so that the truth is no longer many errors away)."""
    name, chain = "long-light", ir.Chain("butter", 3, 20.0, 0.003)
    res = identify(log_of(name, chain, 11), known=ir.FINGERS[name].known(), estimate_sensor=False)
    truth = ir.FINGERS[name].truth
    assert res.timing.fired, res.timing
    assert any("timing error" in w for w in res.warnings)
    z_narrow = (res.values - truth) / res.std_errors_unwidened
    z_wide = (res.values - truth) / res.std_errors
    print(f"\nmismatched chain: z before {np.array2string(z_narrow, precision=1)}, "
          f"after widening {np.array2string(z_wide, precision=1)}")
    assert np.max(np.abs(z_narrow)) > 5  # the bias the check is for
    assert np.all(res.std_errors >= res.std_errors_unwidened)
    assert np.max(np.abs(z_wide)) < 0.5 * np.max(np.abs(z_narrow))


def test_by_default_a_chain_the_timing_check_refuses_is_estimated_and_the_fit_redone():
    """The README's plain `identify` on that log: the check fires for the assumed chain, so the
    chain is estimated and the fit redone, and the answer is the estimated chain's, said so in
    a warning and the JSON; the first fit is kept in assumed_fit."""
    name, chain = "long-light", ir.Chain("butter", 3, 20.0, 0.003)
    log = log_of(name, chain, 11)
    res = identify(log, known=ir.FINGERS[name].known())
    truth = ir.FINGERS[name].truth
    assert res.sensor_estimated and res.sensor_estimated_automatically
    assert res.assumed_fit is not None and res.assumed_fit.timing.fired
    assert "the timing check fired for the assumed sensor chain" in res.warnings[0]
    assert res.to_dict()["identification"]["sensor"]["estimated_because"] == "the timing check fired for the assumed chain"
    z = (res.values - truth) / res.std_errors
    z_assumed = (res.assumed_fit.values - truth) / res.assumed_fit.std_errors_unwidened
    print(f"\ndefault identify: z {np.array2string(z, precision=2)}; the assumed chain's "
          f"(unwidened) {np.array2string(z_assumed, precision=1)}")
    assert np.max(np.abs(z)) <= 3, z
    assert np.max(np.abs(res.values / truth - 1)) < 0.25 * np.max(np.abs(res.assumed_fit.values / truth - 1))


@pytest.mark.parametrize("seed", [1, 2])
def test_timing_check_is_quiet_on_a_matched_chain(seed):
    """Virtual-rig logs whose chain the identification is told exactly (the default one, and
    three sections at 25 Hz with 3 ms delay): no timing warning, errors not widened."""
    finger = softgrip.Finger.thesis()
    for cfg, chain in [(None, SensorChain()),
                       ({"flex_order": 3, "flex_cutoff": 25.0, "flex_delay": 0.003},
                        SensorChain(order=3, cutoff=25.0, delay=0.003))]:
        log = run_on_rig(_core.VirtualRig(finger, cfg, seed), multisine(duration=20.0))
        res = identify(log, known=finger, sensor=chain)
        assert not res.timing.fired, (cfg, res.timing)
        assert not any("timing error" in w for w in res.warnings)
        assert res.std_errors_unwidened is None
