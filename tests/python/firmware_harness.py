"""The board firmware in QEMU for the end-to-end tests (tests/python/test_firmware_qemu.py):
builds the ELFs with firmware/Makefile, boots one in qemu-system-arm with the protocol UART
on a pty and the console UART in a file, and proves that the pty's other end is that QEMU
process running that ELF. Every QEMU process is killed on the way out."""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import threading
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
FIRMWARE = REPO / "firmware"
#: make target folder -> QEMU machine
MACHINES = {"mps2_an385": "mps2-an385", "lm3s6965evb": "lm3s6965evb"}
TOOLS = ("arm-none-eabi-gcc", "make", "qemu-system-arm")


def missing_tools() -> list[str]:
    return [t for t in TOOLS if shutil.which(t) is None]


def build_firmware(out: Path, **make_vars: str) -> dict[str, Path]:
    """Cross-compiles every target into out/<target>/softgrip-fw.elf (make_vars: the Makefile's
    SG_FW_* settings, e.g. SG_FW_COMMAND_TIMEOUT_MS="60000")."""
    settings = [f"{k}={v}" for k, v in make_vars.items()]
    subprocess.run(["make", "-s", "-C", str(FIRMWARE), f"BUILD={out}", *settings], check=True, capture_output=True,
                   text=True)
    return {t: out / t / "softgrip-fw.elf" for t in MACHINES}


class Qemu:
    """qemu-system-arm running one firmware ELF; `pty` is the protocol UART's device."""

    def __init__(self, target: str, elf: Path, console: Path):
        self.machine, self.elf, self.console = MACHINES[target], elf, console
        self.proc: subprocess.Popen | None = None
        self.pty = ""
        self.output: list[str] = []

    def __enter__(self) -> "Qemu":
        self.console.unlink(missing_ok=True)
        self.proc = subprocess.Popen(
            ["qemu-system-arm", "-M", self.machine, "-nographic", "-monitor", "none",
             "-serial", "pty", "-serial", f"file:{self.console}", "-kernel", str(self.elf)],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        line = self.proc.stdout.readline()  # "char device redirected to /dev/pts/N (label serial0)"
        m = re.search(r"(/dev/pts/\d+) \(label serial0\)", line)
        if m is None:
            self.__exit__()
            raise RuntimeError(f"qemu-system-arm did not open a pty: {line!r}")
        self.pty = m.group(1)
        threading.Thread(target=lambda: self.output.extend(self.proc.stdout), daemon=True).start()
        self.wait_console("sgfw boot ")
        return self

    def __exit__(self, *exc) -> None:
        if self.proc is not None and self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()

    def console_lines(self) -> list[str]:
        """The complete lines so far (QEMU may be half way through writing the last one)."""
        text = self.console.read_text() if self.console.exists() else ""
        return text[: text.rfind("\n") + 1].splitlines()

    def wait_console(self, prefix: str, count: int = 1, limit_s: float = 20.0) -> list[str]:
        """The console lines starting with `prefix`, once there are `count` of them. The limit
        only ends a wait for a board that never answers; nothing is judged by it."""
        deadline = time.monotonic() + limit_s
        while True:
            lines = [x for x in self.console_lines() if x.startswith(prefix)]
            if len(lines) >= count:
                return lines
            if self.proc.poll() is not None or time.monotonic() > deadline:
                raise AssertionError(f"no {count} x '{prefix}' on the console: {self.console_lines()}")
            time.sleep(0.02)

    def holds_pty_master(self) -> bool:
        """Whether this process holds the master (/dev/ptmx) of self.pty: read from the
        kernel's fd table, not from anything the process says."""
        index = int(self.pty.rsplit("/", 1)[1])
        fds = Path(f"/proc/{self.proc.pid}/fd")
        for fd in fds.iterdir():
            try:
                target = os.readlink(fd)
            except OSError:
                continue
            if target in ("/dev/ptmx", "/dev/pts/ptmx"):
                info = (Path(f"/proc/{self.proc.pid}/fdinfo") / fd.name).read_text()
                m = re.search(r"tty-index:\s*(\d+)", info)
                if m and int(m.group(1)) == index:
                    return True
        return False

    def runs_the_elf(self) -> bool:
        exe = os.path.basename(os.readlink(f"/proc/{self.proc.pid}/exe"))
        argv = Path(f"/proc/{self.proc.pid}/cmdline").read_bytes().split(b"\0")
        return exe.startswith("qemu-system-arm") and str(self.elf).encode() in argv


def parse_event(line: str) -> dict[str, str]:
    """'sgfw hello target=x tick=3 ...' -> {'event': 'hello', 'target': 'x', 'tick': '3', ...}"""
    words = line.split()
    return {"event": words[1], **dict(w.split("=", 1) for w in words[2:])}
