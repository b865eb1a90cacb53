# `make test-asan`: the unit and SIL tiers (the CMocka suites, the network
# variant builds, the host tests of hal/mcu, the simulator, it2nav and
# it2-record, and the Python suites that run them) built with gcc's
# AddressSanitizer and UndefinedBehaviorSanitizer into build/asan/, and
# run there; ends with "N passed, N failed" (docs/reliability.md,
# "Fuzzing and sanitizers").
#
# It is the same build as `make test`, with SAN_FLAGS (the Makefile's flag
# section) on every host compile and link: OPT_FLAGS, FP_FLAGS
# (-ffp-contract=off) and the rest stay as they are. The venv is shared
# with build/ (it holds no compiled code of ours). The MCU tier is not
# built: its images are the cross compiler's, without sanitizers; the
# host-side tests of hal/mcu are in the unit tier. The fuzz smoke runs are
# left out (mk/fuzz.mk): they are sanitized builds already.
#
# Every sanitizer report is fatal (-fno-sanitize-recover=all, leaks
# included): the test that hit it fails, its log under
# build/asan/host/test-logs/ has the report. One check is left out:
# gcc 12's -fsanitize=vptr (in -fsanitize=undefined for C++) miscompiles
# the call through a pointer to member in LCM's own lcm-cpp-impl.hpp
# (LCMMHUntypedSubscription::cb_func, which the simulator's Link uses):
# its dynamic-type check loads a vptr through a null register, so every
# message the simulator received crashed it, reported first as `member
# access within null pointer`. The Python tools run the sanitized
# programs: the runners have their paths, it2 and the viz kit
# IT2_BUILD.

ASAN_BUILD := build/asan
# Left out: the Gymnasium suite loads libit2env.so into a Python that is not
# sanitized, which ASan's runtime refuses (it must be loaded first); the
# environment's C code runs sanitized in test_env (SIL tier) instead.
ASAN_SKIP  = $(GYM_RUNNER)
ASAN_FLAGS := -fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all \
              -fno-omit-frame-pointer
ASAN_ENV   := ASAN_OPTIONS=detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1 \
              UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
              IT2_BUILD=$(abspath $(HOST))

.PHONY: test-asan asan-tests

# Objects do not depend on flags: other sanitizer flags, a build afresh.
test-asan: deps-unit deps-sil ## the unit and SIL tiers built with ASan and UBSan (gcc) in build/asan/; ends with "N passed, N failed"
	@mkdir -p $(ASAN_BUILD) && echo '$(ASAN_FLAGS)' | cmp -s - $(ASAN_BUILD)/.san-flags || \
	  { rm -rf $(ASAN_BUILD)/host && echo '$(ASAN_FLAGS)' > $(ASAN_BUILD)/.san-flags; }
	@$(MAKE) --no-print-directory it2
	@$(MAKE) --no-print-directory BUILD=$(ASAN_BUILD) VENV=$(VENV) SAN_FLAGS='$(ASAN_FLAGS)' asan-tests

# Run by test-asan in its own build (BUILD, SAN_FLAGS given).
asan-tests:
	@[ -n "$(strip $(SAN_FLAGS))" ] || { echo "error: asan-tests: run 'make test-asan'" >&2; exit 2; }
	@$(MAKE) --no-print-directory test-build-unit test-build-sil
	@$(ASAN_ENV) $(RUN_TESTS) $(TESTS_UNIT) $(filter-out $(ASAN_SKIP),$(TESTS_SIL))

# ---- the MCU's C sources under UBSan, trapping (in the unit tier) ----
#
# What the MCU images compile (firmware/ with their configuration,
# MCU_DEFS; hal/mcu's board-independent sources; the netduinoplus2 drivers
# over their fake registers), built for the host with UBSan in trap mode
# into build/host/ubsan-mcu/ and run under the host tests that exercise
# them: the unit suites that hold under that configuration, the host test
# of hal/mcu (protocol, parameter slots, lockstep) and the register test
# of the netduinoplus2 drivers. Trap mode needs no runtime library: any
# undefined behaviour (a signed overflow, a misaligned or out-of-bounds
# access, a shift past the width, a float converted out of an integer's
# range) executes a trap instruction, and the test dies of SIGILL. gcc 12
# spells clang's -fsanitize-trap=undefined -fsanitize-undefined-trap-on-error
# (clang takes that spelling too).
UBMCU       := $(HOST)/ubsan-mcu
UBMCU_FLAGS := -fsanitize=undefined,float-cast-overflow -fsanitize-undefined-trap-on-error
UBMCU_DEFS  = $(MCU_DEFS)
# Not the suites of what the images leave out: the baselines (test_blob's
# FNN-Q parameters, test_options' every network) and policy selection.
UBMCU_UNIT  := $(filter-out test_blob test_options test_select,$(basename $(notdir $(UNIT_SRCS))))
UBMCU_FW_OBJS = $(FW_SRCS:%.c=$(UBMCU)/obj/%.o)
UBMCU_FW_LIB  := $(UBMCU)/libit2fw.a
UBMCU_FAKE_LIB := $(UBMCU)/libhalfake.a
UBMCU_SUPPORT_OBJS = $(SUPPORT_SRCS:%.c=$(UBMCU)/obj/%.o)
UBMCU_HAL_OBJS = $(MCU_HOST_SRCS:%.c=$(UBMCU)/obj/%.o) $(UBMCU)/obj/gen/uart/mcu_uart.o
UBMCU_ND2_OBJS = $(ND2_HOST_SRCS:%.c=$(UBMCU)/nd2/%.o)

