# The Cortex-M4F image of the firmware (hal/mcu + firmware/), its budgets,
# and the QEMU test images that prove host and MCU compute the same bits.
#
#   make firmware   build/mcu/it2nav.elf, .bin, .map (fails past a budget)
#   make size       text/data/bss, static and measured stack, instructions
#                   per control step
#   make test       also runs the MCU tests appended to TESTS below
#
# BOARD picks hal/mcu/boards/<BOARD>/ (startup, linker script, drivers).

BOARD     ?= mps2-an386
BOARD_DIR := hal/mcu/boards/$(BOARD)
include $(BOARD_DIR)/board.mk

MCU       := $(BUILD)/mcu
MCU_CC    := arm-none-eabi-gcc
MCU_AR    := arm-none-eabi-ar
MCU_OBJCOPY := arm-none-eabi-objcopy

# Budgets (bytes): flash text, static RAM (data + bss), control-step stack.
MCU_TEXT_MAX  := 24576
MCU_RAM_MAX   := 4096
MCU_STACK_MAX := 1024

# IT2FNN-Q alone; 81 rules, so the KM index is one byte.
MCU_DEFS    := -DIT2_WITH_BASELINES=0 -DKM_MAX_RULES=128
MCU_INC     := $(FW_INC) -Ihal/mcu -I$(BOARD_DIR)
MCU_CFLAGS  := $(FW_STD) $(BOARD_CPU) $(MCU_DEFS) $(MCU_INC) \
               -ffunction-sections -fdata-sections -fstack-usage -fcallgraph-info=su
MCU_LDFLAGS := $(BOARD_CPU) -T$(BOARD_LD) -nostartfiles --specs=nano.specs \
               -Wl,--gc-sections -Wl,--no-warn-rwx-segments
MCU_LDLIBS  := -lc -lgcc

MCU_FW_OBJS   := $(FW_SRCS:%.c=$(MCU)/obj/%.o)
MCU_FW_LIB    := $(MCU)/libit2fw.a
MCU_HAL_SRCS  := $(filter-out hal/mcu/main.c,$(sort $(wildcard hal/mcu/*.c)))
MCU_HAL_OBJS  := $(MCU_HAL_SRCS:%.c=$(MCU)/obj/%.o)
MCU_BOARD_OBJS := $(patsubst %,$(MCU)/obj/%.o,$(basename $(BOARD_SRCS)))
MCU_BASE_OBJS := $(MCU_BOARD_OBJS) $(MCU_HAL_OBJS)
MCU_MAIN_OBJ  := $(MCU)/obj/hal/mcu/main.o
MCU_ELF       := $(MCU)/it2nav.elf

# Every .ci (call graph with frame sizes) of the firmware image.
MCU_IMAGE_OBJS := $(MCU_MAIN_OBJ) $(MCU_BASE_OBJS) $(MCU_FW_OBJS)

.PHONY: firmware size mcu-deps

mcu-deps:
	@tools/deps.sh mcu

firmware: mcu-deps ## build the Cortex-M4F image build/mcu/it2nav.elf (.bin, .map); fails past a budget
	@$(MAKE) --no-print-directory $(MCU)/it2nav.bin $(MCU)/budget.ok

$(MCU)/obj/firmware/%.o: firmware/%.c | mcu-deps
	@mkdir -p $(@D)
	$(MCU_CC) $(MCU_CFLAGS) $(FW_WARN) -MMD -MP -c $< -o $@

$(MCU)/obj/hal/mcu/%.o: hal/mcu/%.c | mcu-deps
	@mkdir -p $(@D)
	$(MCU_CC) $(MCU_CFLAGS) $(FW_WARN) -MMD -MP -c $< -o $@

$(MCU)/obj/$(BOARD_DIR)/%.o: $(BOARD_DIR)/%.S | mcu-deps
	@mkdir -p $(@D)
	$(MCU_CC) $(BOARD_CPU) -c $< -o $@

$(MCU_FW_LIB): $(MCU_FW_OBJS)
	@mkdir -p $(@D)
	rm -f $@ && $(MCU_AR) rcs $@ $^

$(MCU_ELF): $(MCU_MAIN_OBJ) $(MCU_BASE_OBJS) $(MCU_FW_LIB) $(BOARD_LD)
	$(MCU_CC) $(MCU_LDFLAGS) -Wl,-Map=$(MCU)/it2nav.map $(MCU_MAIN_OBJ) \
	  $(MCU_BASE_OBJS) $(MCU_FW_LIB) $(MCU_LDLIBS) -o $@

$(MCU)/%.bin: $(MCU)/%.elf
	$(MCU_OBJCOPY) -O binary $< $@

# Where the image's indirect calls go: the agent through it2_model, the
# frame encoder through its putc.
MCU_INDIRECT := it2_agent_step=model_forward+model_update \
	it2_agent_end=model_forward+model_update mcu_tx_frame=board_uart_putc
MCU_SIZE = tools/mcu-size --elf $(MCU_ELF) --ci-dir $(MCU)/obj \
	  --indirect $(subst $(mcu_space),$(mcu_comma),$(strip $(MCU_INDIRECT))) \
	  --text-max $(MCU_TEXT_MAX) --ram-max $(MCU_RAM_MAX) --stack-max $(MCU_STACK_MAX)
mcu_comma := ,
mcu_empty :=
mcu_space := $(mcu_empty) $(mcu_empty)

$(MCU)/budget.ok: $(MCU_ELF) tools/mcu-size
	@$(MCU_SIZE) --quiet
	@touch $@

# ---- host-side tests of hal/mcu (protocol, parameter slots, lockstep) ----

MCU_HOST       := $(HOST)/mcu
MCU_HOST_CFLAGS := $(HOST_CFLAGS) -Ihal/mcu -Itests/mcu
MCU_HOST_SRCS  := hal/mcu/mcu_proto.c hal/mcu/mcu_params.c hal/mcu/hal_mcu.c \
                  tests/mcu/mcu_fake_board.c
MCU_HOST_OBJS  := $(MCU_HOST_SRCS:%.c=$(MCU_HOST)/obj/%.o)

$(MCU_HOST)/obj/hal/mcu/%.o: hal/mcu/%.c
	@mkdir -p $(@D)
	$(CC) $(MCU_HOST_CFLAGS) $(FW_WARN) -MMD -MP -c $< -o $@

$(MCU_HOST)/obj/tests/mcu/%.o: tests/mcu/%.c
	@mkdir -p $(@D)
	$(CC) $(TEST_CFLAGS) -Ihal/mcu -Itests/mcu -MMD -MP -c $< -o $@

$(MCU_HOST)/test_mcu_hal: $(MCU_HOST)/obj/tests/mcu/test_mcu_hal.o $(MCU_HOST_OBJS) $(FW_LIB)
	$(CC) $^ -o $@ -lcmocka

TESTS += $(MCU_HOST)/test_mcu_hal
