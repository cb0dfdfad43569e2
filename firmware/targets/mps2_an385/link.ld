/* ARM MPS2 with AN385 (Cortex-M3): code in the 4 MiB ZBT SSRAM1 at 0 (QEMU loads it there),
 * data in SSRAM2 at 0x20000000. The firmware uses a few KiB of either (docs/benchmarks.md). */
MEMORY
{
  FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 4M
  RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 4M
}
INCLUDE link_common.ld
