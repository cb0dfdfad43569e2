"""The inputs of one run of a study: drawn from the study seed and the run's index alone.

Nothing here depends on which process, thread or machine runs it, or on what ran before:
that is what makes a study's table the same on one core or a cluster.
"""

from __future__ import annotations

from typing import Any, Optional

import numpy as np

from . import distributions as D
from .spec_tables import Parameter, Study

__all__ = ["draw_inputs", "flat_inputs", "N_SEGMENTS"]

N_SEGMENTS = 2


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
    parameters) plus a noise seed ``<rig>.seed`` per table of ``study.rigs`` (``rig.seed``; a grasp
    study: ``rig1.seed``, ``rig2.seed``). Draws happen in the spec's order from the run's own
    stream; ``override`` (column -> value, e.g. a tuning trial's gains) replaces values
    after drawing, so the other draws do not move."""
    if not 0 <= index < study.total_runs:
        raise IndexError(f"run {index}: the study has {study.total_runs} runs")
    rng = _rng(study, index)
    grid = _grid_values(study, index)
    values: dict[str, Any] = {}
    for p in study.parameters:
        values[p.column] = _value(p, rng, grid)
    for rig in study.rigs:  # one rig (noise) seed per plant finger, from the run's stream
        values[f"{rig}.seed"] = int(rng.integers(0, 2 ** 31 - 1))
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


def flat_inputs(values: dict) -> dict[str, Any]:
    """Per-segment inputs as ``column_1, column_2``: one scalar per table cell."""
    out = {}
    for k, v in values.items():
        if isinstance(v, (list, tuple)):
            out.update({f"{k}_{i + 1}": x for i, x in enumerate(v)})
        else:
            out[k] = v
    return out
