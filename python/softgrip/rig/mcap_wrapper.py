"""``softgrip-rig ... --mcap OUT.mcap`` (docs/views.md, docs/rig.md): the run's record as MCAP too.

softgrip-rig's log thread writes the record as CSV; MCAP is made from that file after the run,
by this process, never by the rig: the ``softgrip-rig`` entry point runs the executable as its
child (instead of replacing itself with it), waits for it to exit - the control thread has
stopped and the chambers are vented by then - and converts the CSV with
:func:`softgrip.rig.mcap_log.write_mcap`. The record goes where ``--log`` says; without ``--log``
to ``OUT.csv`` beside the MCAP. SIGINT and SIGTERM sent to this process are passed to the rig,
which ends its run as it does for its own (exit 0), and the conversion follows.

Exit status: the rig's; when the rig ended normally but the MCAP could not be written,
:data:`EXIT_MCAP_FAILED` (the CSV is kept).
"""

from __future__ import annotations

import signal
import subprocess
import sys
from pathlib import Path
from typing import Optional, Sequence

__all__ = ["split_mcap", "run_with_mcap", "EXIT_MCAP_FAILED"]

#: The run ended but its MCAP could not be written (after softgrip-rig's own codes 0..10).
EXIT_MCAP_FAILED = 11


def split_mcap(args: Sequence[str]) -> tuple[Optional[str], list[str]]:
    """(the --mcap path or None, the other arguments); ``--mcap PATH`` or ``--mcap=PATH``.
    @raise ValueError when --mcap has no path or is given twice."""
    path, rest, i = None, [], 0
    while i < len(args):
        a = args[i]
        if a == "--mcap" or a.startswith("--mcap="):
            if path is not None:
                raise ValueError("--mcap given twice")
            if a == "--mcap":
                if i + 1 >= len(args) or args[i + 1].startswith("--"):
                    raise ValueError("--mcap needs a path (OUT.mcap)")
                path, i = args[i + 1], i + 2
            else:
                path, i = a.split("=", 1)[1], i + 1
            if not path:
                raise ValueError("--mcap needs a path (OUT.mcap)")
            continue
        rest.append(a)
        i += 1
    return path, rest


def _log_path(args: list[str], mcap: str) -> tuple[str, list[str]]:
    """The CSV the rig writes: its --log, else OUT.csv beside the MCAP (added to the arguments)."""
    for i, a in enumerate(args):
        if a == "--log" and i + 1 < len(args):
            return args[i + 1], args
    csv = str(Path(mcap).with_suffix(".csv"))
    return csv, [*args, "--log", csv]


def _run_child(exe: Path, args: list[str]) -> int:
    """The rig as a child process; SIGINT/SIGTERM to this process are passed on to it (a
    terminal's Ctrl-C reaches both: the rig's handler takes a second one as the first)."""
    child = subprocess.Popen([str(exe), *args])

    def forward(signum, _frame):
        if child.poll() is None:
            child.send_signal(signum)

    old = {s: signal.signal(s, forward) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        return child.wait()
    finally:
        for s, handler in old.items():
            signal.signal(s, handler)


def run_with_mcap(exe: Path, args: Sequence[str]) -> int:
    """Run ``exe`` with ``args`` (which hold --mcap), then write its record as MCAP."""
    try:
        mcap, rest = split_mcap(args)
    except ValueError as exc:
        print(f"softgrip-rig: bad argument: {exc}", file=sys.stderr)
        return 2  # softgrip-rig's ConfigError
    if Path(mcap).suffix.lower() != ".mcap":
        print(f"softgrip-rig: bad argument: --mcap {mcap}: expected a .mcap path", file=sys.stderr)
        return 2
    csv, rest = _log_path(rest, mcap)
    code = _run_child(exe, rest)
    if not Path(csv).is_file():
        print(f"softgrip-rig: --mcap: the run wrote no log ({csv}); no MCAP", file=sys.stderr)
        return code or EXIT_MCAP_FAILED
    try:
        from .dataframe import read_record
        from .mcap_log import write_mcap

        rec = read_record(csv)
        write_mcap(rec, mcap)
    except (RuntimeError, ValueError, OSError) as exc:  # mcap missing, a log that is not a record
        print(f"softgrip-rig: --mcap {mcap}: {exc} (the CSV log {csv} is kept)", file=sys.stderr)
        return code or EXIT_MCAP_FAILED
    print(f"softgrip-rig: {mcap}: the record of {csv} as MCAP ({len(rec)} periods)", flush=True)
    return code
