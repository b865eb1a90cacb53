# netduinoplus2: QEMU's model of an STM32F405RG (Cortex-M4F). Read by
# mk/mcu.mk, which sets BOARD_DIR.
#
# Two images from this folder: the one for QEMU (BOARD_SRCS, BOARD_LD:
# the parameter slots in RAM, qemu.c, link-qemu.ld), which `make
# firmware`, `make size` and `make pil` run, and the one for the real
# part (BOARD_CHIP_SRCS, BOARD_CHIP_LD: the flash driver and its slots in
# sectors 10 and 11, flash.c, chip.c, link.ld), which `make flash`
# programs.
BOARD_CPU   := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
ND2_COMMON  := $(addprefix $(BOARD_DIR)/,board.c iwdg.c rcc.c tick.c uart.c) \
               hal/mcu/cortex-m4/startup.S
BOARD_SRCS  := $(ND2_COMMON) $(BOARD_DIR)/qemu.c
BOARD_LD    := $(BOARD_DIR)/link-qemu.ld
BOARD_CHIP_SRCS := $(ND2_COMMON) $(BOARD_DIR)/chip.c $(BOARD_DIR)/flash.c
BOARD_CHIP_LD   := $(BOARD_DIR)/link.ld
BOARD_LDFLAGS := -L$(BOARD_DIR)
# Running an image: QEMU loads the ELF into its flash; the first -serial
# is USART1.
BOARD_QEMU  := qemu-system-arm -machine netduinoplus2 -nographic -monitor none
# The bridge's messages on the UART (no Ethernet controller here).
BOARD_PIL_LINK := uart
# The interrupt handlers the stack analysis adds on top of the deepest path.
BOARD_IRQ_HANDLERS := SysTick_Handler USART1_IRQHandler
# The chip's budgets (bytes): flash below the parameter sectors, SRAM and
# CCM; the stack reserved (sections.ld) is in CCM.
BOARD_TEXT_MAX := 786432
BOARD_RAM_MAX  := 196608
BOARD_STACK_MAX := 2048
BOARD_WHOLE_STACK_MAX := 2048
BOARD_MEM_BUDGETS := --mem SRAM=131072:.params_ram+.data+.bss --mem CCM=65536:.stack+.noinit
BOARD_REPORT_HZ := 168000000
# make flash: OpenOCD 0.12 and an ST-Link.
BOARD_FLASH = openocd -f interface/stlink.cfg -f target/stm32f4x.cfg \
	-c "program $(1) verify reset exit"
