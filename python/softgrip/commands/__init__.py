"""The subcommands of ``softgrip``, one module each (the table is :data:`softgrip.cli.COMMANDS`),
and what they share: the error a user can fix, the argument types and the finger a
``--params`` file names."""

from __future__ import annotations


def finger_from_params(path, require_dynamics: bool = True):
    """(finger, where it came from): the finger of a parameter JSON (``softgrip identify --out``;
    with ``require_dynamics=False`` its lengths and masses suffice) or, without a path, the
    thesis finger."""
    from ..finger.identification import load_parameters
    from ..finger.model import Finger

    if path:
        return load_parameters(path, require_dynamics=require_dynamics)[0], str(path)
    return Finger.thesis(), "thesis Table 3.2"


def positive(what: str):
    """An argparse type: a finite number > 0; the error names ``what``."""
    import argparse
    import math

    def parse(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        if not (math.isfinite(v) and v > 0):
            raise argparse.ArgumentTypeError(f"{text}: {what} must be > 0")
        return v

    return parse


class UserError(Exception):
    """An error the user can fix; printed without a traceback."""


def bounded(kind, lo, hi, unit, flag):
    """An argparse type: a ``kind`` in [lo, hi] ``unit``; the error says which bound."""
    import argparse

    def parse(text):
        try:
            v = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a{'n integer' if kind is int else ' number'}") from None
        if not (lo <= v <= hi):
            raise argparse.ArgumentTypeError(f"{text} {unit} is outside [{lo}, {hi}]".replace("  ", " "))
        return v

    parse.__name__ = flag
    return parse
