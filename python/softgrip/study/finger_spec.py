"""The tables of a finger study (``[study] kind = "finger"``, the default; docs/sweep.md): one
finger, or a hand of ``fingers`` fingers each drawn on its own, on the virtual rig under the
joint controllers. Tables: ``[study]``, ``[finger]``, ``[rig]``, ``[estimate]``,
``[controller.NAME]`` and ``[tune]`` (``softgrip tune``). Unknown keys are refused as
``FILE:LINE: key: message``.
"""

from __future__ import annotations

from . import distributions as D
from .spec_tables import (CONTROLLER_KEYS, ESTIMATE_KEYS, FINGER_KEYS, REFERENCES, TUNABLE, Parameter, Study,
                          _check_types, _Checker, _param, check_run_counts, controller_parameters, rig_parameters)

__all__ = ["parse_finger", "STUDY_KEYS", "TUNE_KEYS"]

STUDY_KEYS = {"runs": int, "seed": int, "duration": float, "transient": float, "fail_rmse": float,
              "reference": (str, dict), "controllers": list, "q0": list, "batch": int, "kind": str,
              "fingers": int, "worst_logs": int}
TUNE_KEYS = ("controller", "trials", "runs", "quantile", "seed", "gains")


def _require_fingers(c: _Checker, name: str, k: int) -> None:
    """The registry (control/controller_factory.hpp) says which K each controller drives."""
    from ..finger.control import CONTROLLER_NAMES, controller_entry

    entry = controller_entry(name)
    if entry is not None and entry["fingers"] not in (0, k):
        ok = [e["name"] for e in CONTROLLER_NAMES if e["fingers"] in (0, k)]
        c.fail("study.controllers", f"controller {name!r} drives K = {entry['fingers']}, not K = {k}; "
                                    f"for K = {k}: {', '.join(ok)}")


def _study_table(c: _Checker, t: dict) -> dict:
    _check_types(c, t, STUDY_KEYS)
    out = dict(kind=t.get("kind", "finger"), runs=t.get("runs", 100), seed=t.get("seed", 1), duration=float(t.get("duration", 20.0)),
               transient=float(t.get("transient", 10.0)), fail_rmse=float(t.get("fail_rmse", 0.1)),
               reference=t.get("reference", "thesis_adaptive_free"),
               controllers=t.get("controllers", ["adaptive"]), q0=t.get("q0"), batch=t.get("batch", 0),
               fingers=t.get("fingers", 1), worst_logs=t.get("worst_logs", 0))
    check_run_counts(c, out)
    if not 1 <= out["fingers"] <= 8:
        c.fail("study.fingers", f"must be in [1, 8] (a hand of up to 8 fingers), got {out['fingers']}")
    if out["fingers"] > 1 and out["kind"] != "finger":
        c.fail("study.fingers", f"a {out['kind']} study has its own fingers; fingers is for finger studies")
    for name in out["controllers"]:
        if name not in CONTROLLER_KEYS:
            c.fail("study.controllers", f"unknown controller {name!r}; expected some of {sorted(CONTROLLER_KEYS)}")
        _require_fingers(c, name, out["fingers"])
    if not out["controllers"] or len(set(out["controllers"])) != len(out["controllers"]):
        c.fail("study.controllers", f"expected distinct controller names, got {out['controllers']!r}")
    ref = out["reference"]
    if isinstance(ref, str) and ref not in REFERENCES:
        c.fail("study.reference", f"unknown reference {ref!r}; expected one of {list(REFERENCES)} or a "
                                  "table {{ offset, amplitude, omega, phase }}")
    if isinstance(ref, dict):
        c.unknown(ref, "study.reference", ("offset", "amplitude", "omega", "phase"))
        for k in ("offset", "amplitude", "omega"):
            if k not in ref:
                c.fail("study.reference", f"sinusoid: missing {k}")
    return out


def _parameters(c: _Checker, doc: dict, controllers: list[str]) -> list[Parameter]:
    params: list[Parameter] = []
    finger = doc.get("finger", {})
    c.unknown(finger, "finger", FINGER_KEYS)
    for k, v in finger.items():
        params.append(_param(c, "finger", k, v, True))
    params += rig_parameters(c, "rig", doc.get("rig", {}))
    est = doc.get("estimate", {})
    c.unknown(est, "estimate", ESTIMATE_KEYS)
    for k, v in est.items():
        params.append(_param(c, "estimate", k, v, False))
    params += controller_parameters(c, doc.get("controller", {}), controllers, CONTROLLER_KEYS)
    return params


def _tune_table(c: _Checker, t: dict, controllers: list[str]) -> dict:
    c.unknown(t, "tune", TUNE_KEYS)
    name = t.get("controller", controllers[0])
    if name not in TUNABLE:
        c.fail("tune.controller", f"unknown controller {name!r}; expected one of {sorted(TUNABLE)}")
    gains = t.get("gains")
    if not isinstance(gains, dict) or not gains:
        c.fail("tune.gains", "expected a table of gain = { uniform | loguniform | choice = ... }")
    space = {}
    for k, v in gains.items():
        if k not in TUNABLE[name]:
            c.fail(f"tune.gains.{k}", f"not a gain softgrip-rig accepts for {name}; expected one of {list(TUNABLE[name])}")
        d = c.value(f"tune.gains.{k}", v)
        if not isinstance(d, (D.Uniform, D.LogUniform, D.Choice)):
            c.fail(f"tune.gains.{k}", "expected a search range { uniform | loguniform | choice = ... }")
        space[k] = d
    q = t.get("quantile", 0.9)
    if not (isinstance(q, (int, float)) and 0 < q <= 1):
        c.fail("tune.quantile", f"expected a number in (0, 1], got {q!r}")
    out = dict(controller=name, trials=t.get("trials", 30), runs=t.get("runs", 32), quantile=float(q),
               seed=t.get("seed", 1), gains=space)
    for k in ("trials", "runs", "seed"):
        if not isinstance(out[k], int) or isinstance(out[k], bool) or out[k] < (0 if k == "seed" else 1):
            c.fail(f"tune.{k}", f"expected a positive integer, got {out[k]!r}")
    return out


def parse_finger(c: _Checker, doc: dict, source: str, text: str) -> Study:
    """The :class:`Study` of a finger spec (its TOML already read into ``doc``)."""
    c.unknown(doc, "", ("study", "finger", "rig", "estimate", "controller", "tune"))
    study = _study_table(c, doc.get("study", {}))
    params = _parameters(c, doc, study["controllers"])
    tune = _tune_table(c, doc["tune"], study["controllers"]) if "tune" in doc else None
    return Study(source=source, text=text, parameters=params, tune=tune, **study)
