"""The distributions a study spec draws its inputs from (docs/sweep.md, "Distributions").

A spec value is a constant (number, string, bool or list) or an inline table with exactly one
distribution key: ``{ uniform = [lo, hi] }``, ``{ normal = [mean, std] }``,
``{ loguniform = [lo, hi] }``, ``{ choice = [a, b, ...] }`` (drawn with equal probability) or
``{ grid = [a, b, ...] }`` (every value, in turn: the study's cells). ``per_segment = false``
draws one value for every segment of a per-segment parameter (default: one per segment).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

__all__ = ["Distribution", "Uniform", "Normal", "LogUniform", "Choice", "Grid", "KINDS", "parse"]


@dataclass(frozen=True)
class Distribution:
    per_segment: bool = True

    def draw(self, rng: np.random.Generator, size: int):
        raise NotImplementedError


@dataclass(frozen=True)
class Uniform(Distribution):
    low: float = 0.0
    high: float = 1.0

    def draw(self, rng, size):
        return rng.uniform(self.low, self.high, size)


@dataclass(frozen=True)
class Normal(Distribution):
    mean: float = 0.0
    std: float = 1.0

    def draw(self, rng, size):
        return rng.normal(self.mean, self.std, size)


@dataclass(frozen=True)
class LogUniform(Distribution):
    low: float = 1.0
    high: float = 10.0

    def draw(self, rng, size):
        return np.exp(rng.uniform(math.log(self.low), math.log(self.high), size))


@dataclass(frozen=True)
class Choice(Distribution):
    values: tuple = ()

    def draw(self, rng, size):
        return [self.values[int(i)] for i in rng.integers(0, len(self.values), size)]


@dataclass(frozen=True)
class Grid(Distribution):
    """Not drawn: the study enumerates every combination of its grids (``cell`` of a run)."""
    values: tuple = ()


KINDS = ("uniform", "normal", "loguniform", "choice", "grid")


def _pair(kind: str, v: Any) -> tuple[float, float]:
    if (not isinstance(v, list) or len(v) != 2
            or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v)):
        raise ValueError(f"{kind}: expected two numbers [a, b], got {v!r}")
    a, b = float(v[0]), float(v[1])
    if not (math.isfinite(a) and math.isfinite(b)):
        raise ValueError(f"{kind}: expected finite numbers, got {v!r}")
    return a, b


def _values(kind: str, v: Any) -> tuple:
    if not isinstance(v, list) or not v:
        raise ValueError(f"{kind}: expected a non-empty list of values, got {v!r}")
    return tuple(v)


def parse(table: dict) -> Distribution:
    """A distribution from its inline table; ValueError names what is wrong."""
    keys = set(table) - {"per_segment"}
    kinds = keys & set(KINDS)
    if len(kinds) != 1 or keys - kinds:
        extra = sorted(keys - set(KINDS))
        what = f"unknown key(s) {extra}" if extra else f"{len(kinds)} distribution keys"
        raise ValueError(f"{what}; a distribution is one of {list(KINDS)} (and optionally per_segment)")
    per = table.get("per_segment", True)
    if not isinstance(per, bool):
        raise ValueError(f"per_segment: expected true or false, got {per!r}")
    (kind,) = kinds
    v = table[kind]
    if kind in ("uniform", "loguniform"):
        lo, hi = _pair(kind, v)
        if not lo <= hi:
            raise ValueError(f"{kind}: low {lo} > high {hi}")
        if kind == "loguniform" and lo <= 0:
            raise ValueError(f"loguniform: bounds must be > 0, got {v!r}")
        cls = Uniform if kind == "uniform" else LogUniform
        return cls(per_segment=per, low=lo, high=hi)
    if kind == "normal":
        mean, std = _pair(kind, v)
        if std < 0:
            raise ValueError(f"normal: std {std} < 0")
        return Normal(per_segment=per, mean=mean, std=std)
    cls = Choice if kind == "choice" else Grid
    return cls(per_segment=per if kind == "choice" else False, values=_values(kind, v))


def grid_cells(grids: Sequence[Grid]) -> int:
    return int(np.prod([len(g.values) for g in grids])) if grids else 1
