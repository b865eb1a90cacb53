# The Cortex-M4F image of the firmware (hal/mcu + firmware/), its budgets,
# and the QEMU test images that prove host and MCU compute the same bits.
#
#   make firmware   build/mcu/it2nav.elf, .bin, .map (fails past a budget)
#   make size       text/data/bss, static and measured stack, instructions
#                   per control step
#   make test-mcu   the MCU tests appended to TESTS_MCU below (QEMU); the
#                   host-side ones of hal/mcu are in TESTS_UNIT
#
# BOARD picks hal/mcu/boards/<BOARD>/ (startup, linker script, drivers);
# its images go to build/mcu (mps2-an386, the default) or
# build/mcu-<BOARD>.

BOARD     ?= mps2-an386
MCU_DEFAULT_BOARD := mps2-an386
BOARD_DIR := hal/mcu/boards/$(BOARD)
include $(BOARD_DIR)/board.mk

MCU       := $(BUILD)/mcu$(if $(filter $(MCU_DEFAULT_BOARD),$(BOARD)),,-$(BOARD))
MCU_CC    := arm-none-eabi-gcc
MCU_AR    := arm-none-eabi-ar
MCU_OBJCOPY := arm-none-eabi-objcopy

# Budgets (bytes): flash text, static RAM (data + bss + noinit), the
# control-step stack, and the whole image's stack (boot, parameters,
# control loop, interrupts: what the linker script reserves). A board
# may give its own (BOARD_TEXT_MAX, ...: a chip's memory).
MCU_TEXT_MAX  := $(or $(BOARD_TEXT_MAX),24576)
MCU_RAM_MAX   := $(or $(BOARD_RAM_MAX),4096)
MCU_STACK_MAX := $(or $(BOARD_STACK_MAX),1024)
MCU_WHOLE_STACK_MAX := $(or $(BOARD_WHOLE_STACK_MAX),1024)
# Instructions per IT2FNN-Q control step, the mean (make size's bench):
# training (choose + learn) and greedy, as make bench holds them; greedy
# steps that make no progress, where the detour layer works, too.
MCU_STEP_BUDGETS := --budget train=40000 --budget eval=10000 --budget eval_stall=10000

# IT2FNN-Q alone; 81 rules, so the KM index is one byte; no policy
# selection (its parameter copy is past the RAM budget).
MCU_DEFS    := -DIT2_WITH_BASELINES=0 -DKM_MAX_RULES=128 -DIT2_WITH_SELECT=0 \
              -DIT2_WITH_OPTION_TEXT=0
# The generic type reduction (IT2_KM_SPECIALISED, it2_config.h): the
# host's specialised copies do not fit the flash.
MCU_DEFS    += -DIT2_KM_SPECIALISED=0
# The UART messages' C structs and codecs, generated from their one
# definition (hal/mcu/proto/uart.msg) into each target's gen/uart/:
# $(call uart_gen_rule,DIR) makes DIR/mcu_uart.{h,c}.
UART_SCHEMA := hal/mcu/proto/uart.msg
UART_GEN_DEPS := $(UART_SCHEMA) scripts/uartgen.py tools/it2lab/mcu/uart.py hal/include/hal.h
define uart_gen_rule
$(1)/mcu_uart.h $(1)/mcu_uart.c &: $(UART_GEN_DEPS)
	PYTHONPATH=tools $(or $(PYTHON),python3) scripts/uartgen.py --schema $(UART_SCHEMA) --out $(1)
endef
MCU_UART    := $(MCU)/gen/uart
MCU_UART_H  := $(MCU_UART)/mcu_uart.h
$(eval $(call uart_gen_rule,$(MCU_UART)))

MCU_INC     := $(FW_INC) -Ihal/mcu -I$(BOARD_DIR) -I$(MCU_UART)
MCU_CFLAGS  := $(FW_STD) $(BOARD_CPU) $(MCU_DEFS) $(MCU_INC) \
               -ffunction-sections -fdata-sections -fstack-usage -fcallgraph-info=su
MCU_LDFLAGS := $(BOARD_CPU) $(BOARD_LDFLAGS) -T$(BOARD_LD) -nostartfiles --specs=nano.specs \
               -Wl,--gc-sections -Wl,--no-warn-rwx-segments
