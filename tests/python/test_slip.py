"""Slip (docs/control.md, "Slip"): the shaped-locked controller's slip detector judged by the
plant's truth, which it never reads (each pad's slide on the object, softgrip.hands.slip). On both
gripper plants (the ideal one, the virtual rig with its valve lags, noise and cameras) slip is
induced by a push on the object and by an object heavier than the controller was told; the
squeeze target must rise within 50 ms of a pad starting to slide and the slide stop within
50 ms plus the valve lag; held runs of 60 s must trip at most once."""

import numpy as np
import pytest

import softgrip
from softgrip.hands import grasp, shaped_locked as grasp_control, slip
from softgrip.experiments import chapter7

G = 9.81
FINGER = softgrip.Finger.thesis()
TOLD = dict(regulate_squeeze=True, friction_min=0.5, object_mass=0.020, grip_margin=1.5, disturbance_max=0.0,
            grip_force_min=0.5, p_max=3.0)
VALVE_LAG = {"ideal": 0.0, "virtual": 0.05}  # the slowest chamber's (the virtual rig's segment 2)


def held(plant, side, mass, friction, hold, seed=7, push=0.0, push_start=1e300, detector=True):
    cfg = {"object": {"side": side, "mass": mass, "push": [0.0, push], "push_start": push_start},
           "contact": {"friction": friction}, "support": {"enabled": True}}
    rig = grasp.thesis_gripper(FINGER, FINGER, plant=plant, force=None, seed=seed, config=cfg)
    gains = dict(chapter7.RIG_GAINS if plant == "virtual" else chapter7.GAINS, **TOLD,
                 grip_force_max=0.8 if plant == "virtual" else 2.0, use_camera_tips=plant == "virtual",
                 sequence=dict(enabled=True, hold_time=hold), slip=dict(enabled=detector))
    c = grasp_control.ShapedLockedController(FINGER, FINGER, **gains)
    return grasp.simulate(rig, c, grasp.thesis_reference(), hold + 3.0)


def lift_time(r):
    return float(r.t[np.argmax(r.signals["grasp_phase"] == 2)])


def place_time(r):
    return float(r.t[np.argmax(r.signals["grasp_phase"] >= 3)])


def judged(r, after):
    rep = slip.judge(r, after=after)
    keep = [k for k, o in enumerate(rep.onsets) if o < place_time(r)]
    return rep, keep


# (plant, side, mass, friction, seed): objects other than the thesis's, pads near the told bound
PUSHED = [("ideal", 0.018, 0.012, 0.55, 3), ("ideal", 0.023, 0.018, 0.5, 5), ("virtual", 0.019, 0.012, 0.55, 3),
          ("virtual", 0.022, 0.016, 0.6, 5)]


@pytest.fixture(scope="module", params=PUSHED, ids=lambda c: f"{c[0]}-{c[1] * 1e3:g}mm-{c[2] * 1e3:g}g-mu{c[3]:g}")
def pushed(request):
    plant, side, mass, mu, seed = request.param
    t_push = lift_time(held(plant, side, mass, mu, 0.5, seed)) + 1.5
    runs = {on: held(plant, side, mass, mu, 2.5, seed, 2.5 * mass * G, t_push, on) for on in (True, False)}
    return request.param, t_push, runs


def test_a_push_that_slides_the_pads_raises_the_squeeze_within_50_ms_and_the_slide_stops(pushed):
    (plant, *_), t_push, runs = pushed
    r = runs[True]
    assert not r.dropped, r.drop_time
    rep, keep = judged(r, t_push)
    off, _ = judged(runs[False], t_push)
    # the push slides the pads of the grip-force law alone: the case is one of slip
    assert len(off.onsets) > 0 or runs[False].dropped
    for k in keep:
        assert rep.latencies[k] <= 0.05, (rep.onsets[k], rep.latencies[k])
        assert rep.rose[k], rep.onsets[k]
        assert rep.stops[k] <= 0.05 + VALVE_LAG[plant], (rep.onsets[k], rep.stops[k])


def test_on_the_ideal_plant_the_detector_never_slides_the_pads_further_than_the_law_alone(pushed):
    """(7.1 -> 5.4 mm for the 18 g object; a 12 g one's 0.5 mm slide is over before the raise
    tells.) On the virtual rig the two are within 0.2 mm (docs/control.md, "Slip": the squeeze
    is at its 0.8 N cap either way and the valves lag), which is not claimed; both must hold."""
    (plant, *_), t_push, runs = pushed
    slid = {}
    for on, r in runs.items():
        k0, k1 = np.searchsorted(r.t, t_push), np.searchsorted(r.t, place_time(r))
        slid[on] = float(np.max(r.slip[k1] - r.slip[k0]))
    if plant == "ideal":
        assert runs[False].dropped or slid[True] <= slid[False], slid
    else:
        assert not runs[True].dropped and not runs[False].dropped, slid


HEAVY = [("ideal", 0.020, 0.040, 0.5, 11), ("virtual", 0.018, 0.035, 0.6, 13), ("virtual", 0.023, 0.045, 0.8, 17)]


@pytest.mark.parametrize("plant,side,mass,mu,seed", HEAVY)
def test_an_object_heavier_than_told_is_caught_at_the_lift(plant, side, mass, mu, seed):
    """Told at most 20 g, 35-45 g: what slides from the lift on is detected in time and stops."""
    r = held(plant, side, mass, mu, 3.0, seed)
    assert not r.dropped, r.drop_time
    rep, keep = judged(r, lift_time(r))
    for k in keep:
        assert rep.latencies[k] <= 0.05, (rep.onsets[k], rep.latencies[k])
        assert rep.stops[k] <= 0.05 + VALVE_LAG[plant], (rep.onsets[k], rep.stops[k])
    # the squeeze stays within the configured maximum
    assert np.max(r.signals["grip_force"]) <= (0.8 if plant == "virtual" else 2.0) + 1e-12


@pytest.mark.parametrize("plant,side,mass,mu,seed", [("ideal", 0.021, 0.015, 0.7, 21), ("ideal", 0.018, 0.006, 0.5, 23),
                                                     ("virtual", 0.019, 0.008, 0.9, 23), ("virtual", 0.024, 0.019, 0.5, 29)])
def test_a_held_minute_trips_at_most_once(plant, side, mass, mu, seed):
    """The virtual rig with little room (docs/control.md, "Slip": 2 trips in 6 minutes of
    bench/slip_study.py's held runs)."""
    r = held(plant, side, mass, mu, 60.0, seed)
    assert not r.dropped, r.drop_time
    trips = slip.triggers(r)
    lift, place = lift_time(r), place_time(r)
    assert place - lift >= 60.0 - 1e-9
    assert np.sum((trips >= lift) & (trips < place)) <= 1, trips


def test_the_detector_is_off_by_default_and_needs_the_grip_force_law():
    c = grasp_control.ShapedLockedController(FINGER, FINGER, **chapter7.GAINS)
    assert c.gains["slip"]["enabled"] is False
    with pytest.raises(ValueError, match="slip.enabled: needs regulate_squeeze"):
        grasp_control.ShapedLockedController(FINGER, FINGER, **dict(chapter7.GAINS, slip=dict(enabled=True)))
    with pytest.raises(ValueError, match="trip_share"):
        grasp_control.ShapedLockedController(FINGER, FINGER, **dict(chapter7.GAINS, **TOLD, slip=dict(trip_share=1.5)))
