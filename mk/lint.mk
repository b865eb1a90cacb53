# `make lint`: static analysis of firmware/, hal/ and sim/, one verdict line
# per tool, non-zero on any finding (docs/reliability.md, "Static
# analysis"). Installs what it needs (scripts/deps.sh test mcu lint).
#
#   cppcheck            every tree, in each configuration the Makefile
#                       builds: the firmware as the host library, the MCU
#                       image and the variants of mk/net.mk and mk/bench.mk;
#                       hal/fake, hal/host and its command line, hal/mcu
#                       with its board; sim/ as C++17
#   gcc-fanalyzer       GCC's analyzer on the host builds of the firmware,
#                       hal/fake, hal/host and its command line
#   arm-gcc-fanalyzer   arm-none-eabi-gcc's analyzer on the MCU image's
#                       sources: the firmware, hal/mcu and the board
#   clang-analyze       the Clang Static Analyzer (clang++ --analyze) on sim/
#
# Each tool sees what the compiler of that tree sees: the -std, -I and -D of
# the tree's flag set in the Makefile (or its fragment), not a copy. The
# compilers' analysers take the whole flag set but its -O and -W options:
# they run at -O0 (at -O1 and -O2 GCC 12's analyzer missed a use after free
# and a NULL dereference that -O0 reports), with only their own diagnostics
# (the build checks the -W set, at the build's -O) as errors. Generated code
# (the LCM types, the version header: $(HOST)/gen) and third-party headers
# (LCM's, glib, Box2D, nlohmann json) are not analysed: cppcheck is not
# given their -I (generated headers it reads are exempt, --suppress), the
# compilers take them -isystem as the build does.
#
# Suppressions: tests/lint/cppcheck.supp (project-wide and hal/mcu, a
# reason per line) and inline `cppcheck-suppress` comments next to the code.
#
# `make test`: the SIL tier runs cppcheck, gcc-fanalyzer and clang-analyze
# ($(LINT_TEST_SIL)), the MCU tier arm-gcc-fanalyzer ($(LINT_TEST_MCU)),
# each tool a CMocka-like test; not in a sanitizer build (SAN_FLAGS set,
# mk/asan.mk): static analysis does not change with it. After every
# fragment whose flags and sources it reads (cli, host, sim, inproc, env,
# net, mcu, bench).

LINT_DIR  := $(BUILD)/lint
LINT_PLAN := $(LINT_DIR)/plan
LINT_RUNNER := tests/lint/run-lint
LINT_SUPP := tests/lint/cppcheck.supp
LINT_GCC    ?= gcc
LINT_CLANGXX ?= clang++
LINT_JOBS   ?= $(shell nproc 2>/dev/null || echo 2)
LINT_COMMA  := ,
LINT_EMPTY  :=
LINT_SPACE  := $(LINT_EMPTY) $(LINT_EMPTY)
# $(1): tools -> the comma-separated list run-lint --only takes
lint_list = $(subst $(LINT_SPACE),$(LINT_COMMA),$(strip $(1)))

# ---- cppcheck ----
# $(1): a tree's compile flags -> cppcheck's --std, -I and -D (the
# third-party -I of LCM_CFLAGS and LCM_CXXFLAGS left out).
lint_cpp_flags = $(patsubst -std=%,--std=%,$(filter -std=% -I% -D%,$(filter-out $(LCM_CFLAGS) $(LCM_CXXFLAGS),$(1))))
# (Shell words: tests/lint/run-lint runs each command through bash.)
LINT_CPPCHECK := cppcheck --enable=warning,style,performance,portability --error-exitcode=1 \
  --inline-suppr --suppressions-list=$(LINT_SUPP) '--suppress=*:$(HOST)/gen/*' -q \
  '--template={file}:{line}:{column}: {severity}: {message} [{id}]'