MCU_LDLIBS  := -lc -lgcc

MCU_FW_OBJS   := $(FW_SRCS:%.c=$(MCU)/obj/%.o)
MCU_FW_LIB    := $(MCU)/libit2fw.a
MCU_HAL_SRCS  := $(filter-out hal/mcu/main.c,$(sort $(wildcard hal/mcu/*.c)))
MCU_HAL_OBJS  := $(MCU_HAL_SRCS:%.c=$(MCU)/obj/%.o) $(MCU)/obj/gen/uart/mcu_uart.o
# Compiled for size rather than speed: the binding (its pace is the
# link's), what runs only at boot or on a parameter load or save, and the
# detour layer, whose rules run on few control steps (the control step's
# budgets, make size, hold with it so).
MCU_OS_SRCS := $(MCU_HAL_SRCS) hal/mcu/main.c firmware/nav/it2_detour.c \
               firmware/app/it2_options.c firmware/app/it2_options_parse.c \
               firmware/params/it2_blob.c firmware/common/it2_strerror.c \
               firmware/common/it2_rng.c
$(MCU_OS_SRCS:%.c=$(MCU)/obj/%.o): MCU_CFLAGS += -Os
$(MCU_OS_SRCS:%.c=$(MCU)/obj/%.o): mk/mcu.mk
MCU_BOARD_OBJS := $(patsubst %,$(MCU)/obj/%.o,$(basename $(BOARD_SRCS)))
MCU_BASE_OBJS := $(MCU_BOARD_OBJS) $(MCU_HAL_OBJS)
MCU_MAIN_OBJ  := $(MCU)/obj/hal/mcu/main.o
MCU_ELF       := $(MCU)/it2nav.elf

# The images' type reduction: EIASC alone (KM_WITH_ITERATIVE=0, it2_config.h),
# since their network runs IT2_TYPE_REDUCER only; linked before the library,
# it defines all of km.c, so the library's km.o (KM, EKM and EIASC, for the
# golden, board and reset tests) never comes in. Outside $(MCU)/obj: the
# stack analysis takes km.c's frames from the library's build, a bound.
MCU_KM_IMAGE := $(MCU)/image-obj/firmware/km/km.o
# What an image links of the firmware, in this order.
MCU_IMAGE_FW := $(MCU_KM_IMAGE) $(MCU_FW_LIB)

# Every .ci (call graph with frame sizes) of the firmware image.
MCU_IMAGE_OBJS := $(MCU_MAIN_OBJ) $(MCU_BASE_OBJS) $(MCU_FW_OBJS)

.PHONY: firmware size mcu-deps

mcu-deps:
	@scripts/deps.sh mcu

firmware: mcu-deps ## build the Cortex-M4F image build/mcu/it2nav.elf (.bin, .map; BOARD=); fails past a budget
	@$(MAKE) --no-print-directory $(MCU)/it2nav.bin $(MCU)/budget.ok $(MCU_CHIP_ELF)

$(MCU)/obj/firmware/%.o: firmware/%.c | mcu-deps
	@mkdir -p $(@D)
	$(MCU_CC) $(MCU_CFLAGS) $(FW_WARN) -MMD -MP -c $< -o $@

$(MCU)/obj/hal/mcu/%.o: hal/mcu/%.c | mcu-deps $(MCU_UART_H)
	@mkdir -p $(@D)
	$(MCU_CC) $(MCU_CFLAGS) $(FW_WARN) -MMD -MP -c $< -o $@

$(MCU)/obj/gen/uart/%.o: $(MCU_UART)/%.c | mcu-deps
	@mkdir -p $(@D)
	$(MCU_CC) $(MCU_CFLAGS) $(FW_WARN) -MMD -MP -c $< -o $@

$(MCU)/obj/$(BOARD_DIR)/%.o: $(BOARD_DIR)/%.S | mcu-deps
	@mkdir -p $(@D)
	$(MCU_CC) $(BOARD_CPU) -c $< -o $@

# What every Cortex-M4F board shares (hal/mcu/cortex-m4/: the reset).
$(MCU)/obj/hal/mcu/cortex-m4/%.o: hal/mcu/cortex-m4/%.S | mcu-deps
	@mkdir -p $(@D)
	$(MCU_CC) $(BOARD_CPU) -c $< -o $@

$(MCU_FW_LIB): $(MCU_FW_OBJS)
	@mkdir -p $(@D)
	rm -f $@ && $(MCU_AR) rcs $@ $^

$(MCU_KM_IMAGE): firmware/km/km.c | mcu-deps
	@mkdir -p $(@D)
	$(MCU_CC) $(MCU_CFLAGS) -DKM_WITH_ITERATIVE=0 $(FW_WARN) -MMD -MP -c $< -o $@

$(MCU_ELF): $(MCU_MAIN_OBJ) $(MCU_BASE_OBJS) $(MCU_IMAGE_FW) $(BOARD_LD)
	$(MCU_CC) $(MCU_LDFLAGS) -Wl,-Map=$(MCU)/it2nav.map $(MCU_MAIN_OBJ) \
	  $(MCU_BASE_OBJS) $(MCU_IMAGE_FW) $(MCU_LDLIBS) -o $@

$(MCU)/%.bin: $(MCU)/%.elf
	$(MCU_OBJCOPY) -O binary $< $@

# A board whose emulator lacks what the real part has (netduinoplus2: the
# flash controller) builds a second image for the part from
# BOARD_CHIP_SRCS and BOARD_CHIP_LD, the same firmware and binding; `make
# flash` programs it with BOARD_FLASH (a command of the ELF's path).
ifdef BOARD_CHIP_SRCS
MCU_CHIP_ELF := $(MCU)/it2nav-chip.elf
MCU_CHIP_BOARD_OBJS := $(patsubst %,$(MCU)/obj/%.o,$(basename $(BOARD_CHIP_SRCS)))
MCU_CHIP_LDFLAGS := $(subst -T$(BOARD_LD),-T$(BOARD_CHIP_LD),$(MCU_LDFLAGS))
$(MCU_CHIP_ELF): $(MCU_MAIN_OBJ) $(MCU_CHIP_BOARD_OBJS) $(MCU_HAL_OBJS) $(MCU_IMAGE_FW) $(BOARD_CHIP_LD)
	$(MCU_CC) $(MCU_CHIP_LDFLAGS) -Wl,-Map=$(MCU)/it2nav-chip.map $(MCU_MAIN_OBJ) \
	  $(MCU_CHIP_BOARD_OBJS) $(MCU_HAL_OBJS) $(MCU_IMAGE_FW) $(MCU_LDLIBS) -o $@
endif

.PHONY: flash
flash: mcu-deps ## program a real board (BOARD=netduinoplus2: OpenOCD and an ST-Link); not run by the tests
	@$(if $(BOARD_FLASH),,echo "error: BOARD=$(BOARD) has nothing to flash" >&2; exit 1)
	@scripts/deps.sh flash
	@$(MAKE) --no-print-directory $(MCU_CHIP_ELF)
	$(call BOARD_FLASH,$(MCU_CHIP_ELF))

# it2 mcu size finds where the image's indirect calls go (the agent's
# through struct it2_model, the frame encoder's putc) from the objects'
# relocations and the DWARF types: no function names to keep up to date.
MCU_SIZE = $(abspath $(IT2)) mcu size --elf $(MCU_ELF) --ci-dir $(MCU)/obj --loop mcu_app_run \
	  --text-max $(MCU_TEXT_MAX) --ram-max $(MCU_RAM_MAX) --stack-max $(MCU_STACK_MAX) \
	  --whole-stack-max $(MCU_WHOLE_STACK_MAX) $(BOARD_MEM_BUDGETS) \
	  $(if $(BOARD_IRQ_HANDLERS),--irq "$(BOARD_IRQ_HANDLERS)")

$(MCU)/budget.ok: $(MCU_ELF) tools/it2lab/mcu/size.py $(IT2_STAMP)
	@$(MCU_SIZE) --quiet
	@touch $@

# ---- host-side tests of hal/mcu (protocol, parameter slots, lockstep) ----

MCU_HOST       := $(HOST)/mcu
MCU_HOST_UART  := $(HOST)/gen/uart
MCU_HOST_UART_H := $(MCU_HOST_UART)/mcu_uart.h
$(eval $(call uart_gen_rule,$(MCU_HOST_UART)))
MCU_HOST_CFLAGS := $(HOST_CFLAGS) -Ihal/mcu -Itests/mcu -I$(MCU_HOST_UART)
MCU_HOST_SRCS  := hal/mcu/mcu_proto.c hal/mcu/mcu_params.c hal/mcu/hal_mcu.c \
                  hal/mcu/mcu_app.c tests/mcu/mcu_fake_board.c
MCU_HOST_OBJS  := $(MCU_HOST_SRCS:%.c=$(MCU_HOST)/obj/%.o) $(MCU_HOST)/obj/gen/uart/mcu_uart.o

$(MCU_HOST)/obj/hal/mcu/%.o: hal/mcu/%.c | $(MCU_HOST_UART_H)
	@mkdir -p $(@D)
	$(CC) $(MCU_HOST_CFLAGS) $(FW_WARN) -MMD -MP -c $< -o $@

$(MCU_HOST)/obj/gen/uart/%.o: $(MCU_HOST_UART)/%.c
	@mkdir -p $(@D)
	$(CC) $(MCU_HOST_CFLAGS) $(FW_WARN) -MMD -MP -c $< -o $@

$(MCU_HOST)/obj/tests/mcu/%.o: tests/mcu/%.c | $(MCU_HOST_UART_H)
	@mkdir -p $(@D)
	$(CC) $(TEST_CFLAGS) -Ihal/mcu -Itests/mcu -I$(MCU_HOST_UART) -MMD -MP -c $< -o $@

$(MCU_HOST)/test_mcu_hal: $(MCU_HOST)/obj/tests/mcu/test_mcu_hal.o $(MCU_HOST_OBJS) $(FW_LIB)
	$(CC) $^ -o $@ -lcmocka

TESTS_UNIT += $(MCU_HOST)/test_mcu_hal

# The UART schema's two codecs, C (proto_vectors, mk/consts.mk) and Python
# (tools/it2lab/mcu/uart.py), against each other; the generated checks of
# the structs; the error codes of tools/it2lab/mcu/errors.py against C.
# In the SIL tier: pytest is the venv's (mk/it2.mk), which the unit tier
# does not install.
UART_RUNNER := $(HOST)/tests/uart-tests
$(UART_RUNNER): tests/mcu/test_uart.py $(MCU_HOST)/proto_vectors $(UART_GEN_DEPS) \
    tools/it2lab/mcu/errors.py firmware/it2_err.h $(IT2_STAMP)
	@mkdir -p $(@D)
	@printf '%s\n' '#!/bin/sh' '# generated by mk/mcu.mk' \
	  'exec $(PYTEST) $(abspath tests/mcu/test_uart.py) \' \
	  '  --vectors $(abspath $(MCU_HOST)/proto_vectors) --cc "$(CC)" "$$@"' > $@
	@chmod +x $@

TESTS_SIL += $(UART_RUNNER)

# The netduinoplus2 drivers of what QEMU does not model (flash controller,
# IWDG, RCC) and its USART ring: the board's own .c files, their register
# accesses routed to a fake (-DND2_FAKE_REGS, tests/mcu/test_nd2_regs.c).
ND2_DIR       := hal/mcu/boards/netduinoplus2
ND2_HOST      := $(MCU_HOST)/nd2
ND2_HOST_SRCS := $(addprefix $(ND2_DIR)/,flash.c iwdg.c rcc.c uart.c)
ND2_HOST_OBJS := $(ND2_HOST_SRCS:$(ND2_DIR)/%.c=$(ND2_HOST)/%.o)
ND2_HOST_CFLAGS := -DND2_FAKE_REGS -I$(ND2_DIR)

$(ND2_HOST)/%.o: $(ND2_DIR)/%.c
	@mkdir -p $(@D)
	$(CC) $(MCU_HOST_CFLAGS) $(ND2_HOST_CFLAGS) $(FW_WARN) -MMD -MP -c $< -o $@

$(ND2_HOST)/test_nd2_regs.o: tests/mcu/test_nd2_regs.c
	@mkdir -p $(@D)
	$(CC) $(TEST_CFLAGS) -Ihal/mcu $(ND2_HOST_CFLAGS) -MMD -MP -c $< -o $@

$(MCU_HOST)/test_nd2_regs: $(ND2_HOST)/test_nd2_regs.o $(ND2_HOST_OBJS)
	$(CC) $^ -o $@ -lcmocka

TESTS_UNIT += $(MCU_HOST)/test_nd2_regs

# ---- golden vectors: host and MCU compute the same bits ----

MCU_TESTS    := $(MCU)/tests
MCU_TEST_STACK := 8192
MCU_TEST_LDFLAGS := $(MCU_LDFLAGS) -Wl,--defsym=__stack_size__=$(MCU_TEST_STACK)
MCU_TEST_CFLAGS := $(MCU_CFLAGS) -Itests/mcu
MCU_QEMU_TIMEOUT ?= 120
# Semihosting output on QEMU's stdout, UART0 nowhere.
MCU_QEMU_TEST := $(BOARD_QEMU) -serial null -chardev stdio,id=semi \
	-semihosting-config enable=on,target=native,chardev=semi

GOLDEN_DATA := $(MCU)/golden_data.c

$(MCU_HOST)/golden_gen: $(MCU_HOST)/obj/tests/mcu/golden_gen.o \
		$(MCU_HOST)/obj/tests/mcu/golden_cases.o $(FW_LIB) $(FAKE_LIB)
	$(CC) $^ -o $@

$(GOLDEN_DATA): $(MCU_HOST)/golden_gen
	@mkdir -p $(@D)
	$(MCU_HOST)/golden_gen $@

$(MCU)/obj/tests/mcu/%.o: tests/mcu/%.c | mcu-deps $(MCU_UART_H)
	@mkdir -p $(@D)
	$(MCU_CC) $(MCU_TEST_CFLAGS) $(FW_WARN) -MMD -MP -c $< -o $@

$(MCU)/obj/golden_data.o: $(GOLDEN_DATA)
	$(MCU_CC) $(MCU_TEST_CFLAGS) -c $< -o $@

# A test image: its objects, the board and binding, the firmware library
# (and link flags of its own, $(3); QEMU options of its own, $(4)).
define mcu_test_image
$(MCU_TESTS)/$(1).elf: $(2) $(MCU_BASE_OBJS) $(MCU_FW_LIB) $(BOARD_LD)
	@mkdir -p $$(@D)
	$(MCU_CC) $(MCU_TEST_LDFLAGS) $(3) -Wl,-Map=$(MCU_TESTS)/$(1).map $(2) \
	  $(MCU_BASE_OBJS) $(MCU_FW_LIB) $(MCU_LDLIBS) -o $$@

$(MCU_TESTS)/$(1): $(MCU_TESTS)/$(1).elf $(TEXT_JUNIT)
	@printf '#!/bin/sh\n# Runs $(1).elf in QEMU (generated by mk/mcu.mk).\nexec $(TEXT_JUNIT) timeout $(MCU_QEMU_TIMEOUT) $(MCU_QEMU_TEST) $(4) -kernel %s\n' \
	  "$(abspath $(MCU_TESTS)/$(1).elf)" > $$@
	@chmod +x $$@
endef

GOLDEN_TEST_OBJS := $(MCU)/obj/tests/mcu/golden_test.o $(MCU)/obj/tests/mcu/golden_cases.o \
	$(MCU)/obj/tests/mcu/mcu_harness.o $(MCU)/obj/golden_data.o
$(eval $(call mcu_test_image,golden_test,$(GOLDEN_TEST_OBJS)))

TESTS_MCU += $(MCU_TESTS)/golden_test

# The board test: tests/mcu/board_test.c for mps2-an386, the default;
# tests/mcu/board_test_<BOARD>.c for another board. The reset test and the
# PIL test (below) are the default board's (its watchdog, its Ethernet);
# the other boards get a PIL test of their own (test_pil_board.sh).
ifeq ($(BOARD),$(MCU_DEFAULT_BOARD))
BOARD_TEST_OBJS := $(MCU)/obj/tests/mcu/board_test.o $(MCU)/obj/tests/mcu/mcu_harness.o
else
BOARD_TEST_OBJS := $(MCU)/obj/tests/mcu/board_test_$(BOARD).o $(MCU)/obj/tests/mcu/mcu_harness.o
endif
$(eval $(call mcu_test_image,board_test,$(BOARD_TEST_OBJS)))

TESTS_MCU += $(MCU_TESTS)/board_test

ifeq ($(BOARD),$(MCU_DEFAULT_BOARD))

# Resets as the board has them (a power cut in a save, a hang the watchdog
# resets), one QEMU run across three starts: the flash driver wrapped to
# cut the power, the UART driver to keep what the watchdog's NMI sends
# before its reset (tests/mcu/reset_test.c). -icount: the watchdog counts
# instructions, not the time a loaded host leaves QEMU unscheduled.
RESET_TEST_OBJS := $(MCU)/obj/tests/mcu/reset_test.o $(MCU)/obj/tests/mcu/mcu_harness.o
RESET_TEST_WRAP := -Xlinker --wrap=board_flash_program -Xlinker --wrap=board_uart_putc
$(eval $(call mcu_test_image,reset_test,$(RESET_TEST_OBJS),$(RESET_TEST_WRAP),-icount shift=0))

TESTS_MCU += $(MCU_TESTS)/reset_test
endif

# ---- link and budget checks, as tests ----

MCU_IMAGES := $(MCU_ELF) $(MCU_TESTS)/golden_test.elf $(MCU_TESTS)/board_test.elf \
	$(if $(filter $(MCU_DEFAULT_BOARD),$(BOARD)),$(MCU_TESTS)/reset_test.elf,$(MCU_CHIP_ELF))

$(MCU_TESTS)/check_mcu_link: $(MCU_IMAGES) tests/mcu/check_mcu_link.sh
	@mkdir -p $(@D)
	@printf '#!/bin/sh\n# generated by mk/mcu.mk\nexec %s %s\n' \
	  "$(abspath tests/mcu/check_mcu_link.sh)" "$(abspath $(MCU_IMAGES))" > $@
	@chmod +x $@

$(MCU_TESTS)/check_mcu_size: $(MCU_ELF) tools/it2lab/mcu/size.py $(IT2_STAMP)
	@mkdir -p $(@D)
	@printf '#!/bin/sh\n# generated by mk/mcu.mk\ncd %s && exec %s\n' "$(CURDIR)" '$(MCU_SIZE)' > $@
	@chmod +x $@

# The indirect-call resolution of it2 mcu size on planted images (found
# after a rename, another type not counted, a stale name an error) and on
# this one (the targets it finds, named, give the same figures).
$(MCU_TESTS)/check_mcu_size_indirect: $(MCU_ELF) tools/it2lab/mcu/size.py $(IT2_STAMP) \
                                      tests/mcu/check_mcu_size_indirect.sh $(TEXT_JUNIT)
	@mkdir -p $(@D)
	@printf '#!/bin/sh\n# generated by mk/mcu.mk\ncd %s && exec $(TEXT_JUNIT) tests/mcu/check_mcu_size_indirect.sh %s\n' \
	  "$(CURDIR)" '$(MCU_SIZE)' > $@
	@chmod +x $@

TESTS_MCU += $(MCU_TESTS)/check_mcu_link $(MCU_TESTS)/check_mcu_size \
	$(MCU_TESTS)/check_mcu_size_indirect

# ---- make size: budgets, static stack, and the cost measured in QEMU ----

# The bench runs the real control loop over a HAL of its own; -icount
# shift=0 makes the board clock count instructions (1 per ns).
BENCH_OBJS := $(MCU)/obj/tests/mcu/bench.o $(MCU)/obj/tests/mcu/mcu_harness.o \
	$(MCU_BOARD_OBJS) $(MCU)/obj/hal/mcu/mcu_stack.o $(MCU)/obj/hal/mcu/semihost.o
$(MCU_TESTS)/bench.elf: $(BENCH_OBJS) $(MCU_IMAGE_FW) $(BOARD_LD)
	@mkdir -p $(@D)
	$(MCU_CC) $(MCU_LDFLAGS) -Wl,-Map=$(MCU_TESTS)/bench.map $(BENCH_OBJS) \
	  $(MCU_IMAGE_FW) $(MCU_LDLIBS) -o $@

size: mcu-deps ## text/data/bss and stack of the MCU image vs budgets; instructions per control step (QEMU)
	@$(MAKE) --no-print-directory $(MCU_ELF) $(MCU_TESTS)/bench.elf $(MCU_CHIP_ELF) >/dev/null
	@$(MCU_SIZE)
	$(if $(MCU_CHIP_ELF),@$(subst --elf $(MCU_ELF),--elf $(MCU_CHIP_ELF),$(MCU_SIZE)) \
	  > $(MCU)/size-chip.txt && head -9 $(MCU)/size-chip.txt)
	@timeout $(MCU_QEMU_TIMEOUT) $(MCU_QEMU_TEST) -icount shift=0 \
	  -kernel $(MCU_TESTS)/bench.elf > $(MCU)/bench.txt
	@$(IT2) mcu bench --hz $(BOARD_REPORT_HZ) $(MCU)/bench.txt --json $(MCU)/bench.json \
	  $(MCU_STEP_BUDGETS)

# The same bench once more with QEMU's execution log: instructions per
# step by function, training and greedy (docs/performance.md).
.PHONY: mcu-profile
mcu-profile: mcu-deps ## instructions per MCU control step by function (QEMU execution log; a few minutes)
	@$(MAKE) --no-print-directory $(MCU_TESTS)/bench.elf >/dev/null
	@$(IT2) mcu profile --elf $(MCU_TESTS)/bench.elf --qemu "$(MCU_QEMU_TEST)"

# ---- processor in the loop: the firmware in QEMU against the simulator ----

# MAP, SEED, EPISODES, NOISE as for `make run`, but 3 episodes unless given;
# ALGO it2fnn-q or stream-q, the networks the image carries.
# PARAMS_IN=FILE: both runs start from that params.bin (a host run's, or
# it2 curriculum's), uploaded to the firmware's flash; with EPISODES=0
# the greedy run of that policy alone.
# -icount shift=0: the firmware's own step timing (BYE) counts instructions.
mcu_given = $(filter command line environment,$(origin $(1)))
PIL_MAP      := $(if $(call mcu_given,MAP),$(MAP),maps/default.json)
PIL_SEED     := $(if $(call mcu_given,SEED),$(SEED),1)
PIL_EPISODES := $(if $(call mcu_given,EPISODES),$(EPISODES),3)
PIL_NOISE    := $(if $(call mcu_given,NOISE),$(NOISE),0)
PIL_ALGO     := $(if $(call mcu_given,ALGO),$(ALGO),it2fnn-q)
PIL_DIR      ?= $(BUILD)/pil
PIL_PARAMS   := $(if $(PARAMS_IN),--params-in $(abspath $(PARAMS_IN)))
MCU_PIL = $(abspath $(IT2)) pil --python $(abspath $(VENV_PY)) \
	--elf $(MCU_ELF) --qemu "$(BOARD_QEMU) -icount shift=0" $(if $(BOARD_PIL_LINK),--link $(BOARD_PIL_LINK))

.PHONY: pil
pil: mcu-deps ## firmware in QEMU vs the simulator (MAP= SEED= EPISODES=3 ALGO= PARAMS_IN=); build/pil/result.json, checked against the host run
	@$(MAKE) --no-print-directory firmware host it2 lcm-net
	@$(IT2) run --map $(PIL_MAP) --algo $(PIL_ALGO) --episodes $(PIL_EPISODES) \
	  --seed $(PIL_SEED) --noise $(PIL_NOISE) $(PIL_PARAMS) --out $(PIL_DIR)/sil --quiet
	@$(MCU_PIL) --map $(PIL_MAP) --algo $(PIL_ALGO) --episodes $(PIL_EPISODES) --seed $(PIL_SEED) \
	  --noise $(PIL_NOISE) $(PIL_PARAMS) --out $(PIL_DIR) --compare $(PIL_DIR)/sil/result.json

# The firmware image with one control step that hangs (tests/mcu/hang_hook.c
# wraps it2_app_step), for test_pil.sh's watchdog run.
MCU_HANG_ELF := $(MCU_TESTS)/it2nav_hang.elf
$(MCU_HANG_ELF): $(MCU_MAIN_OBJ) $(MCU)/obj/tests/mcu/hang_hook.o $(MCU_BASE_OBJS) $(MCU_IMAGE_FW) $(BOARD_LD)
	@mkdir -p $(@D)
	$(MCU_CC) $(MCU_LDFLAGS) -Xlinker --wrap=it2_app_step -Wl,-Map=$(MCU_TESTS)/it2nav_hang.map \
	  $(MCU_MAIN_OBJ) $(MCU)/obj/tests/mcu/hang_hook.o $(MCU_BASE_OBJS) $(MCU_IMAGE_FW) $(MCU_LDLIBS) -o $@

# The firmware image whose 40th control step loses the power: .noinit
# cleared, the core reset (tests/mcu/power_hook.c), for test_pil.sh's
# power-loss run.
MCU_POWER_ELF := $(MCU_TESTS)/it2nav_power.elf
$(MCU_POWER_ELF): $(MCU_MAIN_OBJ) $(MCU)/obj/tests/mcu/power_hook.o $(MCU_BASE_OBJS) $(MCU_IMAGE_FW) $(BOARD_LD)
	@mkdir -p $(@D)
	$(MCU_CC) $(MCU_LDFLAGS) -Xlinker --wrap=it2_app_step -Wl,-Map=$(MCU_TESTS)/it2nav_power.map \
	  $(MCU_MAIN_OBJ) $(MCU)/obj/tests/mcu/power_hook.o $(MCU_BASE_OBJS) $(MCU_IMAGE_FW) $(MCU_LDLIBS) -o $@

# In `make test-mcu`: short runs on a small room, MCU against host, with
# line faults, the image that hangs once (no comparison), a host-trained
# policy deployed (and a damaged one refused), and the power lost in it.
$(MCU_TESTS)/test_pil: tests/mcu/test_pil.sh $(TEXT_JUNIT) $(MCU_ELF) $(MCU_HANG_ELF) $(MCU_POWER_ELF) $(SIM) $(HOST)/it2nav $(LCM_PY_STAMP) $(IT2_STAMP) | lcm-net
	@mkdir -p $(@D)
	@printf '#!/bin/sh\n# generated by mk/mcu.mk\ncd %s && IT2_HANG_ELF=%s IT2_POWER_ELF=%s exec $(TEXT_JUNIT) tests/mcu/test_pil.sh %s\n' \
	  "$(CURDIR)" "$(abspath $(MCU_HANG_ELF))" "$(abspath $(MCU_POWER_ELF))" '$(MCU_PIL)' > $@
	@chmod +x $@

ifeq ($(BOARD),$(MCU_DEFAULT_BOARD))
TESTS_MCU += $(MCU_TESTS)/test_pil
endif

# The command it2 pil runs for this BOARD (for a test on another board).
.PHONY: mcu-pil-command
mcu-pil-command:
	@echo '$(MCU_PIL)'

# The other boards, each a short PIL run against the host in `make
# test-mcu` (tests/mcu/test_pil_board.sh), its image and it2 pil
# command from a make of that BOARD.
ifeq ($(BOARD),$(MCU_DEFAULT_BOARD))
MCU_OTHER_BOARDS := netduinoplus2
.PHONY: mcu-force
mcu-force:
define mcu_board_pil_test
$(MCU_TESTS)/test_pil_$(1): tests/mcu/test_pil_board.sh $(TEXT_JUNIT) $(SIM) $(HOST)/it2nav $(LCM_PY_STAMP) $(IT2_STAMP) mcu-force | lcm-net
	@mkdir -p $$(@D)
	@$$(MAKE) --no-print-directory BOARD=$(1) firmware
	@printf '#!/bin/sh\n# generated by mk/mcu.mk\ncd %s && exec $(TEXT_JUNIT) tests/mcu/test_pil_board.sh $(1) %s\n' \
	  "$$(CURDIR)" "$$$$($$(MAKE) -s --no-print-directory BOARD=$(1) mcu-pil-command)" > $$@
	@chmod +x $$@

TESTS_MCU += $(MCU_TESTS)/test_pil_$(1)

$(MCU_TESTS)/board_test_$(1): mcu-force
	@mkdir -p $$(@D)
	@$$(MAKE) --no-print-directory BOARD=$(1) $(BUILD)/mcu-$(1)/tests/board_test
	@printf '#!/bin/sh\n# generated by mk/mcu.mk\nexec %s\n' "$$(abspath $(BUILD)/mcu-$(1)/tests/board_test)" > $$@
	@chmod +x $$@

TESTS_MCU += $(MCU_TESTS)/board_test_$(1)
endef
$(foreach b,$(MCU_OTHER_BOARDS),$(eval $(call mcu_board_pil_test,$(b))))
endif

