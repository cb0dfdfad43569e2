"""Subcommands of ``softgrip`` that live in their own modules (see softgrip.cli), and the
argument types they share."""

from __future__ import annotations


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
