"""One run of a grasp study: the chapter-7 gripper (softgrip.hands.grasp.thesis_gripper) and the
shaped-locked controller built from the run's drawn inputs, the grasp loop from the grasp
already made at the reference's start (softgrip.hands.grasp.simulate), and its row of scores.

Defaults are the chapter-7 protocol (softgrip.experiments.chapter7.run_protocol): thesis
fingers, the thesis object (20 mm, 20 g), 0.3 N down on both tips from 1 s, the controller
gains chapter7.GAINS (chapter7.RIG_GAINS, the virtual_rig preset, on the virtual plant) at p_max 3 bar with the gripping spring of chapter7.design_stiffness()
and camera tips on the virtual plant; the spec's values replace any of them.
"""

from __future__ import annotations

import copy
import time
import warnings
from typing import Any, Optional

import numpy as np

from ..hands import grasp, shaped_locked as grasp_control
from ..finger.model import Finger
from .uncertainty import scaled_estimate
from .draw import draw_inputs, flat_inputs
from .spec_tables import Study

__all__ = ["GRASP_METRICS", "simulate_grasp_run", "grasp_metrics", "grasp_rows", "grasp_run_rows"]

#: Result columns of a grasp row, after the run's identity and its inputs.
GRASP_METRICS = ("rmse_locked_x", "rmse_locked_y", "rmse_shaped_x", "rmse_shaped_y", "rmse_object_x",
                 "rmse_object_y", "rmse_object_angle", "dropped", "drop_time", "max_slip", "max_p_cmd",
                 "fault_samples", "failed", "error", "run_time_s")
N_SEGMENTS = 2


def _group(values: dict, group: str) -> dict[str, Any]:
    pre = group + "."
    return {k[len(pre):]: v for k, v in values.items() if k.startswith(pre)}


def _per_segment(v) -> list:
    return list(v) if isinstance(v, (list, tuple)) else [v] * N_SEGMENTS


def build_fingers(values: dict) -> tuple[Finger, Finger]:
    """[finger] for both, then [finger1] / [finger2] over it."""
    both = {k: _per_segment(v) for k, v in _group(values, "finger").items()}
    out = []
    for i in (1, 2):
        own = {k: _per_segment(v) for k, v in _group(values, f"finger{i}").items()}
        out.append(Finger.thesis().replace(**{**both, **own}))
    return out[0], out[1]


def _set(cfg: dict, key: str, v) -> None:
    if "." in key:
        outer, inner = key.split(".", 1)
        cfg[outer] = dict(cfg.get(outer) or {})
        cfg[outer][inner] = v
    else:
        cfg[key] = _per_segment(v) if key == "time_constant" else v


def build_gripper(study: Study, values: dict, fingers: tuple[Finger, Finger]):
    """The chapter-7 gripper of ``study.plant`` with [rig], [rig<i>], [object], [contact] and the
    run's two rig seeds over it."""
    # A made grasp (a sequence) has no protocol disturbance of its own: at the chapter-7 run's
    # 1 s it would land mid-closing; [rig] force tables still apply.
    force = None if makes_its_grasp(study, values) else grasp.THESIS_FORCE
    base = grasp.thesis_gripper(*fingers, plant=study.plant, force=force).config
    config: dict[str, Any] = {}
    for i in (1, 2):
        cfg = copy.deepcopy(base[f"finger{i}"])
        cfg["substeps"] = 0  # automatic for this run's object and support, not the base rig's
        for group in ("rig", f"rig{i}"):
            for k, v in _group(values, group).items():
                _set(cfg, k, v)
        cfg["seed"] = values[f"rig{i}.seed"]
        config[f"finger{i}"] = cfg
    for group in ("object", "contact"):  # partial tables: the plant derives the rest (inertia from mass)
        if table := _group(values, group):
            config[group] = table
    if makes_its_grasp(study, values):
        config["support"] = {"enabled": True}
    return grasp.thesis_gripper(*fingers, plant=study.plant, force=force, config=config)