# gcc defines __GNUC__ (km.c and it2fnn.c test it); cppcheck does not.
LINT_CPP_HOST := $(LINT_CPPCHECK) --platform=unix64 -D__GNUC__
LINT_CPP_MCU  := $(LINT_CPPCHECK) --platform=arm32-wchar_t4 -D__GNUC__
# The bench's rule-count rows build IT2_SETS 2..5; 3 is the default, the
# others share it2fnn.c's evenly spread sets: one of them.
LINT_SETS_FLAGS := -DIT2_SETS=2
LINT_MCU_SRCS := $(sort $(wildcard hal/mcu/*.c) $(filter %.c,$(BOARD_SRCS) $(BOARD_CHIP_SRCS)))

LINT_RUNS := cpp-fw cpp-fw-mcu $(NET_VARIANTS:%=cpp-fw-net-%) cpp-fw-sets cpp-fake \
             cpp-hosthal cpp-cli cpp-mcu cpp-sim
lint_run = $(eval LINT_TOOL_$(1) := $(2))$(eval LINT_LABEL_$(1) := $(3))$(eval LINT_MODE_$(1) := $(4))$(eval LINT_CMD_$(1) := $(5))$(eval LINT_FILES_$(1) := $(6))
$(call lint_run,cpp-fw,cppcheck,firmware (host),all,$(LINT_CPP_HOST) $(call lint_cpp_flags,$(HOST_CFLAGS)),$(FW_SRCS))
$(call lint_run,cpp-fw-mcu,cppcheck,firmware (MCU),all,$(LINT_CPP_MCU) $(call lint_cpp_flags,$(MCU_CFLAGS)),$(FW_SRCS))
$(foreach v,$(NET_VARIANTS),$(call lint_run,cpp-fw-net-$(v),cppcheck,firmware (net variant $(v)),all,$(LINT_CPP_HOST) $(call lint_cpp_flags,$(HOST_CFLAGS) $(NET_FLAGS_$(v))),$(NET_VAR_FW_SRCS)))
$(call lint_run,cpp-fw-sets,cppcheck,firmware ($(LINT_SETS_FLAGS)),all,$(LINT_CPP_HOST) $(call lint_cpp_flags,$(HOST_CFLAGS) $(LINT_SETS_FLAGS)),$(BENCH_FW_SRCS))
$(call lint_run,cpp-fake,cppcheck,hal/fake,all,$(LINT_CPP_HOST) $(call lint_cpp_flags,$(HOST_CFLAGS)),$(FAKE_SRCS))
$(call lint_run,cpp-hosthal,cppcheck,hal/host,all,$(LINT_CPP_HOST) $(call lint_cpp_flags,$(HOSTHAL_CFLAGS)) -I$(LCM_C_DIR),$(HOSTHAL_SRCS))
$(call lint_run,cpp-cli,cppcheck,hal/host/cli,all,$(LINT_CPP_HOST) $(call lint_cpp_flags,$(CLI_CFLAGS)),$(CLI_SRCS))
$(call lint_run,cpp-inproc,cppcheck,hal/inproc,all,$(LINT_CPP_HOST) $(call lint_cpp_flags,$(INPROC_CFLAGS)),$(INPROC_SRCS))
$(call lint_run,cpp-env,cppcheck,env,all,$(LINT_CPP_HOST) $(call lint_cpp_flags,$(HOST_C11_CFLAGS) $(FW_INC) -Isim/include),$(ENV_SRCS))
$(call lint_run,cpp-mcu,cppcheck,hal/mcu ($(BOARD)),all,$(LINT_CPP_MCU) $(call lint_cpp_flags,$(MCU_CFLAGS)),$(LINT_MCU_SRCS))
$(call lint_run,cpp-sim,cppcheck,sim,all,$(LINT_CPP_HOST) $(call lint_cpp_flags,$(SIM_CXXFLAGS)) -I$(LCM_CPP_DIR),$(SIM_SRCS))

# ---- the compilers' analysers ----
# $(1): a tree's compile flags without their -O and -W options, and the
# MCU's stack-usage outputs (.su, .ci) that lint does not write.
lint_cc_flags = $(filter-out $(OPT_FLAGS) -O% -W% -fstack-usage -fcallgraph-info%,$(1)) -O0
LINT_FANALYZER := -fanalyzer -Werror -fdiagnostics-color=never -c -o /dev/null
# GCC 12's analyzer, at -O0, takes a memcpy between a float and a uint32_t
# (the firmware's bit casts: km.c's km_abs, it2_options.c's option bits) to
# leave the copy uninitialised and reports its use
# (-Wanalyzer-use-of-uninitialized-value, wrong: both are initialised).
# In these files alone memcpy is left to the C library (-fno-builtin-memcpy,
# so the analyzer takes it as an opaque call); every other check stays.
LINT_MEMCPY_CASTS := firmware/km/km.c firmware/app/it2_options.c
LINT_FW_CC   := $(filter-out $(LINT_MEMCPY_CASTS),$(FW_SRCS))

LINT_RUNS += gcc-fw gcc-fw-memcpy gcc-fake gcc-hosthal gcc-cli mcu-fw mcu-fw-memcpy mcu-hal clang-sim
LINT_GCC_FW  := $(LINT_GCC) $(LINT_FANALYZER) $(call lint_cc_flags,$(HOST_CFLAGS))
LINT_MCU_FW  := $(MCU_CC) $(LINT_FANALYZER) $(call lint_cc_flags,$(MCU_CFLAGS))
$(call lint_run,gcc-fw,gcc-fanalyzer,firmware (host),each,$(LINT_GCC_FW),$(LINT_FW_CC))
$(call lint_run,gcc-fw-memcpy,gcc-fanalyzer,firmware (host; memcpy opaque),each,$(LINT_GCC_FW) -fno-builtin-memcpy,$(LINT_MEMCPY_CASTS))
$(call lint_run,gcc-fake,gcc-fanalyzer,hal/fake,each,$(LINT_GCC_FW),$(FAKE_SRCS))
$(call lint_run,gcc-hosthal,gcc-fanalyzer,hal/host,each,$(LINT_GCC) $(LINT_FANALYZER) $(call lint_cc_flags,$(HOSTHAL_CFLAGS)),$(HOSTHAL_SRCS))
$(call lint_run,gcc-cli,gcc-fanalyzer,hal/host/cli,each,$(LINT_GCC) $(LINT_FANALYZER) $(call lint_cc_flags,$(CLI_CFLAGS)),$(CLI_SRCS))
$(call lint_run,gcc-inproc,gcc-fanalyzer,hal/inproc,each,$(LINT_GCC) $(LINT_FANALYZER) $(call lint_cc_flags,$(INPROC_CFLAGS)),$(INPROC_SRCS))
$(call lint_run,gcc-env,gcc-fanalyzer,env,each,$(LINT_GCC) $(LINT_FANALYZER) $(call lint_cc_flags,$(HOST_C11_CFLAGS) $(FW_INC) -Isim/include),$(ENV_SRCS))
$(call lint_run,mcu-fw,arm-gcc-fanalyzer,firmware (MCU),each,$(LINT_MCU_FW),$(LINT_FW_CC))
$(call lint_run,mcu-fw-memcpy,arm-gcc-fanalyzer,firmware (MCU; memcpy opaque),each,$(LINT_MCU_FW) -fno-builtin-memcpy,$(LINT_MEMCPY_CASTS))
$(call lint_run,mcu-hal,arm-gcc-fanalyzer,hal/mcu ($(BOARD)),each,$(LINT_MCU_FW),$(LINT_MCU_SRCS))
# Analyzer findings are errors (-analyzer-werror); text on stderr, no plist.
$(call lint_run,clang-sim,clang-analyze,sim,each,$(LINT_CLANGXX) --analyze --analyzer-output text -Xclang -analyzer-werror -fno-color-diagnostics $(call lint_cc_flags,$(SIM_CXXFLAGS)) -o /dev/null,$(SIM_SRCS))

# Jobs start in the plan's order: the slowest first (the C++ files), so
# the last job to end is a short one. The verdicts come in LINT_TOOLS' order.
LINT_ORDER := clang-sim $(filter-out clang-sim,$(LINT_RUNS))
LINT_TOOLS := cppcheck gcc-fanalyzer arm-gcc-fanalyzer clang-analyze

define LINT_NL


endef
LINT_PLAN_TEXT = \# generated by mk/lint.mk: tool|label|mode|command|files$(LINT_NL)$(foreach r,$(LINT_ORDER),$(LINT_TOOL_$(r))|$(LINT_LABEL_$(r))|$(LINT_MODE_$(r))|$(strip $(LINT_CMD_$(r)))|$(strip $(LINT_FILES_$(r)))$(LINT_NL))

# What the analysers read: the generated headers (LCM types, C and C++,
# the MCU image's UART codec; the version header is written while make
# reads the Makefile).
LINT_INPUTS := $(LCM_C_HDRS) $(LCM_CPP_HDRS) $(MCU_UART_H)

.PHONY: lint lint-deps lint-deps-sil lint-inputs lint-plan-force

lint-deps:
	@scripts/deps.sh test mcu lint
lint-deps-sil:
	@scripts/deps.sh lint

lint: lint-deps ## cppcheck, gcc -fanalyzer (host and MCU), clang --analyze on firmware/, hal/, sim/; one line per tool, fails on any finding
	@$(MAKE) --no-print-directory lint-inputs
	@$(LINT_RUNNER) --plan $(LINT_PLAN) --log $(LINT_DIR)/log --jobs $(LINT_JOBS) \
	  --only $(call lint_list,$(LINT_TOOLS))
lint-inputs: $(LINT_PLAN) $(LINT_INPUTS)
	@:

# Rewritten when what it says changed (a source added, a flag changed).
$(LINT_PLAN): lint-plan-force
	@$(shell mkdir -p $(@D))$(file >$@.new,$(LINT_PLAN_TEXT))
	@cmp -s $@.new $@ && rm -f $@.new || mv $@.new $@
lint-plan-force:

# ---- in `make test` (CMocka-like lines, scripts/run-tests) ----
LINT_TEST_SIL := $(LINT_DIR)/tests/lint
LINT_TEST_MCU := $(LINT_DIR)/tests/lint-mcu

# $(1): the wrapper, $(2): its tools, $(3): what they read
define LINT_TEST
$(1): $(LINT_RUNNER) mk/lint.mk $(LINT_PLAN) $(3)
	@mkdir -p $$(@D)
	@printf '%s\n' '#!/bin/sh' '# generated by mk/lint.mk' \
	  'cd $(CURDIR) && exec $(LINT_RUNNER) --cmocka --plan $(LINT_PLAN) --log $(LINT_DIR)/test-log \' \
	  '  --jobs $(LINT_JOBS) --only $(2) "$$$$@"' > $$@
	@chmod +x $$@
endef
$(eval $(call LINT_TEST,$(LINT_TEST_SIL),$(call lint_list,$(filter-out arm-gcc-fanalyzer,$(LINT_TOOLS))),$(LINT_INPUTS)))
$(eval $(call LINT_TEST,$(LINT_TEST_MCU),arm-gcc-fanalyzer,$(MCU_UART_H)))

ifeq ($(strip $(SAN_FLAGS)),)
TESTS_SIL += $(LINT_TEST_SIL)
TESTS_MCU += $(LINT_TEST_MCU)
deps deps-sil: lint-deps-sil
endif
