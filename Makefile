# it2nav: `make help` lists the targets.
# Everything built, generated code included, goes under build/<target>/.

BUILD    ?= build
HOST     := $(BUILD)/host
VENV     := $(BUILD)/venv
CC       ?= cc
CXX      ?= c++
AR       ?= ar

# Firmware: C99, float32, the warnings of the style guide. -ffp-contract=off
# on every target so host and MCU round the same way.
FW_STD   := -std=c99 -O2 -g -ffp-contract=off -fno-strict-aliasing
FW_WARN  := -Wall -Wextra -Werror -Wdouble-promotion -Wconversion -Wshadow \
            -Wstrict-prototypes -Wmissing-prototypes
FW_INC   := -Ifirmware -Ihal/include
# EXTRA_CFLAGS: -D overrides of it2_config.h for an experimental build.
EXTRA_CFLAGS ?=
HOST_CFLAGS := $(FW_STD) $(FW_INC) $(EXTRA_CFLAGS)
TEST_CFLAGS := -std=c99 -O1 -g -ffp-contract=off -Wall -Wextra -Werror -Ihal/fake \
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

# Test executables run by `make test`; fragments in mk/ append to it.
TESTS := $(UNIT_BINS) tests/check_no_heap.sh

.PHONY: help host test clean deps
.DEFAULT_GOAL := help

help: ## list the targets
	@grep -hE '^[a-zA-Z_-]+:.*## ' $(MAKEFILE_LIST) | \
	  awk -F':.*## ' '{printf "  make %-10s %s\n", $$1, $$2}'

# Every group the tests use, in one call: one `apt-get update` at most.
deps: ## install the Debian packages the tests need (only those missing)
	@tools/deps.sh test mcu viz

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
	$(CC) $^ -o $@ -lcmocka -lm

test: deps ## build and run every test; ends with "N passed, N failed"
	@$(MAKE) --no-print-directory test-build
	@tools/run-tests $(TESTS)

clean: ## remove build/
	rm -rf $(BUILD)

# Fragments append to TESTS, so the list is complete only after them.
-include $(sort $(wildcard mk/*.mk))

.PHONY: test-build
test-build: $(FW_LIB) $(FAKE_LIB) $(TESTS)

# Keep test objects: they are intermediates of the pattern rule above.
.SECONDARY:
-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)
