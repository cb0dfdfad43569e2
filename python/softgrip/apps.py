"""Console entry points ``softgrip-rig`` and ``softgrip-virtual-rig``.

The executables are C++ (``apps/``) and installed into ``softgrip/bin`` by every wheel (toml++,
which they need, is vendored); these shims put them on the PATH of the environment that
installed softgrip and replace themselves with the real process (signals, exit codes and
timing are the executable's own). One exception: ``softgrip-rig --mcap OUT.mcap`` keeps this
process as the rig's parent, to convert the run's record to MCAP after the rig exits
(:mod:`softgrip.rig.mcap_wrapper`).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

BIN = Path(__file__).resolve().parent / "bin"


def executable(name: str) -> Path:
    """Path of an installed softgrip executable; SystemExit with the reason if it is absent."""
    path = BIN / name
    if not path.is_file():
        raise SystemExit(
            f"{name}: not installed in {BIN}: this installation of softgrip lacks the rig "
            "executables (every `pip install .` builds them, with the toml++ vendored in "
            "third_party/ where no system copy is found). Reinstall softgrip (pip install .); "
            "`softgrip doctor` says what is missing."
        )
    return path


def _exec(name: str) -> None:
    path = executable(name)
    os.execv(str(path), [str(path), *sys.argv[1:]])


def rig_main() -> None:
    """softgrip-rig; with ``--mcap OUT.mcap`` it runs as this process's child and its record is
    converted to MCAP after it exits (softgrip.rig.mcap_wrapper: never in the rig's process)."""
    args = sys.argv[1:]
    if any(a in ("-h", "--help") for a in args):
        import subprocess

        code = subprocess.call([str(executable("softgrip-rig")), "--help"])
        print(MCAP_HELP)
        raise SystemExit(code)
    if any(a == "--mcap" or a.startswith("--mcap=") for a in args):
        from .rig.mcap_wrapper import run_with_mcap

        raise SystemExit(run_with_mcap(executable("softgrip-rig"), args))
    _exec("softgrip-rig")


MCAP_HELP = ("--mcap OUT.mcap (this entry point, not the executable): after the run, the record (--log, default\n"
             "     OUT.csv) is also written as MCAP for Foxglove, by this process once the rig has exited.")


def virtual_rig_main() -> None:
    _exec("softgrip-virtual-rig")
