# it2nav: `make help` lists the targets.
# Everything built, generated code included, goes under build/<target>/.

BUILD    ?= build
HOST     := $(BUILD)/host
VENV     := $(BUILD)/venv
CC       ?= cc
CXX      ?= c++
AR       ?= ar

# ---- Compiler flags: every set is defined here, once; mk/*.mk use them ----
# -O2 -g on every target but the unit tests (-O1). -ffp-contract=off on
# every C target, so host and MCU round the same way (no fused
# multiply-add). The C++ simulator keeps the compiler's default: its
# results are the ones docs/ records.
OPT_FLAGS  := -O2 -g
FP_FLAGS   := -ffp-contract=off
WARN_FLAGS := -Wall -Wextra -Werror
# SAN_FLAGS: sanitizers on every host compile and link (CC, CXX), empty by
# default; `make test-asan` (mk/asan.mk) sets them in a build of its own.
SAN_FLAGS  ?=
ifneq ($(strip $(SAN_FLAGS)),)
CC  := $(CC) $(SAN_FLAGS)
CXX := $(CXX) $(SAN_FLAGS)
endif

# Firmware (host and MCU): C99, float32, the warnings of the style guide.
FW_STD   := -std=c99 $(OPT_FLAGS) $(FP_FLAGS) -fno-strict-aliasing
FW_WARN  := $(WARN_FLAGS) -Wdouble-promotion -Wconversion -Wshadow \
            -Wstrict-prototypes -Wmissing-prototypes
FW_INC   := -Ifirmware -Ihal/include
# EXTRA_CFLAGS: -D overrides of it2_config.h for an experimental build.
EXTRA_CFLAGS ?=
HOST_CFLAGS := $(FW_STD) $(FW_INC) $(EXTRA_CFLAGS)

# Host programs around the firmware (stdio and malloc allowed): C99 for the
# bench, C11 for the command line, the host HAL and it2-record; generated
# C (lcm-gen) exempt from our warnings; the C++17 simulator.
HOST_C99_CFLAGS := -std=c99 $(OPT_FLAGS) $(FP_FLAGS) $(WARN_FLAGS)
HOST_C11_CFLAGS := -std=c11 $(OPT_FLAGS) $(FP_FLAGS) $(WARN_FLAGS)
GEN_C11_CFLAGS  := -std=c11 $(OPT_FLAGS) -w
HOST_CXXFLAGS   := -std=c++17 $(OPT_FLAGS) $(WARN_FLAGS) -Wpedantic -Wshadow

# CMocka unit tests (their own includes first: hal/fake before hal/include).
TEST_CFLAGS := -std=c99 -O1 -g $(FP_FLAGS) $(WARN_FLAGS) -Ihal/fake \
               -Wno-unused-parameter $(FW_INC) -Itests/unit -Itests/unit/support

