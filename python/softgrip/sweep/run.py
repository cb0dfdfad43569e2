"""One run of a study: its inputs drawn from the study seed and the run's index alone, the
closed loop of each controller on them, and the row of results per controller.

Nothing here depends on which process, thread or machine runs it, or on what ran before:
that is what makes a study's table the same on one core or a cluster.
"""

from __future__ import annotations

import time
from typing import Any, Optional

import numpy as np

from .. import _core, control, default_rig_config, references
from ..finger import Finger
from ..uncertainty import scaled_estimate
from . import distributions as D
from .spec import Parameter, Study, per_segment_rig_keys

__all__ = ["draw_inputs", "run_index", "simulate_run", "METRICS"]

N_SEGMENTS = 2
#: Result columns of every row, after the run's identity and its inputs.
METRICS = ("rmse", "rmse_1", "rmse_2", "max_error", "max_p_cmd", "max_p_chamber",
           "fault_samples", "failed", "run_time_s")


def _rng(study: Study, index: int) -> np.random.Generator:
    # one independent stream per run index (SeedSequence spawn keys), nothing shared
    return np.random.default_rng(np.random.SeedSequence(study.seed, spawn_key=(index,)))


def _grid_values(study: Study, index: int) -> dict[str, Any]:
    cell = index // study.runs
    out = {}
    for p in reversed(study.grids):  # mixed radix, the first grid varying slowest
        cell, k = divmod(cell, len(p.value.values))
        out[p.column] = p.value.values[k]
    return out


def draw_inputs(study: Study, index: int, override: Optional[dict] = None) -> dict[str, Any]:
    """Every parameter's value for run ``index``: ``column -> value`` (a list for per-segment
    parameters) plus ``rig.seed`` (grasp studies: ``rig1.seed``, ``rig2.seed``). Draws happen in the spec's order from the run's own
    stream; ``override`` (column -> value, e.g. a tuning trial's gains) replaces values
    after drawing, so the other draws do not move."""
    if not 0 <= index < study.total_runs:
        raise IndexError(f"run {index}: the study has {study.total_runs} runs")
    rng = _rng(study, index)
    grid = _grid_values(study, index)
    values: dict[str, Any] = {}
    for p in study.parameters:
        values[p.column] = _value(p, rng, grid)
    if study.kind == "grasp":  # one rig (noise) seed per finger, from the run's stream
        for i in (1, 2):
            values[f"rig{i}.seed"] = int(rng.integers(0, 2 ** 31 - 1))
    else:
        values["rig.seed"] = int(rng.integers(0, 2 ** 31 - 1))
    for i in range(2, study.fingers + 1):  # a hand: finger i drawn from a stream of its own
        rng_i = np.random.default_rng(np.random.SeedSequence(study.seed, spawn_key=(index, i)))
        for p in study.parameters:
            values[f"f{i}.{p.column}"] = _value(p, rng_i, grid)
        values[f"f{i}.rig.seed"] = int(rng_i.integers(0, 2 ** 31 - 1))
    values.update(override or {})
    return values


def _value(p: Parameter, rng, grid):
    v = p.value
    if isinstance(v, D.Grid):
        v = grid[p.column]
    elif isinstance(v, D.Distribution):
        drawn = v.draw(rng, N_SEGMENTS if p.per_segment else 1)
        drawn = [x.item() if hasattr(x, "item") else x for x in drawn]
        return drawn if p.per_segment else drawn[0]
    return v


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
    from .. import hand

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
    (study.fingers > 1) through softgrip.hand, every finger drawn on its own."""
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


def flat_inputs(values: dict) -> dict[str, Any]:
    """Per-segment inputs as ``column_1, column_2``: one scalar per table cell."""
    out = {}
    for k, v in values.items():
        if isinstance(v, (list, tuple)):
            out.update({f"{k}_{i + 1}": x for i, x in enumerate(v)})
        else:
            out[k] = v
    return out


def run_index(study: Study, index: int, override: Optional[dict] = None) -> list[dict[str, Any]]:
    """The rows of run ``index``: one per controller of the study, sharing its inputs (a
    paired comparison), controller-specific inputs only in that controller's row."""
    if study.kind == "grasp":
        from .grasp_run import grasp_rows

        values = draw_inputs(study, index, override)
        return grasp_rows(study, index, values, flat_inputs(values))
    rows = []
    for name in study.controllers:
        res, values, seconds = simulate_run(study, index, name, override)
        others = tuple(f"{c}." for c in study.controllers if c != name)
        inputs = {k: v for k, v in flat_inputs(values).items() if not k.startswith(others)}
        rows.append({"run": index, "controller": name, "cell": index // study.runs, **inputs,
                     **metrics(study, res), "run_time_s": seconds})
    return rows