def controller_gains(study: Study, name: str, values: dict) -> dict:
    from ..experiments import chapter7

    base = chapter7.RIG_GAINS if study.plant == "virtual" else chapter7.GAINS  # as chapter 7 runs each plant
    gains = dict(base, p_max=grasp.P_MAX_THESIS, gripping_stiffness=chapter7.design_stiffness(),
                 use_camera_tips=study.plant == "virtual")
    own = _group(values, name)
    sequence = {k.partition(".")[2]: v for k, v in own.items() if k.startswith("sequence.")}
    gains.update({k: v for k, v in own.items() if not k.startswith("sequence.")})
    if sequence:
        gains["sequence"] = sequence
    return gains


def makes_its_grasp(study: Study, values: dict) -> bool:
    """Whether the study's controller makes its grasp (a sequence: the object on a support)."""
    return any(bool(values.get(f"{name}.sequence.enabled", False)) for name in study.controllers)


def build_controller(study: Study, name: str, values: dict, fingers: tuple[Finger, Finger]):
    est = _group(values, "estimate")
    scale = est.pop("scale", 1.0)
    models = [scaled_estimate(f, scale, **est) for f in fingers]
    return grasp_control.ShapedLockedController(*models, **controller_gains(study, name, values))


def build_grasp_reference(study: Study):
    if isinstance(study.reference, str):
        return grasp.thesis_reference()
    return grasp.sinusoid_reference(**study.reference)


def simulate_grasp_run(study: Study, values: dict, controller: str):
    """(GraspResult, run time [s]) of the run with inputs ``values``; ValueError when the
    reference's start is out of a drawn finger's reach."""
    fingers = build_fingers(values)
    rig = build_gripper(study, values, fingers)
    ctrl = build_controller(study, controller, values, fingers)
    t0 = time.perf_counter()
    res = grasp.simulate(rig, ctrl, build_grasp_reference(study), study.duration)
    return res, time.perf_counter() - t0


def grasp_metrics(study: Study, res) -> dict[str, Any]:
    """Scores over t >= transient (a dropped object's grasp up to the drop: GraspResult)."""
    with warnings.catch_warnings():  # dropped before the transient: nothing left to score, NaN
        warnings.simplefilter("ignore", RuntimeWarning)
        locked, shaped, obj = (res.rmse_locked(study.transient), res.rmse_shaped(study.transient),
                               res.rmse_object(study.transient))
    scores = np.concatenate([locked, shaped, obj])
    faults = int(np.count_nonzero(res.fault))
    return {"rmse_locked_x": float(locked[0]), "rmse_locked_y": float(locked[1]),
            "rmse_shaped_x": float(shaped[0]), "rmse_shaped_y": float(shaped[1]),
            "rmse_object_x": float(obj[0]), "rmse_object_y": float(obj[1]), "rmse_object_angle": float(obj[2]),
            "dropped": res.dropped, "drop_time": res.drop_time if res.dropped else float("nan"),
            "max_slip": float(np.max(res.slip)), "max_p_cmd": float(np.max(res.p_cmd)),
            "fault_samples": faults,
            "failed": bool(res.dropped or faults > 0 or not np.all(np.isfinite(scores))), "error": ""}


def _unstarted(message: str) -> dict[str, Any]:
    nan = float("nan")
    return {**{k: nan for k in GRASP_METRICS[:7]}, "dropped": False, "drop_time": nan, "max_slip": nan,
            "max_p_cmd": nan, "fault_samples": 0, "failed": True, "error": message}


def grasp_rows(study: Study, index: int, values: dict, flat: dict) -> list[dict[str, Any]]:
    """The rows of run ``index`` (inputs ``values``, flattened ``flat``), one per controller."""
    rows = []
    for name in study.controllers:
        try:
            res, seconds = simulate_grasp_run(study, values, name)
            scores = grasp_metrics(study, res)
        except grasp.UnreachableStart as exc:
            # a drawn finger cannot reach the reference's start: a failed run, saying why
            scores, seconds = _unstarted(str(exc)), 0.0
        others = tuple(f"{c}." for c in study.controllers if c != name)
        inputs = {k: v for k, v in flat.items() if not k.startswith(others)}
        rows.append({"run": index, "controller": name, "cell": index // study.runs, **inputs, **scores,
                     "run_time_s": seconds})
    return rows


def grasp_run_rows(study: Study, index: int, override: Optional[dict] = None) -> list[dict[str, Any]]:
    """The rows of run ``index``, its inputs drawn once for every controller."""
    values = draw_inputs(study, index, override)
    return grasp_rows(study, index, values, flat_inputs(values))