FW_SRCS   := $(shell find firmware -name '*.c' | sort)
FW_OBJS   := $(FW_SRCS:%.c=$(HOST)/obj/%.o)
FAKE_SRCS := $(sort $(wildcard hal/fake/*.c))
FAKE_OBJS := $(FAKE_SRCS:%.c=$(HOST)/obj/%.o)
UNIT_SRCS := $(sort $(wildcard tests/unit/test_*.c))
UNIT_BINS := $(UNIT_SRCS:tests/unit/%.c=$(HOST)/tests/%)
SUPPORT_SRCS := $(sort $(wildcard tests/unit/support/*.c))
SUPPORT_OBJS := $(SUPPORT_SRCS:%.c=$(HOST)/obj/%.o)

FW_LIB   := $(HOST)/libit2fw.a
FAKE_LIB := $(HOST)/libhalfake.a

# ---- Tests, in three tiers; fragments in mk/ append their executables ----
#   TESTS_UNIT  CMocka suites and checks of host builds: a C compiler and
#               libcmocka-dev only (no root, no Python venv, no QEMU)
#   TESTS_SIL   the simulator, the command line and the Python suites
#   TESTS_MCU   the Cortex-M4F images in QEMU, their link and size checks,
#               the processor in the loop
# TESTS, all three, is complete only after the fragments (below).
TESTS_UNIT := $(UNIT_BINS) tests/check_no_heap.sh
TESTS_SIL  :=
TESTS_MCU  :=

# Debian package groups of scripts/deps.sh each tier needs.
DEPS_SIL := test viz
DEPS_MCU := test mcu

# Paths the tests read from the environment, so BUILD= holds for them too.
RUN_TESTS = IT2_FW_LIB=$(FW_LIB) IT2NAV_BIN=$(abspath $(HOST)/it2nav) \
	TEST_LOG_DIR=$(HOST)/test-logs scripts/run-tests

.PHONY: help host clean deps deps-unit deps-sil deps-mcu
.PHONY: test test-unit test-sil test-mcu
.PHONY: test-build test-build-unit test-build-sil test-build-mcu
.DEFAULT_GOAL := help

help: ## list the targets
	@grep -hE '^[a-zA-Z0-9_-]+:.*## ' $(MAKEFILE_LIST) | \
	  awk -F':.*## ' '{printf "  make %-10s %s\n", $$1, $$2}'

# Every group the tests use, in one call: one `apt-get update` at most.
deps: ## install the Debian packages the tests need (only those missing)
	@scripts/deps.sh test mcu viz

# The unit tier never asks for root: without its packages it says which.
deps-unit:
	@scripts/deps.sh --no-sudo unit
deps-sil:
	@scripts/deps.sh $(DEPS_SIL)
deps-mcu:
	@scripts/deps.sh $(DEPS_MCU)

host: $(FW_LIB) $(HOST)/it2nav ## build the host tree into build/host/

$(HOST)/obj/firmware/%.o: firmware/%.c
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $(FW_WARN) -MMD -MP -c $< -o $@

$(HOST)/obj/hal/fake/%.o: hal/fake/%.c
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $(FW_WARN) -MMD -MP -c $< -o $@

$(HOST)/obj/tests/%.o: tests/%.c
	@mkdir -p $(@D)
	$(CC) $(TEST_CFLAGS) -MMD -MP -c $< -o $@

$(FW_LIB): $(FW_OBJS)
	@mkdir -p $(@D)
	rm -f $@ && $(AR) rcs $@ $^

$(FAKE_LIB): $(FAKE_OBJS)
	@mkdir -p $(@D)
	rm -f $@ && $(AR) rcs $@ $^

$(HOST)/tests/%: $(HOST)/obj/tests/unit/%.o $(SUPPORT_OBJS) $(FAKE_LIB) $(FW_LIB)
	@mkdir -p $(@D)
	$(CC) $^ $(FAKE_LIB) -o $@ -lcmocka -lm

test: deps ## build and run every test (the three tiers); ends with "N passed, N failed"
	@$(MAKE) --no-print-directory it2 test-build
	@$(RUN_TESTS) $(TESTS)

test-unit: deps-unit ## the CMocka suites and host checks only: seconds, no root, no venv, no QEMU
	@$(MAKE) --no-print-directory test-build-unit
	@$(RUN_TESTS) $(TESTS_UNIT)

test-sil: deps-sil ## the simulator, command line and Python suites (SIL, paper, viz)
	@$(MAKE) --no-print-directory test-build-sil
	@$(RUN_TESTS) $(TESTS_SIL)

test-mcu: deps-mcu ## the MCU images in QEMU, link and size checks, processor in the loop
	@$(MAKE) --no-print-directory test-build-mcu
	@$(RUN_TESTS) $(TESTS_MCU)

clean: ## remove build/
	rm -rf $(BUILD)

# ---- The fragments, in this order: each may use what those before it
# define (variables read while parsing: prerequisites, := and +=).
#   version  the build's version header; VERSION_INC
#   lcm    the LCM toolchain (venv, lcm-gen) and its flags; generated types
#   it2    the Python package it2lab and its command build/venv/bin/it2
#   cli    the command line build/host/it2nav; CLI_CFLAGS, CLI_LDLIBS
#   host   the host HAL and LCM codecs, appended to the command line
#   sim    the simulator $(SIM), its library $(SIM_LIB) and the SIL suite
#   inproc the in-process binding and build/host/it2inproc
#   env    the learning environment's library build/host/libit2env.so
#   net    the network tests under other configurations
#   mcu    the Cortex-M4F image, its tests, `make size`, `make pil`
#   consts the robot's constants and the UART protocol checked across C,
#          C++ and Python (uses sim's and mcu's variables)
#   paper  the sweep, the figures and their smoke suite
#   viz    spy, log, replay, watch, render and their suite; RUN_LCM
#   gym    It2Nav-v0 (gymnasium, it2lab) in build/venv and its suite
#   viewers `make mcap`, `make foxglove`: runs in Foxglove and ROS 2, their suite
#   drl    `make drl`: Stable-Baselines3 in build/venv-drl (opt-in)
#   run    `make run` (uses RUN_LCM)
#   bench  `make bench` (uses sim-bench)
#   fuzz   `make fuzz`, the libFuzzer targets; their smoke runs in the tiers
#   asan   `make test-asan`, the unit and SIL tiers under ASan and UBSan
#   docs   the docs check: commands, files and figures of README.md and docs/
MK_FRAGMENTS := version lcm it2 cli host sim inproc env net mcu consts paper viz gym viewers drl run bench fuzz asan soak lint docs
include $(MK_FRAGMENTS:%=mk/%.mk)
# A new fragment goes in the list above, in its place: never left out.
MK_UNLISTED := $(filter-out $(MK_FRAGMENTS:%=mk/%.mk),$(wildcard mk/*.mk))
$(if $(MK_UNLISTED),$(error $(MK_UNLISTED): not in MK_FRAGMENTS (Makefile)))

TESTS := $(TESTS_UNIT) $(TESTS_SIL) $(TESTS_MCU)

test-build: test-build-unit test-build-sil test-build-mcu
test-build-unit: $(FW_LIB) $(FAKE_LIB) $(TESTS_UNIT)
test-build-sil: $(TESTS_SIL)
test-build-mcu: $(TESTS_MCU)

# Keep test objects: they are intermediates of the pattern rule above.
.SECONDARY:
# The dependency files of this build's own trees only: a walk of all of
# $(BUILD) also read those of builds nested in it (build/asan, ...) and went
# through the venv and every sweep's results, which took most of the
# Makefile's parse (0.27 of 0.40 s, read twice per `make run`).
-include $(shell find $(wildcard $(HOST) $(MCU) $(BENCH_DIR) $(FUZZ_DIR)) -name '*.d' 2>/dev/null)
