# libFuzzer targets (tests/fuzz/, docs/reliability.md "Fuzzing and
# sanitizers"), built with clang -fsanitize=fuzzer,address,undefined into
# build/fuzz/:
#
#   km         km_interval and km_sort against tests/unit/support/km_brute.c
#   it2fnn     it2fnn_forward, _gradient and _update on any floats
#   lcm        every hal/lcmtypes type's generated C and C++ decoder
#   mcu_proto  mcu_rx_push and the payload codecs of hal/mcu/mcu_proto.c
#   blob       it2_blob_read (and it2_blob_write back)
#   map        sim/map.cpp's load_map, then World and check_placement
#
#   make fuzz [FUZZ_SECONDS=60] [FUZZ_TARGETS="km map"]   each target that
#       long on its seed corpus (tests/fuzz/<t>/corpus) and the corpus it
#       grew before (build/fuzz/work/<t>/corpus); prints libFuzzer's
#       `Done N runs` line per target. A finding is written to
#       build/fuzz/work/<t>/crash-* and fails the run.
#   make fuzz-build  the binaries only
#   make fuzz-seeds  write the seed corpora afresh
#
# `make test` runs each target for FUZZ_SMOKE_SECONDS (10 s) and every
# reproducer in tests/fuzz/<t>/crashes-fixed/: km, it2fnn, mcu_proto, blob
# and map need clang only (unit tier), lcm the LCM venv (SIL tier). Not in
# a sanitizer build of the other tests (SAN_FLAGS set, mk/asan.mk): these
# are sanitized already. Uses LCM_* (mk/lcm.mk), FW_SRCS (Makefile).

FUZZ_CC      ?= clang
FUZZ_CXX     ?= clang++
FUZZ_DIR     := $(BUILD)/fuzz
FUZZ_WORK    := $(FUZZ_DIR)/work
FUZZ_SECONDS ?= 10
FUZZ_SMOKE_SECONDS ?= 10
FUZZ_ALL     := km it2fnn lcm mcu_proto blob map
FUZZ_TARGETS ?= $(FUZZ_ALL)
FUZZ_UNIT    := km it2fnn mcu_proto blob map
FUZZ_SIL     := lcm

# Every object carries the sanitizers and libFuzzer's coverage; the
# firmware keeps -ffp-contract=off (FP_FLAGS) as on every other target.
FUZZ_SAN     := -fsanitize=address,undefined -fno-sanitize-recover=all \
                -fno-omit-frame-pointer
FUZZ_COV     := $(FUZZ_SAN) -fsanitize=fuzzer-no-link
FUZZ_LINK    := $(FUZZ_SAN) -fsanitize=fuzzer
FUZZ_FW_CFLAGS := $(FW_STD) $(FW_INC) $(FUZZ_COV)
FUZZ_UART    := $(FUZZ_DIR)/gen/uart
FUZZ_CFLAGS  := $(FUZZ_FW_CFLAGS) $(WARN_FLAGS) -Itests/fuzz -Itests/unit -Ihal/mcu -I$(FUZZ_UART)
FUZZ_CXXFLAGS := -std=c++17 -O2 -g $(FP_FLAGS) $(WARN_FLAGS) -Itests/fuzz $(FUZZ_COV)

FUZZ_FW_OBJS := $(FW_SRCS:%.c=$(FUZZ_DIR)/obj/%.o)
FUZZ_FW_LIB  := $(FUZZ_DIR)/libit2fw.a
FUZZ_BINS    := $(FUZZ_ALL:%=$(FUZZ_DIR)/fuzz_%)
FUZZ_RUNNER  := tests/fuzz/run-fuzz

.PHONY: fuzz fuzz-build fuzz-seeds fuzz-deps fuzz-deps-unit

fuzz-deps:
	@scripts/deps.sh fuzz
# The unit tier never asks for root (Makefile, deps-unit).
fuzz-deps-unit:
	@scripts/deps.sh --no-sudo fuzz

fuzz: fuzz-deps ## libFuzzer targets into build/fuzz/, each run FUZZ_SECONDS (10); prints `Done N runs` per target
	@$(MAKE) --no-print-directory $(FUZZ_TARGETS:%=$(FUZZ_DIR)/fuzz_%)
	@$(FUZZ_RUNNER) --bin $(FUZZ_DIR) --work $(FUZZ_WORK) --seconds $(FUZZ_SECONDS) $(FUZZ_TARGETS)

fuzz-build: fuzz-deps ## build the libFuzzer targets only
	@$(MAKE) --no-print-directory $(FUZZ_BINS)

