"""``softgrip tune``: controller gains that minimise a quantile of the RMSE over the spec's
uncertainty (optuna's TPE sampler; each trial's runs are Dask tasks).

Every trial runs the same run indices (common random numbers: trials differ by their gains
only, not by luck of the draw). The best gains are then re-run on as many fresh run indices
(not seen while tuning) next to the spec's own gains, so that the file reports what they are
worth and not only the optimistic in-sample value.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np

from . import distributions as D
from .gains import RIG_GAIN_KEYS, write_gains
from .interrupt import deferred_interrupt
from .runner import _workers, batches, close_local_client, each_completed, local_client, run_batch, scatter_study
from .spec import Study, load_spec

__all__ = ["TuneResult", "tune"]


@dataclass
class TuneResult:
    controller: str
    gains: dict
    objective: float            # quantile of the RMSE on the tuning runs [rad]
    holdout: float              # the same on the held-out runs
    baseline_holdout: float     # the spec's own gains on the held-out runs
    quantile: float
    trials: list                # (number, gains, objective)
    failed: int = 0             # held-out runs with RMSE > the study's fail_rmse, tuned gains
    baseline_failed: int = 0    # the same with the spec's gains
    path: Optional[Path] = None


def _suggest(trial, name: str, d: D.Distribution):
    if isinstance(d, D.Choice):
        return trial.suggest_categorical(name, list(d.values))
    return trial.suggest_float(name, d.low, d.high, log=isinstance(d, D.LogUniform))


def _rmse(client, shared, indices: list[int], override: dict) -> np.ndarray:
    """The RMSE of the runs ``indices`` of the study ``shared`` (on the workers already)."""
    chunks = batches(indices, max(1, len(indices) // (2 * _workers(client))))
    futures = client.map(run_batch, [shared] * len(chunks), chunks, override=override, pure=False)
    rows: list[dict] = []
    each_completed(client, futures, rows.extend)  # Ctrl-C between batches, not inside Dask
    rmse = np.array([r["rmse"] for r in rows], dtype=float)
    rmse[~np.isfinite(rmse)] = np.inf  # a diverged run is the worst possible, not missing
    return rmse


def tune(spec, client=None, *, out, workers: Optional[int] = None, progress: bool = False) -> TuneResult:
    import optuna

    study = spec if isinstance(spec, Study) else load_spec(spec)
    if study.tune is None:
        raise ValueError(f"{study.source}: no [tune] table")
    t = study.tune
    name = t["controller"]
    if name not in study.controllers:
        raise ValueError(f"{study.source}: tune.controller {name!r} is not in study.controllers {study.controllers}")
    if 2 * t["runs"] > study.total_runs:
        raise ValueError(f"{study.source}: tune.runs = {t['runs']} needs study.runs >= {2 * t['runs']} "
                         f"(tuning runs plus as many held-out runs), the study has {study.total_runs}")
    only = dataclasses.replace(study, controllers=[name])
    tuning, held_out = list(range(t["runs"])), list(range(t["runs"], 2 * t["runs"]))
    own = client is None
    client = client or local_client(workers)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    opt = optuna.create_study(direction="minimize", sampler=optuna.samplers.TPESampler(seed=t["seed"]))
    trials = []
    # Ctrl-C is taken between trials (and between batches, in _rmse), never inside a Dask call
    # such as client.map or scatter, nor inside the clean-up (interrupt.py)
    with deferred_interrupt() as interrupt:
        try:
            [shared] = scatter_study(client, only)  # once: every trial runs the same study
            for _ in range(t["trials"]):
                interrupt.check()
                trial = opt.ask()
                gains = {k: _suggest(trial, k, d) for k, d in t["gains"].items()}
                rmse = _rmse(client, shared, tuning, {f"{name}.{k}": v for k, v in gains.items()})
                value = float(np.quantile(rmse, t["quantile"]))
                opt.tell(trial, value)
                trials.append((trial.number, gains, value))
                if progress:
                    print(f"trial {trial.number:3d}: p{100 * t['quantile']:g} RMSE {value:.5f} rad  {gains}", flush=True)
            interrupt.check()
            best = opt.best_trial
            gains = {k: best.params[k] for k in t["gains"]}
            override = {f"{name}.{k}": v for k, v in gains.items()}
            holdout = _rmse(client, shared, held_out, override)
            baseline = _rmse(client, shared, held_out, {})
        finally:
            if own:
                close_local_client(client)
    q = t["quantile"]
    res = TuneResult(name, gains, best.value, float(np.quantile(holdout, q)), float(np.quantile(baseline, q)), q,
                     trials, failed=int(np.sum(holdout > study.fail_rmse)),
                     baseline_failed=int(np.sum(baseline > study.fail_rmse)))
    res.path = _write(out, study, res)
    return res


def _write(out: Path, study: Study, res: TuneResult) -> Path:
    q = f"p{100 * res.quantile:g}"
    # the spec's constant gains the rig also reads (e.g. preset) go with the tuned ones
    fixed = {p.key: p.value for p in study.parameters if p.group == res.controller
             and p.key in RIG_GAIN_KEYS[res.controller] and not isinstance(p.value, D.Distribution)}
    path = write_gains(out / "gains.toml", res.controller, {**fixed, **res.gains}, comments=[
        f"softgrip tune {study.source}: {len(res.trials)} trials, {q} of the RMSE over {study.tune['runs']} runs",
        f"{q} RMSE: {res.objective:.5f} rad while tuning; held-out runs: {res.holdout:.5f} rad "
        f"(the spec's gains: {res.baseline_holdout:.5f} rad)",
        f"held-out runs with RMSE > {study.fail_rmse:g} rad: {res.failed} of {study.tune['runs']} "
        f"(the spec's gains: {res.baseline_failed}); a quantile hides the tail beyond it: sweep before use",
        "Paste over the [controller] tables of a rig.toml, or softgrip.study.controller_from_gains(path, finger).",
    ])
    lines = ["trial," + ",".join(res.gains) + f",{q}_rmse"]
    lines += [f"{n}," + ",".join(repr(g[k]) for k in res.gains) + f",{v!r}" for n, g, v in res.trials]
    (out / "trials.csv").write_text("\n".join(lines) + "\n")
    return path
