"""The ``softgrip`` command line: the table of its subcommands and the parser built from it.

Each subcommand lives in its module under ``softgrip/commands/`` with ``register(subparsers)``,
which adds its parser and sets ``func`` (a callable ``args -> exit code``) as the parser
default; a new subcommand is its module and one line of :data:`COMMANDS`.

Errors the user can fix (bad files, bad options) print one line ``softgrip <cmd>: error: ...``
and exit with status 2; nothing is written to ``--out`` then.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from typing import Optional, Sequence

__all__ = ["main", "build_parser", "COMMANDS"]

#: subcommand -> the module that adds its parser (``register(subparsers)``), in the help
#: text's order; a module that adds several (sweep, tune) is named by each.
COMMANDS: dict[str, str] = {
    "identify": "softgrip.commands.identify",
    "validate": "softgrip.commands.validate",
    "rig-sim": "softgrip.commands.rig_sim",
    "reproduce": "softgrip.commands.reproduce",
    "calibrate": "softgrip.commands.calibrate",
    "convert": "softgrip.commands.convert",
    "doctor": "softgrip.commands.doctor",
    "grasp": "softgrip.commands.grasp",
    "identify-compliance": "softgrip.commands.identify_compliance",
    "record": "softgrip.commands.record",
    "sweep": "softgrip.commands.sweep",
    "tune": "softgrip.commands.sweep",
    "track": "softgrip.commands.track",
    "view": "softgrip.commands.view",
    "workspace": "softgrip.commands.workspace",
}


def build_parser() -> argparse.ArgumentParser:
    from . import __version__

    parser = argparse.ArgumentParser(
        prog="softgrip", description="Soft gripper modelling, identification, simulation and "
                                     "control (thesis reproduction: softgrip reproduce).")
    parser.add_argument("--version", action="version", version=f"softgrip {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in dict.fromkeys(COMMANDS.values()):
        importlib.import_module(name).register(sub)
    return parser


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    from .commands import UserError
    from .rig.log import RigLogError

    try:
        return int(args.func(args) or 0)
    except (UserError, RigLogError, ValueError, KeyError, OSError) as exc:
        msg = exc.args[0] if isinstance(exc, KeyError) and exc.args else exc
        print(f"softgrip {args.command}: error: {msg}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # Ctrl-C: one line and the shell's 128 + SIGINT, no traceback
        print(f"softgrip {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # python -m softgrip.cli
    sys.exit(main())
