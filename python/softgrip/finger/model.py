"""The PCC finger model (thesis chapter 4) as a Python object."""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _core

# Thesis Table 3.2: segment 1 (upper, at the base), segment 2 (lower, at the tip).
#: The thesis finger (Table 3.2): lengths [m], masses [kg], stiffness [N m/rad], damping
#: [N m s/rad], alpha [N m/bar], gravity [m/s^2] in the base frame (the fingers hang down: y
#: is down). Defined once, in C++ (FingerModelT::thesis()).
THESIS_PARAMETERS: dict[str, Any] = _core.thesis_parameters()

_FIELDS = ("lengths", "masses", "stiffness", "damping", "alpha", "gravity")


class Finger(_core.Finger):
    """An n-segment piecewise-constant-curvature finger (Della Santina's augmented model).

    Parameters
    ----------
    lengths, masses, stiffness, damping, alpha : array_like, shape (n,)
        Segment lengths [m], masses [kg], stiffness K [N m/rad], damping D [N m s/rad] and
        pressure-to-torque gains alpha [N m/bar].
    gravity : array_like, shape (2,)
        Gravity in the finger base frame [m/s^2]; y points along the unbent finger.

    Raises
    ------
    ValueError
        On a wrong shape, a non-finite value or a non-physical parameter (the message names it).

    Examples
    --------
    >>> import numpy as np, softgrip
    >>> f = softgrip.Finger.thesis()
    >>> f.n
    2
    >>> np.round(f.tip([0.0, 0.0]), 3)
    array([0.   , 0.144])
    """

    @classmethod
    def thesis(cls) -> "Finger":
        """The thesis finger, Table 3.2."""
        return cls(**THESIS_PARAMETERS)

    def to_dict(self) -> dict[str, list[float]]:
        """Parameters as plain lists (SI units, pressure in bar), for JSON/TOML."""
        return {k: np.asarray(getattr(self, k), dtype=float).tolist() for k in _FIELDS}

    @classmethod
    def from_dict(cls, params: dict[str, Any]) -> "Finger":
        """Inverse of :meth:`to_dict`; unknown keys are refused with their name."""
        unknown = set(params) - set(_FIELDS)
        if unknown:
            raise ValueError(f"Finger parameters: unknown key(s) {sorted(unknown)}; expected {list(_FIELDS)}")
        missing = set(_FIELDS[:-1]) - set(params)
        if missing:
            raise ValueError(f"Finger parameters: missing key(s) {sorted(missing)}")
        return cls(**params)

    def replace(self, **changes: Any) -> "Finger":
        """A copy with some parameters changed, e.g. ``f.replace(stiffness=[0.1, 0.1])``."""
        params = self.to_dict()
        params.update(changes)
        return type(self).from_dict(params)

    def __repr__(self) -> str:
        d = self.to_dict()
        inner = ", ".join(f"{k}={v}" for k, v in d.items())
        return f"Finger({inner})"

    def __reduce__(self):
        return (type(self).from_dict, (self.to_dict(),))
