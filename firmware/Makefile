# The board firmware, cross-compiled for the Cortex-M machines QEMU emulates:
#   make -C firmware                 # every target into firmware/build/<target>/softgrip-fw.elf
#   make -C firmware BUILD=/tmp/fw TARGETS=mps2_an385 SG_FW_CHANNELS=16
#   make -C firmware BUILD=/tmp/fw SG_FW_COMMAND_TIMEOUT_MS=60000   # a board whose watchdog waits 60 s
# Needs arm-none-eabi-gcc and newlib (Debian: gcc-arm-none-eabi libnewlib-arm-none-eabi).
# Separate from the CMake build on purpose: the host build never needs the cross toolchain.
CROSS ?= arm-none-eabi-
CC := $(CROSS)gcc
SIZE := $(CROSS)size
BUILD ?= build
TARGETS ?= mps2_an385 lm3s6965evb
SG_FW_CHANNELS ?= 6
SG_FW_COMMAND_TIMEOUT_MS ?= 50
CPU_mps2_an385 := cortex-m3
CPU_lm3s6965evb := cortex-m3
HZ_mps2_an385 := 25000000
HZ_lm3s6965evb := 12000000

CORE := core/sg_cobs.c core/sg_crc32.c core/sg_codec.c core/sg_board.c
COMMON := targets/main.c targets/cortex_m/startup.c targets/qemu/plant.c
CFLAGS := -std=c11 -Os -g -Wall -Wextra -Wpedantic -Werror -ffunction-sections -fdata-sections \
          -ffreestanding -Icore -DSG_FW_CHANNELS=$(SG_FW_CHANNELS) \
          -DSG_FW_COMMAND_TIMEOUT_MS=$(SG_FW_COMMAND_TIMEOUT_MS)
LDFLAGS := -nostartfiles --specs=nano.specs --specs=nosys.specs -Wl,--gc-sections \
           -Ltargets/cortex_m

all: $(foreach t,$(TARGETS),$(BUILD)/$(t)/softgrip-fw.elf)
# The instruction-count benchmark (bench/bench_main.c in place of targets/main.c).
bench: $(foreach t,$(TARGETS),$(BUILD)/$(t)/softgrip-fw-bench.elf)

$(BUILD)/%/softgrip-fw.elf: $(CORE) $(COMMON) targets/%/hal.c targets/%/link.ld core/*.h targets/cortex_m/*.h \
                            targets/qemu/plant.h targets/cortex_m/link_common.ld
	@mkdir -p $(dir $@)
	$(CC) -mcpu=$(CPU_$*) -mthumb $(CFLAGS) $(CORE) $(COMMON) targets/$*/hal.c \
	  -Ttargets/$*/link.ld $(LDFLAGS) -Wl,-Map=$(basename $@).map -o $@
	$(SIZE) $@

$(BUILD)/%/softgrip-fw-bench.elf: $(CORE) bench/bench_main.c targets/cortex_m/startup.c targets/qemu/plant.c \
                                  targets/%/hal.c targets/%/link.ld core/*.h targets/cortex_m/*.h
	@mkdir -p $(dir $@)
	$(CC) -mcpu=$(CPU_$*) -mthumb $(CFLAGS) -DSG_BENCH_CPU_HZ=$(HZ_$*)u $(CORE) bench/bench_main.c \
	  targets/cortex_m/startup.c targets/qemu/plant.c targets/$*/hal.c -Ttargets/$*/link.ld $(LDFLAGS) -o $@

clean:
	rm -rf $(BUILD)

.PHONY: all bench clean