# The seed corpora, written afresh: each target but map writes its own
# (FUZZ_WRITE_SEEDS=DIR, LLVMFuzzerInitialize); map's are the repository's
# maps, good and bad.
FUZZ_MAP_SEEDS := $(wildcard maps/*.json tests/*/maps/*.json tests/sil/maps/bad/*.json)
fuzz-seeds: fuzz-build ## rewrite the seed corpora tests/fuzz/<t>/corpus
	@for t in $(filter-out map,$(FUZZ_ALL)); do rm -rf tests/fuzz/$$t/corpus && \
	  mkdir -p tests/fuzz/$$t/corpus && FUZZ_WRITE_SEEDS=tests/fuzz/$$t/corpus $(FUZZ_DIR)/fuzz_$$t; done
	@rm -rf tests/fuzz/map/corpus && mkdir -p tests/fuzz/map/corpus && \
	  for f in $(FUZZ_MAP_SEEDS); do cp $$f tests/fuzz/map/corpus/$$(echo $$f | sed 's|^maps/||; s|^tests/||; s|/maps/|-|; s|/|-|g'); done

$(FUZZ_DIR)/obj/firmware/%.o: firmware/%.c
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_FW_CFLAGS) -MMD -MP -c $< -o $@

$(FUZZ_DIR)/obj/hal/mcu/%.o: hal/mcu/%.c | $(FUZZ_UART)/mcu_uart.h
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_FW_CFLAGS) -Ihal/mcu -I$(FUZZ_UART) -MMD -MP -c $< -o $@

# The UART codec generated from hal/mcu/proto/uart.msg (uart_gen_rule, mk/mcu.mk).
$(eval $(call uart_gen_rule,$(FUZZ_UART)))

$(FUZZ_DIR)/obj/gen/uart/%.o: $(FUZZ_UART)/%.c
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_FW_CFLAGS) -MMD -MP -c $< -o $@

$(FUZZ_DIR)/obj/hal/fake/%.o: hal/fake/%.c
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_FW_CFLAGS) -MMD -MP -c $< -o $@

$(FUZZ_DIR)/obj/tests/unit/%.o: tests/unit/%.c
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -Itests/unit/support -Wno-unused-parameter -MMD -MP -c $< -o $@

$(FUZZ_DIR)/obj/tests/fuzz/%.o: tests/fuzz/%.c | $(FUZZ_UART)/mcu_uart.h
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -MMD -MP -c $< -o $@

$(FUZZ_FW_LIB): $(FUZZ_FW_OBJS)
	rm -f $@ && $(AR) rcs $@ $^

$(FUZZ_DIR)/fuzz_km: $(FUZZ_DIR)/obj/tests/fuzz/km/fuzz_km.o \
    $(FUZZ_DIR)/obj/tests/unit/support/km_brute.o $(FUZZ_FW_LIB)
	$(FUZZ_CC) $(FUZZ_LINK) $^ -o $@ -lm

$(FUZZ_DIR)/fuzz_it2fnn: $(FUZZ_DIR)/obj/tests/fuzz/it2fnn/fuzz_it2fnn.o $(FUZZ_FW_LIB)
	$(FUZZ_CC) $(FUZZ_LINK) $^ -o $@ -lm

$(FUZZ_DIR)/fuzz_blob: $(FUZZ_DIR)/obj/tests/fuzz/blob/fuzz_blob.o $(FUZZ_FW_LIB)
	$(FUZZ_CC) $(FUZZ_LINK) $^ -o $@ -lm

# hal/fake for what the options' objects pull in of the firmware.
$(FUZZ_DIR)/fuzz_mcu_proto: $(FUZZ_DIR)/obj/tests/fuzz/mcu_proto/fuzz_mcu_proto.o \
    $(FUZZ_DIR)/obj/hal/mcu/mcu_proto.o $(FUZZ_DIR)/obj/gen/uart/mcu_uart.o \
    $(FUZZ_DIR)/obj/hal/fake/hal_fake.o $(FUZZ_FW_LIB)
	$(FUZZ_CC) $(FUZZ_LINK) $^ -o $@ -lm

# LCM: the generated C (exempt from warnings, -fno-strict-aliasing as in
# mk/host.mk) and the header-only C++ of every type, in one target.
FUZZ_LCM_OBJS := $(LCM_C_SRCS:$(LCM_C_DIR)/%.c=$(FUZZ_DIR)/obj/gen/c/%.o)

$(FUZZ_DIR)/obj/gen/c/%.o: $(LCM_C_DIR)/%.c $(LCM_C_HDRS)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(GEN_C11_CFLAGS) -I$(LCM_C_DIR) $(LCM_CFLAGS) $(FUZZ_COV) -c $< -o $@

# Every type of hal/lcmtypes: X(type) for each, and their headers.
FUZZ_LCM_LIST := $(FUZZ_DIR)/gen/fuzz_lcm_types.h

$(FUZZ_LCM_LIST): $(LCM_TYPES) mk/fuzz.mk
	@mkdir -p $(@D)
	@{ echo '/* generated by mk/fuzz.mk from hal/lcmtypes: one X(type) per type */'; \
	  for t in $(LCM_NAMES); do echo "#include \"$(LCM_PACKAGE)_$$t.h\""; \
	    echo "#include <$(LCM_PACKAGE)/$$t.hpp>"; done; \
	  printf '#define FUZZ_LCM_TYPES(X)'; \
	  for t in $(LCM_NAMES); do printf ' X(%s)' $$t; done; echo; } > $@

