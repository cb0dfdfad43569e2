"""Console entry points ``softgrip-rig`` and ``softgrip-virtual-rig``.

The executables are C++ (``apps/``) and installed into ``softgrip/bin`` by every wheel (toml++,
which they need, is vendored); these shims put them on the PATH of the environment that
installed softgrip and replace themselves with the real process (signals, exit codes and
timing are the executable's own).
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
    _exec("softgrip-rig")


def virtual_rig_main() -> None:
    _exec("softgrip-virtual-rig")
