# mps2-an386: Cortex-M4F as QEMU models it. Read by mk/mcu.mk, which sets
# BOARD_DIR. A new board is a new folder with the same variables.
BOARD_CPU   := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
BOARD_SRCS  := $(sort $(wildcard $(BOARD_DIR)/*.c)) hal/mcu/cortex-m4/startup.S
BOARD_LD    := $(BOARD_DIR)/link.ld
# Running an image: the ELF is loaded as the board's code memory.
BOARD_QEMU  := qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic -monitor none
# Clock the instruction counts are converted to, for docs/mcu.md (an
# STM32F407 at full speed); the emulator itself counts instructions.
BOARD_REPORT_HZ := 168000000