$(FUZZ_DIR)/obj/tests/fuzz/lcm/fuzz_lcm.o: tests/fuzz/lcm/fuzz_lcm.cpp $(FUZZ_LCM_LIST) \
    $(LCM_C_HDRS) $(LCM_CPP_HDRS)
	@mkdir -p $(@D)
	$(FUZZ_CXX) $(FUZZ_CXXFLAGS) $(LCM_CXXFLAGS) -isystem $(LCM_C_DIR) -I$(FUZZ_DIR)/gen \
	  -MMD -MP -c $< -o $@

$(FUZZ_DIR)/fuzz_lcm: $(FUZZ_DIR)/obj/tests/fuzz/lcm/fuzz_lcm.o $(FUZZ_LCM_OBJS)
	$(FUZZ_CXX) $(FUZZ_LINK) $^ -o $@

# The map parser with the checks the simulator runs after it (World needs
# Box2D). Box2D and nlohmann json are the system's, uninstrumented headers
# aside.
FUZZ_MAP_SRCS := sim/map.cpp sim/world.cpp
FUZZ_MAP_OBJS := $(FUZZ_MAP_SRCS:%.cpp=$(FUZZ_DIR)/obj/%.o)

$(FUZZ_DIR)/obj/sim/%.o: sim/%.cpp
	@mkdir -p $(@D)
	$(FUZZ_CXX) $(FUZZ_CXXFLAGS) -Wpedantic -Wshadow -Ihal/include -MMD -MP -c $< -o $@

$(FUZZ_DIR)/obj/tests/fuzz/map/fuzz_map.o: tests/fuzz/map/fuzz_map.cpp
	@mkdir -p $(@D)
	$(FUZZ_CXX) $(FUZZ_CXXFLAGS) -Isim -Ihal/include -MMD -MP -c $< -o $@

$(FUZZ_DIR)/fuzz_map: $(FUZZ_DIR)/obj/tests/fuzz/map/fuzz_map.o $(FUZZ_MAP_OBJS)
	$(FUZZ_CXX) $(FUZZ_LINK) $^ -o $@ -lbox2d

# ---- smoke runs in `make test` (CMocka-like lines, scripts/run-tests) ----

FUZZ_SMOKE_UNIT := $(FUZZ_DIR)/tests/fuzz-smoke
FUZZ_SMOKE_SIL  := $(FUZZ_DIR)/tests/fuzz-smoke-lcm

# $(1): the wrapper, $(2): the targets
define FUZZ_SMOKE
$(1): $(FUZZ_RUNNER) mk/fuzz.mk $(2:%=$(FUZZ_DIR)/fuzz_%)
	@mkdir -p $$(@D)
	@printf '%s\n' '#!/bin/sh' '# generated by mk/fuzz.mk' \
	  'cd $(CURDIR) && exec $(FUZZ_RUNNER) --smoke --bin $(FUZZ_DIR) --work $(FUZZ_DIR)/smoke \' \
	  '  --seconds $(FUZZ_SMOKE_SECONDS) $(2) "$$$$@"' > $$@
	@chmod +x $$@
endef
$(eval $(call FUZZ_SMOKE,$(FUZZ_SMOKE_UNIT),$(FUZZ_UNIT)))
$(eval $(call FUZZ_SMOKE,$(FUZZ_SMOKE_SIL),$(FUZZ_SIL)))

ifeq ($(strip $(SAN_FLAGS)),)
TESTS_UNIT += $(FUZZ_SMOKE_UNIT)
TESTS_SIL  += $(FUZZ_SMOKE_SIL)
deps deps-sil: fuzz-deps
deps-unit: fuzz-deps-unit
endif