$(UBMCU)/obj/firmware/%.o: firmware/%.c mk/asan.mk
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $(FW_WARN) $(UBMCU_DEFS) $(UBMCU_FLAGS) -MMD -MP -c $< -o $@

$(UBMCU)/obj/hal/fake/%.o: hal/fake/%.c mk/asan.mk
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $(FW_WARN) $(UBMCU_DEFS) $(UBMCU_FLAGS) -MMD -MP -c $< -o $@

$(UBMCU)/obj/hal/mcu/%.o: hal/mcu/%.c mk/asan.mk | $(MCU_HOST_UART_H)
	@mkdir -p $(@D)
	$(CC) $(MCU_HOST_CFLAGS) $(FW_WARN) $(UBMCU_DEFS) $(UBMCU_FLAGS) -MMD -MP -c $< -o $@

$(UBMCU)/obj/gen/uart/%.o: $(MCU_HOST_UART)/%.c mk/asan.mk
	@mkdir -p $(@D)
	$(CC) $(MCU_HOST_CFLAGS) $(FW_WARN) $(UBMCU_DEFS) $(UBMCU_FLAGS) -MMD -MP -c $< -o $@

$(UBMCU)/nd2/%.o: %.c mk/asan.mk | $(MCU_HOST_UART_H)
	@mkdir -p $(@D)
	$(CC) $(MCU_HOST_CFLAGS) $(ND2_HOST_CFLAGS) $(FW_WARN) $(UBMCU_DEFS) $(UBMCU_FLAGS) -MMD -MP -c $< -o $@

$(UBMCU)/obj/tests/%.o: tests/%.c mk/asan.mk | $(MCU_HOST_UART_H)
	@mkdir -p $(@D)
	$(CC) $(TEST_CFLAGS) -Ihal/mcu -Itests/mcu -I$(MCU_HOST_UART) $(UBMCU_DEFS) $(UBMCU_FLAGS) -MMD -MP -c $< -o $@

$(UBMCU)/nd2/test_nd2_regs.o: tests/mcu/test_nd2_regs.c mk/asan.mk | $(MCU_HOST_UART_H)
	@mkdir -p $(@D)
	$(CC) $(TEST_CFLAGS) -Ihal/mcu -I$(MCU_HOST_UART) $(ND2_HOST_CFLAGS) $(UBMCU_DEFS) $(UBMCU_FLAGS) -MMD -MP -c $< -o $@

$(UBMCU_FW_LIB): $(UBMCU_FW_OBJS)
	rm -f $@ && $(AR) rcs $@ $^

$(UBMCU_FAKE_LIB): $(FAKE_SRCS:%.c=$(UBMCU)/obj/%.o)
	rm -f $@ && $(AR) rcs $@ $^

$(UBMCU)/bin/%_mcu_ubsan: $(UBMCU)/obj/tests/unit/%.o $(UBMCU_SUPPORT_OBJS) $(UBMCU_FAKE_LIB) $(UBMCU_FW_LIB)
	@mkdir -p $(@D)
	$(CC) $(UBMCU_FLAGS) $^ $(UBMCU_FAKE_LIB) -o $@ -lcmocka -lm

$(UBMCU)/bin/test_mcu_hal_mcu_ubsan: $(UBMCU)/obj/tests/mcu/test_mcu_hal.o $(UBMCU_HAL_OBJS) $(UBMCU_FW_LIB)
	@mkdir -p $(@D)
	$(CC) $(UBMCU_FLAGS) $^ -o $@ -lcmocka -lm

$(UBMCU)/bin/test_nd2_regs_mcu_ubsan: $(UBMCU)/nd2/test_nd2_regs.o $(UBMCU_ND2_OBJS)
	@mkdir -p $(@D)
	$(CC) $(UBMCU_FLAGS) $^ -o $@ -lcmocka

# Named <suite>_mcu_ubsan: their logs beside the plain suites'.
UBMCU_TESTS := $(UBMCU_UNIT:%=$(UBMCU)/bin/%_mcu_ubsan) $(UBMCU)/bin/test_mcu_hal_mcu_ubsan \
	$(UBMCU)/bin/test_nd2_regs_mcu_ubsan

TESTS_UNIT += $(UBMCU_TESTS)
