#!/usr/bin/env python3
"""Flash and RAM of the board firmware per target (arm-none-eabi-size of the ELF) and the
instructions one board period costs (decode one ValveCommand, apply it, sample, encode and
send one SensorFrame), counted by QEMU with -icount shift=0: one virtual nanosecond per guest
instruction, read on SysTick (firmware/bench/bench_main.c). Needs arm-none-eabi-gcc and
qemu-system-arm.

    python bench/firmware_bench.py
"""
from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
MACHINES = {"mps2_an385": "mps2-an385", "lm3s6965evb": "lm3s6965evb"}


def sizes(elf: Path) -> tuple[int, int]:
    """(flash, RAM) bytes: text + data in flash, data + bss (stack included) in RAM."""
    out = subprocess.run(["arm-none-eabi-size", str(elf)], check=True, capture_output=True, text=True).stdout
    text, data, bss = (int(x) for x in out.splitlines()[1].split()[:3])
    return text + data, data + bss


def instructions(target: str, elf: Path, console: Path) -> list[str]:
    proc = subprocess.Popen(["qemu-system-arm", "-M", MACHINES[target], "-nographic", "-monitor", "none",
                             "-icount", "shift=0", "-serial", "null", "-serial", f"file:{console}", "-kernel", str(elf)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        while "sgfw bench done" not in (console.read_text() if console.exists() else ""):
            if time.monotonic() > deadline:
                sys.exit(f"{target}: the benchmark did not finish")
            time.sleep(0.1)
    finally:
        proc.kill()
        proc.wait()
    return [x for x in console.read_text().splitlines() if x.startswith("sgfw bench target=")]


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        subprocess.run(["make", "-s", "-C", str(REPO / "firmware"), f"BUILD={out}", "all", "bench"],
                       check=True, capture_output=True)
        print("| target | flash [B] | RAM [B] (incl. 4 KiB stack) |")
        print("|---|---|---|")
        for t in MACHINES:
            flash, ram = sizes(out / t / "softgrip-fw.elf")
            print(f"| {MACHINES[t]} | {flash} | {ram} |")
        print()
        print("| target | channels | instructions per board period (QEMU -icount, measured) |")
        print("|---|---|---|")
        for t in MACHINES:
            for line in instructions(t, out / t / "softgrip-fw-bench.elf", out / f"{t}.txt"):
                f = dict(w.split("=", 1) for w in line.split()[2:])
                print(f"| {f['target']} | {f['channels']} | {f['instructions_per_period']} |")


if __name__ == "__main__":
    main()
