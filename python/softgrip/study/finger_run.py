"""One run of a finger study: the closed loop of each controller on the run's drawn inputs
(one finger on the virtual rig, or a hand of them), and the row of results per controller.
"""

from __future__ import annotations

import time
from typing import Any, Optional

import numpy as np

from .. import _core, default_rig_config
from ..finger import control, references
from ..finger.model import Finger
from .draw import N_SEGMENTS, draw_inputs, flat_inputs
from .spec_tables import Study, per_segment_rig_keys
from .uncertainty import scaled_estimate

__all__ = ["finger_rows", "simulate_run", "metrics", "METRICS"]

#: Result columns of every row, after the run's identity and its inputs.
METRICS = ("rmse", "rmse_1", "rmse_2", "max_error", "max_p_cmd", "max_p_chamber",
           "fault_samples", "failed", "run_time_s")


def _per_segment(v) -> list:
    return list(v) if isinstance(v, (list, tuple)) else [v] * N_SEGMENTS


def _group(values: dict, group: str) -> dict[str, Any]:
    pre = group + "."
    return {k[len(pre):]: v for k, v in values.items() if k.startswith(pre)}


def build_finger(values: dict) -> Finger:
    changes = {k: _per_segment(v) for k, v in _group(values, "finger").items()}
    return Finger.thesis().replace(**changes)


def build_rig_config(values: dict) -> dict:
    cfg = default_rig_config()
    for k, v in _group(values, "rig").items():
        if "." in k:
            outer, inner = k.split(".", 1)
            cfg[outer][inner] = v
        else:
            cfg[k] = _per_segment(v) if k in per_segment_rig_keys() else v
    return cfg


def build_controller(name: str, values: dict, finger: Finger):
    est = _group(values, "estimate")
    estimate = scaled_estimate(finger, est.pop("scale", 1.0), **est)
    kwargs = _group(values, name)
    if name == "adaptive":
        return control.AdaptiveSlidingController(estimate, **kwargs)
    return control.PidController(estimate, **kwargs)


def build_reference(study: Study):
    if isinstance(study.reference, str):
        return getattr(references, study.reference)()
    r = study.reference
    return references.sinusoid(r["offset"], r["amplitude"], r["omega"], r.get("phase", 0.0), n=N_SEGMENTS)


def finger_values(values: dict, i: int) -> dict:
    """Finger i's (1-based) inputs of a hand's run, under the names of a one-finger run:
    finger 1's are the run's own, finger i's carry the prefix ``f<i>.``."""
    if i == 1:
        return {k: v for k, v in values.items() if not (k[:1] == "f" and k[1:2].isdigit() and "." in k)}
    prefix = f"f{i}."
    return {k[len(prefix):]: v for k, v in values.items() if k.startswith(prefix)}


def _simulate_hand(study: Study, values: dict, controller: str):
    from ..hands import hand

    K = study.fingers
    per = [finger_values(values, i) for i in range(1, K + 1)]
    fingers = [build_finger(v) for v in per]
    rig = hand.HandRig(fingers, placements=hand.opposed((K + 1) // 2, K // 2, 0.2),
                       configs=[build_rig_config(v) for v in per])
    ctrl = hand.FingerwiseController([build_controller(controller, v, f) for v, f in zip(per, fingers)])
    q0 = None if study.q0 is None else list(study.q0) * K
    return control.simulate_closed_loop(rig, ctrl, references.stacked(build_reference(study), K), study.duration,
                                        q0=q0)


def simulate_run(study: Study, index: int, controller: str, override: Optional[dict] = None):
    """(ClosedLoopResult, inputs, run time [s]) of run ``index`` with ``controller``; a hand's
    (study.fingers > 1) through softgrip.hands.hand, every finger drawn on its own."""
    values = draw_inputs(study, index, override)
    if study.fingers > 1:
        t0 = time.perf_counter()
        res = _simulate_hand(study, values, controller)
        return res, values, time.perf_counter() - t0
    finger = build_finger(values)
    rig = _core.VirtualRig(finger, build_rig_config(values))
    ctrl = build_controller(controller, values, finger)
    t0 = time.perf_counter()
    res = control.simulate_closed_loop(rig, ctrl, build_reference(study), study.duration, q0=study.q0)
    return res, values, time.perf_counter() - t0


def metrics(study: Study, res) -> dict[str, Any]:
    """The row's results; rmse_1, rmse_2 per segment (over every finger of a hand), and for a
    hand also rmse_f<k> per finger."""
    late = res.t >= study.transient
    e = res.error[late]
    by_segment = e.reshape(len(e), study.fingers, N_SEGMENTS)
    per = np.sqrt(np.mean(by_segment ** 2, axis=(0, 1)))
    both = float(np.sqrt(np.mean(e ** 2)))
    faults = int(np.count_nonzero(res.fault))
    failed = bool(faults > 0 or not np.isfinite(both) or both > study.fail_rmse)
    out = {"rmse": both, "rmse_1": float(per[0]), "rmse_2": float(per[1]),
           "max_error": float(np.max(np.abs(e))), "max_p_cmd": float(np.max(res.p_cmd)),
           "max_p_chamber": float(np.max(res.p_chamber)), "fault_samples": faults, "failed": failed}
    if study.fingers > 1:
        for k in range(study.fingers):
            out[f"rmse_f{k + 1}"] = float(np.sqrt(np.mean(by_segment[:, k] ** 2)))
    return out


def finger_rows(study: Study, index: int, override: Optional[dict] = None) -> list[dict[str, Any]]:
    """The rows of run ``index``: one per controller of the study, sharing its inputs (a
    paired comparison), controller-specific inputs only in that controller's row."""
    rows = []
    for name in study.controllers:
        res, values, seconds = simulate_run(study, index, name, override)
        others = tuple(f"{c}." for c in study.controllers if c != name)
        inputs = {k: v for k, v in flat_inputs(values).items() if not k.startswith(others)}
        rows.append({"run": index, "controller": name, "cell": index // study.runs, **inputs,
                     **metrics(study, res), "run_time_s": seconds})
    return rows
